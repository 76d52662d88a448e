// flythrough morph: image morphing between two EXR images by a 2D FFD (docs/techniques.md
// section 5). Reads A and B, the lattice file, writes N in-between frames (EXR) and a contact sheet.
#include "animation/image_morph.h"
#include "app/commands.h"
#include "app/progress.h"
#include "app/shot_input.h"
#include "portable/math.h"
#include "renderer/atomic_file.h"
#include "renderer/error.h"
#include "report/contact_sheet.h"
#include "scenes/error.h"
#include "scenes/morph_lattice.h"
#include "scenes/shot.h"

#include <OpenImageIO/imageio.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace app {
namespace {

namespace fs = std::filesystem;

struct InputImage {
  std::string file;
  int width = 0, height = 0;
  std::vector<std::string> names;        // channel names
  std::vector<OIIO::TypeDesc> formats;   // per channel, as stored
  std::vector<float> pixels;             // all channels, interleaved
};

InputImage read_image(const fs::path& path) {
  InputImage img;
  img.file = path.string();
  auto in = OIIO::ImageInput::open(img.file);
  if (!in) {
    std::string err = OIIO::geterror();
    while (!err.empty() && err.back() == '\n') err.pop_back();
    throw scenes::InputError(img.file, "", "cannot read image" + (err.empty() ? std::string() : ": " + err));
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1 || spec.depth > 1) throw scenes::InputError(img.file, "", "expected a 2D image with at least one channel");
  img.width = spec.width;
  img.height = spec.height;
  for (int c = 0; c < spec.nchannels; ++c) {
    img.names.push_back(spec.channel_name(c));
    img.formats.push_back(spec.channelformat(c));
  }
  img.pixels.resize(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) * static_cast<std::size_t>(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data())) {
    throw scenes::InputError(img.file, "", "cannot read pixels: " + in->geterror());
  }
  for (float& v : img.pixels) {
    if (!std::isfinite(v)) v = 0.0f;  // NaN / inf would spread through the filter
  }
  return img;
}

// The channels both images have (A's order), plus "A" (1 where an image has no alpha) when
// they do not share one. Returns the interleaved pixels of `img` in that layout.
std::vector<float> select_channels(const InputImage& img, const std::vector<std::string>& names) {
  const std::size_t n = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  std::vector<float> out(n * names.size(), 1.0f);
  for (std::size_t c = 0; c < names.size(); ++c) {
    const auto it = std::find(img.names.begin(), img.names.end(), names[c]);
    if (it == img.names.end()) continue;  // the added alpha: 1
    const auto src = static_cast<std::size_t>(it - img.names.begin());
    for (std::size_t p = 0; p < n; ++p) out[p * names.size() + c] = img.pixels[p * img.names.size() + src];
  }
  return out;
}

bool valid_pattern(const std::string& name) {
  const auto hashes = name.find('#');
  if (hashes == std::string::npos) return false;
  const auto after = name.find_first_not_of('#', hashes);
  if (after != std::string::npos && name.find('#', after) != std::string::npos) return false;
  if (name.find('/') != std::string::npos) return false;
  return name.size() > 4 && name.substr(name.size() - 4) == ".exr";
}

void write_frame(const fs::path& path, const std::vector<std::string>& names, const std::vector<OIIO::TypeDesc>& formats, int width,
                 int height, const std::vector<float>& pixels, double t, int frame) {
  renderer::write_atomically(path, [&](const fs::path& tmp) {
    auto out = OIIO::ImageOutput::create("openexr");
    if (!out) throw renderer::Error(path.string() + ": no OpenEXR writer: " + OIIO::geterror());
    OIIO::ImageSpec spec(width, height, static_cast<int>(names.size()), OIIO::TypeDesc::HALF);
    spec.channelnames = names;
    spec.channelformats = formats;
    spec.alpha_channel = -1;
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (names[c] == "A") spec.alpha_channel = static_cast<int>(c);
    }
    spec.attribute("compression", "zip");
    spec.attribute("flythrough:morph_t", static_cast<float>(t));
    spec.attribute("flythrough:frame", frame);
    if (!out->open(tmp.string(), spec)) throw renderer::Error(path.string() + ": cannot open for writing: " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())) throw renderer::Error(path.string() + ": cannot write: " + out->geterror());
    if (!out->close()) throw renderer::Error(path.string() + ": cannot finish: " + out->geterror());
  });
}

