#include "app/manifest.h"

#include "renderer/atomic_file.h"
#include "renderer/error.h"
#include "scenes/error.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdio>
#include <type_traits>
#include <limits>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kFormat = "flythrough-manifest";
constexpr const char* kChecksumMethod = "flythrough-frame-checksum/1 sha256";

std::string short_hash(const std::string& h) { return h.substr(0, 12); }

[[noreturn]] void conflict(const fs::path& dir, const std::string& theirs, const std::string& mine) {
  throw renderer::Error((dir / kManifestName).string() + ": the frames in this directory belong to another shot (shot hash " +
                        short_hash(theirs) + "..., this render " + short_hash(mine) +
                        "...); refusing to overwrite them: pass --overwrite to replace them, or choose another --out directory");
}

// An integer of type T, only from a JSON integer in T's range (nlohmann's own conversion of a
// float such as 2e19 to int is undefined behaviour).
template <typename T>
T checked_integer(const json& v, const std::string& file, const std::string& where) {
  const bool fits = v.is_number_unsigned() ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max())
                    : v.is_number_integer() ? v.get<std::int64_t>() >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
                                                  (v.get<std::int64_t>() < 0 || static_cast<std::uint64_t>(v.get<std::int64_t>()) <=
                                                                                     static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
                                            : false;
  if (!v.is_number()) throw scenes::InputError(file, where, "has the wrong type in the manifest (expected an integer)");
  if (!fits) throw scenes::InputError(file, where, "expected an integer in the range of its field");
  return v.is_number_unsigned() ? static_cast<T>(v.get<std::uint64_t>()) : static_cast<T>(v.get<std::int64_t>());
}

template <typename T>
struct is_int_vector : std::false_type {};
template <>
struct is_int_vector<std::vector<int>> : std::true_type {};

// Typed access with a JSON pointer in every error.
template <typename T>
T get(const json& j, const char* key, const std::string& file, const std::string& where) {
  const auto it = j.find(key);
  const std::string at = where + "/" + key;
  if (it == j.end()) throw scenes::InputError(file, at, "missing in the manifest");
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    return checked_integer<T>(*it, file, at);
  } else if constexpr (is_int_vector<T>::value) {
    if (!it->is_array()) throw scenes::InputError(file, at, "has the wrong type in the manifest");
    T out;
    for (std::size_t i = 0; i < it->size(); ++i) out.push_back(checked_integer<int>((*it)[i], file, at + "/" + std::to_string(i)));
    return out;
  } else {
    try {
      return it->get<T>();
    } catch (const json::exception&) {
      throw scenes::InputError(file, at, "has the wrong type in the manifest");
    }
  }
}

// 7 significant digits (float precision), printed as the shortest decimal that reads back the same.
double float_digits(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  return std::strtod(buf, nullptr);
}

json summary_json(const FrameSummary& s) {
  json mean = json::object();
  for (const auto& [name, m] : s.mean) mean[name] = float_digits(m);
  std::vector<double> values;
  for (double v : s.thumb) values.push_back(float_digits(v));
  return {{"size", {s.width, s.height}},
          {"mean", mean},
          {"thumbnail", {{"size", {s.thumb_width, s.thumb_height}}, {"channels", s.thumb_channels}, {"values", values}}}};
}

FrameSummary parse_summary(const json& j, const std::string& name, const std::string& where) {
  if (!j.is_object()) throw scenes::InputError(name, where, "expected an object");
  FrameSummary s;
  const auto size = get<std::vector<int>>(j, "size", name, where);
  const json thumb = get<json>(j, "thumbnail", name, where);
  if (!thumb.is_object()) throw scenes::InputError(name, where + "/thumbnail", "expected an object");
  const auto tsize = get<std::vector<int>>(thumb, "size", name, where + "/thumbnail");
  s.mean = get<std::map<std::string, double>>(j, "mean", name, where);
  s.thumb_channels = get<std::vector<std::string>>(thumb, "channels", name, where + "/thumbnail");
  s.thumb = get<std::vector<double>>(thumb, "values", name, where + "/thumbnail");
  if (size.size() != 2 || tsize.size() != 2 || tsize[0] < 0 || tsize[1] < 0 ||
      s.thumb.size() != static_cast<std::size_t>(tsize[0]) * static_cast<std::size_t>(tsize[1]) * s.thumb_channels.size()) {
    throw scenes::InputError(name, where + "/thumbnail", "expected size [W, H] and W x H x channels values");
  }
  s.width = size[0], s.height = size[1], s.thumb_width = tsize[0], s.thumb_height = tsize[1];
  return s;
}

