// flythrough verify: a manifest's frames against a fresh render, the files beside it, or the
// frames in another directory; exact by checksum, or within tolerances; differences measured,
// written as images, and reported as text, JSON lines and JUnit XML.
#include "app/commands.h"
#include "app/frame_summary.h"
#include "app/manifest.h"
#include "app/progress.h"
#include "app/render_job.h"
#include "app/shot_input.h"
#include "renderer/atomic_file.h"
#include "renderer/error.h"
#include "renderer/frame_checksum.h"
#include "scenes/error.h"
#include "scenes/shot.h"

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <set>

namespace app {
namespace {

namespace fs = std::filesystem;

// A scratch directory for re-rendered frames, removed with the object.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (fs::temp_directory_path() / "flythrough-verify-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw renderer::Error(tmpl + ": cannot create a scratch directory");
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// How far a checked frame is from its reference: a whole image, or the manifest's thumbnail.
struct Measure {
  std::string reference;  // "render", "file", "golden image" or "manifest thumbnail"
  double max_abs = 0.0, psnr_db = 0.0;
  std::optional<double> differing_fraction;  // only against a whole image
  std::string text;                          // as printed
};

struct Verdict {
  enum class Status { kOk, kWithin, kMismatch, kMissing };
  int frame = 0;
  fs::path file;
  Status status = Status::kOk;
  std::string detail, expected, actual;
  std::optional<Measure> measure;
  double seconds = 0.0;
};

const char* status_name(Verdict::Status s) {
  switch (s) {
    case Verdict::Status::kOk: return "OK";
    case Verdict::Status::kWithin: return "WITHIN";
    case Verdict::Status::kMismatch: return "MISMATCH";
    default: return "MISSING";
  }
}

std::string describe(const renderer::FrameDifference& d) {
  if (!d.comparable) return d.why;
  char buf[256];
  if (std::isinf(d.psnr_db)) std::snprintf(buf, sizeof buf, "max abs diff %.6g (%s at %d,%d), PSNR inf", d.max_abs, d.max_channel.c_str(), d.max_x, d.max_y);
  else std::snprintf(buf, sizeof buf, "max abs diff %.6g (%s at %d,%d), PSNR %.2f dB", d.max_abs, d.max_channel.c_str(), d.max_x, d.max_y, d.psnr_db);
  std::string s = buf;
  s += ", " + std::to_string(d.differing) + " values differ";
  if (!d.why.empty()) s += "; " + d.why;
  return s;
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// Whether `m` passes every tolerance that is set; `why` names the first that fails.
bool within(const Tolerance& t, const Measure& m, std::string& why) {
  if (t.max_abs_diff && !(m.max_abs <= *t.max_abs_diff)) why = "max abs diff above " + format("%g", *t.max_abs_diff);
  else if (t.min_psnr_db && !(m.psnr_db >= *t.min_psnr_db)) why = "PSNR below " + format("%g dB", *t.min_psnr_db);
  else if (t.max_differing_fraction && !m.differing_fraction) why = "--max-differing-fraction needs a whole reference image, not the manifest's thumbnail";
  else if (t.max_differing_fraction && !(*m.differing_fraction <= *t.max_differing_fraction)) {
    why = "differing fraction above " + format("%g", *t.max_differing_fraction);
  }
  return why.empty();
}

// What reading a frame file gave. A missing or unreadable file is an ordinary outcome of a check
// (the frame is reported missing or unreadable), so it is a result, not an exception: no pixels
// and no error when the file does not exist; no pixels and the reader's reason when it cannot
// be read.
struct FileRead {
  std::optional<renderer::FramePixels> pixels;
  std::string error;
};

// Checks frames one by one; loads the shot (and builds its BVH) only when a frame must be rendered.
class Verifier {
 public:
  Verifier(const VerifyOptions& opt, const Manifest& manifest, fs::path dir) : opt_(opt), manifest_(manifest), dir_(std::move(dir)) {}
  Verdict check(int frame, const ManifestFrame& entry);
  bool rendered_any() const { return renderer_ != nullptr; }

 private:
  renderer::FramePixels render(int frame);
  FileRead read(const fs::path& file) const;
  std::optional<Measure> measure(const renderer::FramePixels& checked, const renderer::FramePixels* image, const std::string& reference,
                                 const ManifestFrame& entry, std::string& line);

  const VerifyOptions& opt_;
  const Manifest& manifest_;
  fs::path dir_;
  std::unique_ptr<RenderJob> job_;
  std::unique_ptr<FrameRenderer> renderer_;
  std::unique_ptr<ScratchDir> scratch_;
};

renderer::FramePixels Verifier::render(int f) {
  if (!renderer_) {
    const RenderRecipe& recipe = manifest_.recipe;
    RenderOptions ro;
    if (opt_.shot) ro.shot = *opt_.shot;
    else if (recipe.shot) ro.shot = fs::path(*recipe.shot).is_absolute() ? fs::path(*recipe.shot) : dir_ / *recipe.shot;
    ro.resolution = std::make_pair(recipe.width, recipe.height);
    ro.spp = recipe.spp;
    ro.fps = recipe.fps;
    ro.integrator = recipe.integrator;
    ro.aovs = recipe.aovs;
    ro.device = effective_device(opt_.device, recipe.portable);
    job_ = std::make_unique<RenderJob>(prepare_job(ro));
    job_->shot.output.name = recipe.name;
    if (job_->hash != manifest_.shot_hash) {
      std::fprintf(stderr, "flythrough: warning: %s: the shot or its input files changed since the manifest was written (shot hash differs)\n",
                   opt_.manifest.string().c_str());
    }
    renderer_ = std::make_unique<FrameRenderer>(*job_, opt_.threads);
    scratch_ = std::make_unique<ScratchDir>();
  }
  const RenderedFrame r = renderer_->render(f);
  const fs::path tmp = scratch_->path() / ("frame." + std::to_string(f) + ".exr");
  renderer_->write(r, tmp);  // through the EXR writer, exactly as render does
  renderer::FramePixels p = renderer::read_frame_pixels(tmp);
  fs::remove(tmp);
  return p;
}

FileRead Verifier::read(const fs::path& file) const {
  std::error_code ec;
  if (!fs::exists(file, ec)) return {};
  try {
    return {renderer::read_frame_pixels(file), ""};
  } catch (const renderer::Error& e) {
    return {std::nullopt, e.what()};
  }
}

// `checked` against a whole `image` (with a difference image) or, without one, against the
// manifest's thumbnail of the frame; appends the description to `line`.
std::optional<Measure> Verifier::measure(const renderer::FramePixels& checked, const renderer::FramePixels* image, const std::string& reference,
                                         const ManifestFrame& entry, std::string& line) {
  Measure m;
  if (image) {
    const renderer::FrameDifference d = renderer::compare_frames(*image, checked);
    line += "; against the " + reference + ": " + describe(d);
    if (!d.comparable) return std::nullopt;
    const std::size_t values = static_cast<std::size_t>(checked.width) * static_cast<std::size_t>(checked.height) * checked.channels.size();
    m = {reference, d.max_abs, d.psnr_db, values ? static_cast<double>(d.differing) / static_cast<double>(values) : 0.0, ""};
    line += ", differing fraction " + format("%.3g", *m.differing_fraction);
    if (d.differing > 0) {
      std::error_code ec;
      const fs::path diff_dir = opt_.diff_dir ? *opt_.diff_dir : dir_ / "verify-diff";
      fs::create_directories(diff_dir, ec);
      const fs::path diff = diff_dir / (fs::path(entry.file).stem().string() + ".diff.exr");
      try {
        renderer::write_difference_exr(diff, *image, checked);
        line += "; difference image " + diff.string();
      } catch (const renderer::Error& e) {
        line += std::string("; no difference image: ") + e.what();
      }
    }
    return m;
  }
  if (!entry.summary) {
    line += "; no reference image or thumbnail to measure the difference with";
    return std::nullopt;
  }
  const SummaryDifference d = compare_summaries(*entry.summary, summarize(checked));
  if (!d.comparable) {
    line += "; against the manifest thumbnail: " + d.why;
    return std::nullopt;
  }
  m = {"manifest thumbnail", d.max_abs, d.psnr_db, std::nullopt, ""};
  line += "; against the manifest thumbnail (" + std::to_string(entry.summary->thumb_width) + "x" + std::to_string(entry.summary->thumb_height) +
          " cells and channel means): max abs diff " + format("%.6g", d.max_abs) +
          (std::isinf(d.psnr_db) ? std::string(", PSNR inf") : ", PSNR " + format("%.2f dB", d.psnr_db));
  return m;
}

Verdict Verifier::check(int f, const ManifestFrame& entry) {
  const auto t0 = std::chrono::steady_clock::now();
  Verdict v;
  v.frame = f;
  v.expected = entry.checksum;
  const fs::path beside = dir_ / entry.file;  // the manifest's own copy, when present
  v.file = opt_.against ? *opt_.against / entry.file : beside;
  std::optional<renderer::FramePixels> checked, image;
  std::string problem, reference, read_error;  // read_error: why the checked or beside file is unreadable
  if (opt_.against || opt_.files) {
    FileRead file = read(v.file);
    checked = std::move(file.pixels);
    read_error = file.error;
    if (!checked && file.error.empty()) {
      v.status = Verdict::Status::kMissing;
      return v;
    }
    if (!checked) problem = "file unreadable: " + file.error;
    else if ((v.actual = renderer::frame_checksum(*checked)) != entry.checksum) problem = "file != manifest";
    if (checked && !problem.empty()) {
      if (opt_.against) image = read(beside).pixels, reference = "golden image";  // an unreadable one is only not used
      if (image && renderer::frame_checksum(*image) != entry.checksum) image.reset();  // not the golden one
      if (opt_.files) {
        try {
          image = render(f), reference = "render";  // the reference the manifest describes
        } catch (const std::exception& e) {
          problem += std::string("; cannot render it for a comparison: ") + e.what();
        }
      }
    }
  } else {
    checked = render(f);
    if ((v.actual = renderer::frame_checksum(*checked)) != entry.checksum) problem = "render != manifest";
    FileRead file = read(beside);
    image = std::move(file.pixels), reference = "file";
    read_error = file.error;
    if (!file.error.empty()) problem += std::string(problem.empty() ? "" : "; ") + "file unreadable: " + file.error;
    else if (image && renderer::frame_checksum(*image) != entry.checksum) problem += std::string(problem.empty() ? "" : "; ") + "file != manifest";
    if (problem.empty()) image.reset();
  }
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (problem.empty()) return v;
  std::string line = problem;
  if (checked) v.measure = measure(*checked, image ? &*image : nullptr, reference, entry, line);
  std::string why;
  const bool tolerated = opt_.tolerance.any() && checked && v.measure && read_error.empty() && within(opt_.tolerance, *v.measure, why);
  v.status = tolerated ? Verdict::Status::kWithin : Verdict::Status::kMismatch;
  if (opt_.tolerance.any() && v.measure && !tolerated && !why.empty()) line += "; outside the tolerance: " + why;
  v.detail = line;
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return v;
}

// Native-mode checksums differ between Embree kernel ISAs: when rendered frames mismatch and
// were recorded under another ISA than this machine uses, that is the likely cause.
void explain_isa_mismatch(const VerifyOptions& opt, const RenderRecipe& recipe, const std::set<std::string>& isas) {
  const std::string isa = embree_isa(effective_device(opt.device, recipe.portable));
  std::string others;
  for (const std::string& i : isas) {
    if (i.empty() || i == isa) continue;
    if (!others.empty()) others += ", ";
    others += i;
  }
  if (recipe.portable || others.empty()) return;
  std::fprintf(stderr,
               "flythrough: note: %s: the mismatching frames were rendered in native mode with Embree's %s kernels, this machine "
               "uses %s; native checksums differ between kernel ISAs, so this is the likely cause. Render with --portable for "
               "checksums that match on every x86-64 CPU.\n",
               opt.manifest.string().c_str(), others.c_str(), isa.c_str());
}

nlohmann::json verdict_json(const Verdict& v) {
  std::string status = status_name(v.status);
  for (char& c : status) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  nlohmann::json j = {{"frame", v.frame}, {"file", v.file.string()}, {"status", status}, {"expected", v.expected},
                      {"actual", v.actual}, {"time_s", v.seconds}, {"detail", v.detail}};
  if (v.measure) {
    j["reference"] = v.measure->reference;
    j["max_abs_diff"] = v.measure->max_abs;
    j["psnr_db"] = std::isinf(v.measure->psnr_db) ? nlohmann::json("inf") : nlohmann::json(v.measure->psnr_db);
    if (v.measure->differing_fraction) j["differing_fraction"] = *v.measure->differing_fraction;
  }
  return j;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') ? ' ' : c;
    }
  }
  return o;
}

// JUnit XML (as GitLab, Jenkins and GitHub test reporters read it): one test suite named after
// the manifest, one test case per frame; MISMATCH and MISSING are failures with the details.
void write_junit(const fs::path& path, const fs::path& manifest, const std::vector<Verdict>& verdicts, double seconds) {
  std::size_t failures = 0;
  for (const Verdict& v : verdicts) failures += v.status == Verdict::Status::kMismatch || v.status == Verdict::Status::kMissing;
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"" + std::to_string(verdicts.size()) + "\" failures=\"" +
                  std::to_string(failures) + "\" time=\"" + format("%.3f", seconds) + "\">\n";
  x += "  <testsuite name=\"flythrough verify " + xml_escape(manifest.string()) + "\" tests=\"" + std::to_string(verdicts.size()) +
       "\" failures=\"" + std::to_string(failures) + "\" errors=\"0\" skipped=\"0\" time=\"" + format("%.3f", seconds) + "\">\n";
  for (const Verdict& v : verdicts) {
    x += "    <testcase classname=\"flythrough.verify\" name=\"" + xml_escape(v.file.filename().string()) + "\" file=\"" + xml_escape(v.file.string()) +
         "\" time=\"" + format("%.3f", v.seconds) + "\"";
    const bool failed = v.status == Verdict::Status::kMismatch || v.status == Verdict::Status::kMissing;
    if (!failed && v.detail.empty()) {
      x += "/>\n";
      continue;
    }
    x += ">\n";
    const std::string text = std::string(status_name(v.status)) + (v.detail.empty() ? "" : ": ") + v.detail;
    if (failed) x += "      <failure message=\"" + xml_escape(text) + "\" type=\"" + status_name(v.status) + "\">" + xml_escape(text) + "</failure>\n";
    else x += "      <system-out>" + xml_escape(text) + "</system-out>\n";
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  renderer::write_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp);
    out << x;
    if (!out.flush()) throw renderer::Error(path.string() + ": cannot write the JUnit report");
  });
}