// An RGBA preview of a frame for the contact sheet (grey from the first channel without R, G, B).
renderer::Image preview(const std::vector<std::string>& names, int width, int height, const std::vector<float>& pixels) {
  auto find = [&](const char* n) {
    const auto it = std::find(names.begin(), names.end(), n);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  const int r = find("R"), g = find("G"), b = find("B"), a = find("A");
  const int grey = r >= 0 ? r : 0;
  renderer::Image img(width, height);
  const std::size_t ch = names.size();
  for (std::size_t p = 0; p < img.pixels.size(); ++p) {
    const float* px = pixels.data() + p * ch;
    auto at = [&](int c, int fallback) { return px[static_cast<std::size_t>(c >= 0 ? c : fallback)]; };
    img.pixels[p] = glm::vec4(at(r, grey), at(g, grey), at(b, grey), a >= 0 ? px[static_cast<std::size_t>(a)] : 1.0f);
  }
  return img;
}

// Checks --frames, --name and --ease; prints why and returns false when one is wrong.
bool options_ok(const MorphOptions& opt) {
  if (opt.frames < 2) {
    std::fprintf(stderr, "flythrough: --frames: expected at least 2 frames (A and B), got %d\n", opt.frames);
    return false;
  }
  if (!valid_pattern(opt.name)) {
    std::fprintf(stderr, "flythrough: --name: expected a file name with one run of '#' for the frame number, ending in .exr "
                         "(e.g. \"morph.####.exr\"), got \"%s\"\n", opt.name.c_str());
    return false;
  }
  if (opt.ease != "linear" && opt.ease != "sine") {
    std::fprintf(stderr, "flythrough: --ease: expected linear or sine, got \"%s\"\n", opt.ease.c_str());
    return false;
  }
  return true;
}

// The output channels' names and formats, as written.
struct Channels {
  std::vector<std::string> names{};
  std::vector<OIIO::TypeDesc> formats{};
};

// The channels A and B share (A's order, each once; FLOAT where A stores 32 bits, else HALF),
// plus "A" when they share no alpha. Throws when the sizes differ, nothing is shared or more
// than 64 channels are.
Channels shared_channels(const InputImage& a, const InputImage& b) {
  if (a.width != b.width || a.height != b.height) {
    throw scenes::InputError(b.file, "", "is " + std::to_string(b.width) + "x" + std::to_string(b.height) + " but " + a.file + " is " +
                                             std::to_string(a.width) + "x" + std::to_string(a.height) + ": the images must have the same size");
  }
  Channels out;
  std::vector<std::string>& names = out.names;
  std::vector<OIIO::TypeDesc>& formats = out.formats;
  for (std::size_t c = 0; c < a.names.size(); ++c) {
    if (std::find(b.names.begin(), b.names.end(), a.names[c]) == b.names.end()) continue;
    if (std::find(names.begin(), names.end(), a.names[c]) != names.end()) continue;
    names.push_back(a.names[c]);
    formats.push_back(a.formats[c] == OIIO::TypeDesc::FLOAT || a.formats[c] == OIIO::TypeDesc::UINT ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF);
  }
  if (names.empty()) throw scenes::InputError(b.file, "", "has no channel name in common with " + a.file);
  if (std::find(names.begin(), names.end(), "A") == names.end()) {
    names.push_back("A");
    formats.push_back(OIIO::TypeDesc::HALF);
  }
  if (names.size() > 64) throw scenes::InputError(a.file, "", "more than 64 shared channels");
  return out;
}

// Frame f's morph parameter: f / (frames - 1), through the --ease curve.
double morph_t(const MorphOptions& opt, int f) {
  const double u = static_cast<double>(f) / (opt.frames - 1);
  return opt.ease == "sine" ? (f == opt.frames - 1 ? 1.0 : 0.5 - 0.5 * portable::cos(std::numbers::pi * u)) : u;
}

// Output pixels the in-between lattices did not cover, over all frames, and the frame with most.
struct MorphFailures {
  long long total{0};
  int worst_frame{-1};
  int worst{0};
};

// Renders and writes every frame (and adds it to the contact sheet when there is one).
MorphFailures write_frames(const MorphOptions& opt, const Channels& channels, const animation::ImageMorph& morph,
                           const animation::ImageView& va, const animation::ImageView& vb,
                           std::optional<report::ContactSheet>& sheet, Progress& progress) {
  const std::vector<std::string>& names = channels.names;
  const std::size_t row = static_cast<std::size_t>(va.width) * static_cast<std::size_t>(va.channels);
  std::vector<float> frame(row * static_cast<std::size_t>(va.height));
  std::vector<animation::MorphRowStats> rows(static_cast<std::size_t>(va.height));
  MorphFailures failures;
  for (int f = 0; f < opt.frames; ++f) {
    const double t = morph_t(opt, f);
    const animation::Ffd2d lattice = morph.lattice_at(t);
    tbb::parallel_for(0, va.height, [&](int y) {
      rows[static_cast<std::size_t>(y)] =
          morph.render_row(lattice, t, y, va, vb, std::span<float>(frame).subspan(static_cast<std::size_t>(y) * row, row));
    });
    int failed = 0;
    for (const auto& s : rows) failed += s.failed;
    failures.total += failed;
    if (failed > failures.worst) failures.worst = failed, failures.worst_frame = f;
    write_frame(opt.out_dir / scenes::frame_file_name(opt.name, f), names, channels.formats, va.width, va.height, frame, t, f);
    if (sheet) {
      char label[48];
      std::snprintf(label, sizeof label, "%d  t=%.3f", f, t);
      sheet->add(label, preview(names, va.width, va.height, frame));
    }
    const auto pixels = static_cast<std::uint64_t>(va.width) * static_cast<std::uint64_t>(va.height);
    progress.update(f + 1, f, pixels * static_cast<std::uint64_t>(f + 1));
  }
  return failures;
}

// The closing report on stderr (not with --quiet).
void print_summary(const MorphOptions& opt, const InputImage& a, const Channels& channels, double seconds,
                   const MorphFailures& failures) {
  std::string list;
  for (const auto& n : channels.names) list += (list.empty() ? "" : ",") + n;
  std::fprintf(stderr, "morph: %d frames of %dx%d (channels %s) in %s, %s\n", opt.frames, a.width, a.height, list.c_str(),
               opt.out_dir.string().c_str(), format_duration(seconds).c_str());
  if (failures.total > 0) {
    std::fprintf(stderr, "morph: %lld output pixels not covered by the in-between lattice (written as 0, alpha 0); most in frame %d: %d\n",
                 failures.total, failures.worst_frame, failures.worst);
  }
}

}  // namespace