json frame_json(const ManifestFrame& e) {
  json j = {{"frame", e.frame}, {"file", e.file},   {"checksum", e.checksum}, {"render_s", e.render_s},
            {"samples", e.samples}, {"rays", e.rays}, {"host", e.host}, {"isa", e.isa}, {"cpu", e.cpu}};
  if (e.summary) j["summary"] = summary_json(*e.summary);
  return j;
}

ManifestFrame parse_frame(const json& e, const std::string& name, const std::string& where) {
  if (!e.is_object()) throw scenes::InputError(name, where, "expected an object");
  ManifestFrame f;
  f.frame = get<int>(e, "frame", name, where);
  f.file = get<std::string>(e, "file", name, where);
  if (f.file.empty() || f.file.find('/') != std::string::npos) {
    throw scenes::InputError(name, where + "/file", "expected a file name inside the manifest's directory");
  }
  f.checksum = get<std::string>(e, "checksum", name, where);
  if (f.checksum.size() != 64 || f.checksum.find_first_not_of("0123456789abcdef") != std::string::npos) {
    throw scenes::InputError(name, where + "/checksum", "expected 64 lower-case hex digits (a SHA-256)");
  }
  f.render_s = get<double>(e, "render_s", name, where);
  f.samples = get<std::uint64_t>(e, "samples", name, where);
  f.rays = get<std::uint64_t>(e, "rays", name, where);
  f.host = get<std::string>(e, "host", name, where);
  if (e.contains("isa")) f.isa = get<std::string>(e, "isa", name, where);  // older manifests have neither
  if (e.contains("cpu")) f.cpu = get<std::string>(e, "cpu", name, where);
  if (e.contains("summary")) f.summary = parse_summary(e["summary"], name, where + "/summary");
  return f;
}

}  // namespace

std::string manifest_json(const Manifest& m) {
  const RenderRecipe& r = m.recipe;
  json render = {{"shot", r.shot ? json(*r.shot) : json(nullptr)}, {"name", r.name}, {"resolution", {r.width, r.height}},
                 {"spp", r.spp}, {"integrator", r.integrator}, {"fps", r.fps}, {"aovs", r.aovs}, {"portable", r.portable}};
  const json doc = {{"format", kFormat},       {"version", 1},    {"program", m.program},
                    {"checksum", kChecksumMethod}, {"shot_hash", m.shot_hash}, {"render", render},
                    {"planned", json(std::vector<int>(m.planned.begin(), m.planned.end()))}, {"frames", json::array()}};
  // Pretty-printed, but one line per frame: a frame's summary would otherwise take hundreds.
  std::string text = doc.dump(2);
  const std::string empty = "\"frames\": []";
  const std::size_t at = text.rfind(empty);
  std::string frames = "\"frames\": [";
  for (auto it = m.frames.begin(); it != m.frames.end(); ++it) {
    frames += it == m.frames.begin() ? "\n    " : ",\n    ";
    frames += frame_json(it->second).dump();
  }
  frames += m.frames.empty() ? "]" : "\n  ]";
  text.replace(at, empty.size(), frames);
  return text + "\n";
}