// Where the JSON lines go ("-": stdout, the text report then goes to stderr).
std::FILE* open_log(const std::optional<fs::path>& path) {
  if (!path) return nullptr;
  if (*path == "-") return stdout;
  std::FILE* f = std::fopen(path->c_str(), "w");
  if (f == nullptr) throw renderer::Error(path->string() + ": cannot open the log file: " + std::strerror(errno));
  return f;
}

}  // namespace

int run_verify(const VerifyOptions& opt) {
  const std::optional<Manifest> manifest = read_manifest_file(opt.manifest);
  if (!manifest) throw scenes::InputError(opt.manifest.string(), "", "no such manifest");
  embree_device_config(0, opt.device);  // a bad --embree-config is an input error before any frame
  if (opt.against && !fs::is_directory(*opt.against)) throw scenes::InputError("--against", "", "expected a directory of frames: " + opt.against->string());
  const fs::path dir = opt.manifest.has_parent_path() ? opt.manifest.parent_path() : fs::path(".");
  const ThreadLimit thread_limit(opt.threads);
  std::FILE* log = open_log(opt.log_json);
  std::FILE* report = log == stdout ? stderr : stdout;
  const bool renders = !opt.files && !opt.against;
  Progress progress(static_cast<int>(manifest->frames.size()), opt.quiet || !renders);
  Verifier verifier(opt, *manifest, dir);
  std::vector<Verdict> verdicts;
  std::set<std::string> mismatched_isas;  // native-mode frames that differ, by the ISA that rendered them
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t samples = 0;
  auto emit = [&](const Verdict& v) {
    const std::string line = v.file.string() + "  " + status_name(v.status) + (v.detail.empty() ? "" : "  " + v.detail);
    std::fprintf(report, "%s\n", line.c_str());
    if (log) std::fprintf(log, "%s\n", verdict_json(v).dump().c_str());
    verdicts.push_back(v);
  };
  for (const auto& [f, entry] : manifest->frames) {
    const Verdict v = verifier.check(f, entry);
    if (v.status == Verdict::Status::kMismatch && renders) mismatched_isas.insert(entry.isa);
    emit(v);
    const RenderRecipe& r = manifest->recipe;
    samples += static_cast<std::uint64_t>(r.width) * static_cast<std::uint64_t>(r.height) * static_cast<std::uint64_t>(r.spp);
    progress.update(static_cast<int>(verdicts.size()), f, samples);
  }
  progress.finish();
  // Frames a render of this shot planned (a shard that never ran, a crashed process) but that no process recorded.
  for (int f : manifest->planned) {
    if (manifest->frames.count(f)) continue;
    emit({.frame = f, .file = (opt.against ? *opt.against : dir) / scenes::frame_file_name(manifest->recipe.name, f), .status = Verdict::Status::kMissing,
          .detail = "planned but never recorded in the manifest", .expected = "", .actual = "", .measure = std::nullopt, .seconds = 0.0});
  }
  std::fflush(report);
  if (log && log != stdout) std::fclose(log);
  explain_isa_mismatch(opt, manifest->recipe, mismatched_isas);
  int count[4] = {};
  for (const Verdict& v : verdicts) ++count[static_cast<int>(v.status)];
  if (opt.junit) write_junit(*opt.junit, opt.manifest, verdicts, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (!opt.quiet) {
    std::fprintf(stderr, "flythrough: verify %s: %d OK, %d within tolerance, %d mismatch, %d missing (%s)\n", opt.manifest.string().c_str(),
                 count[0], count[1], count[2], count[3], opt.against ? "frames in another directory" : opt.files ? "files against the manifest" : "rendered again");
  }
  return count[2] + count[3] > 0 ? kExitRuntime : kExitOk;
}

}  // namespace app