int run_morph(const MorphOptions& opt) {
  if (!options_ok(opt)) return kExitInput;
  const InputImage a = read_image(opt.a), b = read_image(opt.b);
  const Channels channels = shared_channels(a, b);
  const std::vector<std::string>& names = channels.names;
  const scenes::MorphLattices lattices = scenes::load_morph_lattices(opt.lattice, a.width, a.height);

  const std::vector<float> pa = select_channels(a, names), pb = select_channels(b, names);
  const int ch = static_cast<int>(names.size());
  const animation::ImageView va{a.width, a.height, ch, pa}, vb{b.width, b.height, ch, pb};
  const animation::ImageMorph morph(lattices.start, lattices.end);

  const ThreadLimit thread_limit(opt.threads);
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec) throw renderer::Error(opt.out_dir.string() + ": cannot create directory: " + ec.message());

  std::optional<report::ContactSheet> sheet;
  if (opt.contact_sheet) sheet.emplace(std::min(opt.frames, 6), std::min(a.width, 240));
  Progress progress(opt.frames, opt.quiet);
  const MorphFailures failures = write_frames(opt, channels, morph, va, vb, sheet, progress);
  if (sheet) sheet->write(opt.out_dir / "contact_sheet.png");
  const double seconds = progress.finish();
  if (!opt.quiet) print_summary(opt, a, channels, seconds, failures);
  return kExitOk;
}

}  // namespace app