namespace {

std::optional<Manifest> read_manifest_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) {
    std::error_code ec;
    if (!fs::exists(file, ec)) return std::nullopt;
    throw scenes::InputError(file.string(), "", std::string("cannot read: ") + std::strerror(errno));
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string name = file.string();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::exception& e) {  // syntax, and numbers out of range (1e999)
    throw scenes::InputError(name, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"].get<std::string>() != kFormat) {
    throw scenes::InputError(name, "/format", std::string("expected \"") + kFormat + "\": not a flythrough manifest");
  }
  if (get<int>(j, "version", name, "") != 1) throw scenes::InputError(name, "/version", "expected 1 (manifest written by a newer flythrough?)");
  if (get<std::string>(j, "checksum", name, "") != kChecksumMethod) {
    throw scenes::InputError(name, "/checksum", std::string("expected \"") + kChecksumMethod + "\"");
  }
  Manifest m;
  m.program = get<std::string>(j, "program", name, "");
  m.shot_hash = get<std::string>(j, "shot_hash", name, "");
  const json render = get<json>(j, "render", name, "");
  if (!render.is_object()) throw scenes::InputError(name, "/render", "expected an object");
  RenderRecipe& r = m.recipe;
  if (render.contains("shot") && !render["shot"].is_null()) r.shot = get<std::string>(render, "shot", name, "/render");
  r.name = get<std::string>(render, "name", name, "/render");
  const auto res = get<std::vector<int>>(render, "resolution", name, "/render");
  if (res.size() != 2) throw scenes::InputError(name, "/render/resolution", "expected [width, height]");
  r.width = res[0];
  r.height = res[1];
  r.spp = get<int>(render, "spp", name, "/render");
  r.integrator = get<std::string>(render, "integrator", name, "/render");
  r.fps = get<double>(render, "fps", name, "/render");
  r.aovs = get<std::vector<std::string>>(render, "aovs", name, "/render");
  if (render.contains("portable")) r.portable = get<bool>(render, "portable", name, "/render");
  if (j.contains("planned")) {
    for (int f : get<std::vector<int>>(j, "planned", name, "")) m.planned.insert(f);
  }
  const json frames = get<json>(j, "frames", name, "");
  if (!frames.is_array()) throw scenes::InputError(name, "/frames", "expected an array");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string where = "/frames/" + std::to_string(i);
    const ManifestFrame f = parse_frame(frames[i], name, where);
    if (!m.frames.emplace(f.frame, f).second) throw scenes::InputError(name, where + "/frame", "frame listed twice");
  }
  return m;
}

// The journal beside a manifest: DIR/.manifest.json.journal.
fs::path journal_of(const fs::path& manifest_file) {
  std::string name(1, '.');
  name += manifest_file.filename().string();
  name += ".journal";
  return manifest_file.parent_path() / name;
}

// The journal's claim line (its first): the shot hash it records frames of.
std::string journal_header(const std::string& shot_hash) { return json({{"journal", kFormat}, {"shot_hash", shot_hash}}).dump() + "\n"; }

// The shot hash of the journal's first line; empty when there is no journal or no valid line.
std::string journal_shot(const fs::path& journal) {
  std::ifstream in(journal);
  std::string line;
  if (!in || !std::getline(in, line) || in.eof()) return "";  // a first line without its newline is torn
  const json j = json::parse(line, nullptr, false);
  return j.is_object() && j.contains("shot_hash") && j["shot_hash"].is_string() ? j["shot_hash"].get<std::string>() : "";
}

// Applies the journal's complete frame lines to m when the journal records m's shot. A line
// that does not parse (torn by a crash while it was appended, so never acknowledged) is skipped.
void apply_journal(const fs::path& journal, Manifest& m) {
  if (journal_shot(journal) != m.shot_hash) return;
  std::ifstream in(journal);
  std::string line;
  std::getline(in, line);  // the claim
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: torn
    const json j = json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("frame")) continue;
    try {
      const ManifestFrame f = parse_frame(j["frame"], journal.string(), "");
      m.frames[f.frame] = f;
    } catch (const scenes::InputError&) {
      continue;
    }
  }
}

// Appends one line and fsyncs it; starts on a new line if the last append was torn.
void append_line(const fs::path& file, const std::string& line) {
  const int fd = ::open(file.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw renderer::Error(file.string() + ": cannot open the manifest journal: " + std::strerror(errno));
  const off_t size = ::lseek(fd, 0, SEEK_END);
  char last = '\n';
  if (size > 0 && ::pread(fd, &last, 1, size - 1) != 1) last = '\n';
  std::string text;
  if (last != '\n') text.push_back('\n');
  text += line;
  std::size_t done = 0;
  int err = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (err == 0 && ::fdatasync(fd) != 0) err = errno;
  ::close(fd);
  if (err != 0) throw renderer::Error(file.string() + ": cannot record a frame: " + std::strerror(err));
}

}  // namespace

std::optional<Manifest> read_manifest_file(const fs::path& file) {
  std::optional<Manifest> m = read_manifest_json(file);
  if (m) apply_journal(journal_of(file), *m);
  return m;
}

std::optional<Manifest> read_manifest(const fs::path& dir) { return read_manifest_file(dir / kManifestName); }

ManifestLock::ManifestLock(const fs::path& dir) {
  const fs::path lock = dir / ".manifest.json.lock";
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw renderer::Error(dir.string() + ": cannot write in the output directory (creating " + lock.filename().string() +
                          "): " + std::strerror(errno));
  }
  while (::flock(fd_, LOCK_EX) != 0) {
    if (errno == EINTR) continue;
    const int err = errno;
    ::close(fd_);
    throw renderer::Error(lock.string() + ": cannot lock: " + std::strerror(err));
  }
}

ManifestLock::~ManifestLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

namespace {

// Under the lock: the directory's manifest, for a render that will write into it. A manifest that
// cannot be read (truncated, edited by hand into invalid JSON or fields) blocks the render with
// a hint, or, with `overwrite`, is renamed to manifest.json.corrupt (kept for inspection; its
// journal removed) with one warning, and the render starts a new one.
std::optional<Manifest> read_for_render(const fs::path& dir, bool overwrite) {
  try {
    return read_manifest(dir);
  } catch (const scenes::InputError& e) {
    const fs::path file = dir / kManifestName, aside = dir / (std::string(kManifestName) + ".corrupt");
    if (!overwrite) {
      throw scenes::InputError(e.file(), e.where(), e.message() + "; pass --overwrite to set it aside as " + aside.filename().string() +
                                                        " and render the frames again, or restore it");
    }
    fs::rename(file, aside);
    std::error_code ec;
    fs::remove(journal_of(file), ec);
    std::fprintf(stderr, "flythrough: warning: %s: %s; set aside as %s, starting a new manifest (--overwrite)\n", file.c_str(),
                 scenes::clip_for_message(e.message()).c_str(), aside.c_str());
    return std::nullopt;
  }
}

}  // namespace

std::optional<Manifest> check_manifest(const fs::path& dir, const std::string& shot_hash, bool overwrite) {
  const ManifestLock lock(dir);
  std::optional<Manifest> m = read_for_render(dir, overwrite);
  if (m && m->shot_hash != shot_hash) {
    if (!overwrite) conflict(dir, m->shot_hash, shot_hash);
    return std::nullopt;
  }
  return m;
}

namespace {

// Under the lock: the directory's manifest (with its journal) merged with `header` and written
// atomically, and a fresh journal claiming the directory for header's shot. Returns what was
// there for the same shot (nullopt: nothing, or another shot's, replaced when `overwrite`).
std::optional<Manifest> claim_locked(const fs::path& dir, const Manifest& header, bool overwrite) {
  std::optional<Manifest> current = read_for_render(dir, overwrite);
  if (current && current->shot_hash != header.shot_hash) {
    if (!overwrite) conflict(dir, current->shot_hash, header.shot_hash);
    current.reset();
  }
  Manifest out = header;
  out.frames.clear();
  if (current) {
    out.frames = current->frames;
    out.planned.insert(current->planned.begin(), current->planned.end());
  }
  renderer::write_file_atomically(dir / kManifestName, manifest_json(out));
  renderer::write_file_atomically(journal_of(dir / kManifestName), journal_header(header.shot_hash));
  return current;
}

}  // namespace

std::optional<Manifest> claim_manifest(const fs::path& dir, const Manifest& header, bool overwrite) {
  const ManifestLock lock(dir);
  std::optional<Manifest> previous = claim_locked(dir, header, overwrite);
  renderer::remove_stale_temporaries(dir);  // what an earlier render killed with -9 left behind
  return previous;
}

void record_frame(const fs::path& dir, const Manifest& header, const ManifestFrame& frame, bool overwrite) {
  const ManifestLock lock(dir);
  const fs::path journal = journal_of(dir / kManifestName);
  std::error_code ec;
  // The first record, another shot's journal, or a manifest removed since the claim: claim first.
  if (journal_shot(journal) != header.shot_hash || !fs::exists(dir / kManifestName, ec)) claim_locked(dir, header, overwrite);
  append_line(journal, json({{"frame", frame_json(frame)}}).dump() + "\n");
}

void merge_journal(const fs::path& dir) {
  const ManifestLock lock(dir);
  const std::optional<Manifest> m = read_manifest(dir);
  if (!m) return;
  renderer::write_file_atomically(dir / kManifestName, manifest_json(*m));
  renderer::write_file_atomically(journal_of(dir / kManifestName), journal_header(m->shot_hash));
}

}  // namespace app
