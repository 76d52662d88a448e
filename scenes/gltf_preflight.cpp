#include "scenes/gltf_preflight.h"

#include "scenes/error.h"
#include "portable/constants.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace scenes {
namespace {

using nlohmann::json;

std::uint32_t le32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);  // glTF is little-endian, and so is every supported CPU
  return v;
}

class Checker {
 public:
  Checker(const json& doc, const std::string& file) : doc_(doc), file_(file) {}

  void run() {
    asset();
    const std::vector<std::uint64_t> buffer_lengths = buffers();
    buffer_views(buffer_lengths);
    accessors();
    images();
    materials_used();
    cameras();
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& what) const { throw InputError(file_, where, what); }

  const json* array(const char* key) const {
    const auto it = doc_.find(key);
    if (it == doc_.end()) return nullptr;
    if (!it->is_array()) fail(key, "expected an array");
    return &*it;
  }
  // The non-negative integer at obj[key], or `fallback` when absent.
  std::uint64_t count(const json& obj, const char* key, const std::string& where, std::uint64_t fallback) const {
    const auto it = obj.find(key);
    if (it == obj.end()) return fallback;
    if (it->is_number_unsigned()) return it->get<std::uint64_t>();
    if (it->is_number_integer()) fail(where + "." + key, "must not be negative, got " + std::to_string(it->get<std::int64_t>()));
    fail(where + "." + key, "expected a non-negative integer");
  }
  std::int64_t index(const json& obj, const char* key, const std::string& where, std::size_t size) const {
    const auto it = obj.find(key);
    if (it == obj.end()) return -1;
    if (!it->is_number_integer() || it->get<std::int64_t>() < 0 || static_cast<std::uint64_t>(it->get<std::int64_t>()) >= size) {
      fail(where + "." + key, "refers to no existing element (" + it->dump().substr(0, 40) + ")");
    }
    return it->get<std::int64_t>();
  }
  const json& object_at(const json& arr, std::size_t i, const std::string& where) const {
    if (!arr[i].is_object()) fail(where, "expected an object");
    return arr[i];
  }

  std::vector<std::uint64_t> buffers() const {
    std::vector<std::uint64_t> lengths;
    if (const json* a = array("buffers")) {
      for (std::size_t i = 0; i < a->size(); ++i) {
        const std::string where = "buffers[" + std::to_string(i) + "]";
        lengths.push_back(count(object_at(*a, i, where), "byteLength", where, 0));
      }
    }
    return lengths;
  }
  void buffer_views(const std::vector<std::uint64_t>& lengths) {
    const json* a = array("bufferViews");
    if (!a) return;
    views_ = a->size();
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string where = "bufferViews[" + std::to_string(i) + "]";
      const json& v = object_at(*a, i, where);
      const std::int64_t b = index(v, "buffer", where, lengths.size());
      if (b < 0) fail(where + ".buffer", "missing");
      const std::uint64_t offset = count(v, "byteOffset", where, 0);
      const std::uint64_t length = count(v, "byteLength", where, 0);
      count(v, "byteStride", where, 0);
      const std::uint64_t cap = lengths[static_cast<std::size_t>(b)];
      if (offset > cap || length > cap - offset) {
        fail(where, "bytes " + std::to_string(offset) + " + " + std::to_string(length) + " run past the end of buffers[" + std::to_string(b) +
                        "] (byteLength " + std::to_string(cap) + ")");
      }
    }
  }
  void accessors() const {
    const json* a = array("accessors");
    if (!a) return;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string where = "accessors[" + std::to_string(i) + "]";
      const json& acc = object_at(*a, i, where);
      count(acc, "byteOffset", where, 0);
      count(acc, "count", where, 0);
      const auto sp = acc.find("sparse");
      if (sp == acc.end() || !sp->is_object()) continue;
      count(*sp, "count", where + ".sparse", 0);
      for (const char* part : {"indices", "values"}) {
        const auto p = sp->find(part);
        if (p != sp->end() && p->is_object()) count(*p, "byteOffset", where + ".sparse." + part, 0);
      }
    }
  }
  void images() const {
    const json* a = array("images");
    if (!a) return;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string where = "images[" + std::to_string(i) + "]";
      index(object_at(*a, i, where), "bufferView", where, views_);
    }
  }

  // asset.version "2.x" (and minVersion, where given, at most 2.0): a glTF 3 file would be
  // read by 2.0's rules into a plausible but wrong scene.
  void asset() const {
    const auto a = doc_.find("asset");
    if (a == doc_.end() || !a->is_object()) fail("asset", "missing (every glTF file has asset.version)");
    for (const char* key : {"version", "minVersion"}) {
      const auto v = a->find(key);
      if (v == a->end()) {
        if (std::string(key) == "version") fail("asset.version", "missing");
        continue;
      }
      const std::string text = v->is_string() ? v->get<std::string>() : std::string();
      const bool two = text.rfind("2.", 0) == 0 && (std::string(key) == "version" || text == "2.0");
      if (!two) fail(std::string("asset.") + key, "this loader reads glTF 2.0; the file asks for " + clip_for_message(v->dump(), 40));
    }
  }
  // Every primitive's material names an existing material (tinygltf keeps the index as given).
  void materials_used() const {
    const json* meshes = array("meshes");
    if (!meshes) return;
    const json* mats = array("materials");
    const std::size_t count = mats ? mats->size() : 0;
    for (std::size_t m = 0; m < meshes->size(); ++m) {
      const std::string mwhere = "meshes[" + std::to_string(m) + "]";
      const auto prims = object_at(*meshes, m, mwhere).find("primitives");
      if (prims == (*meshes)[m].end() || !prims->is_array()) continue;
      for (std::size_t p = 0; p < prims->size(); ++p) {
        const std::string where = mwhere + ".primitives[" + std::to_string(p) + "]";
        index(object_at(*prims, p, where), "material", where, count);
      }
    }
  }
  // Perspective cameras: yfov in (0, pi), znear > 0, aspectRatio and zfar > 0 where given;
  // orthographic: xmag and ymag non-zero (glTF 2.0's own rules, so a camera a shot uses means
  // something).
  void cameras() const {
    const json* a = array("cameras");
    if (!a) return;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string where = "cameras[" + std::to_string(i) + "]";
      const json& cam = object_at(*a, i, where);
      auto number = [&](const json& o, const char* key, const std::string& at, bool required) -> std::optional<double> {
        const auto it = o.find(key);
        if (it == o.end()) {
          if (required) fail(at + "." + key, "missing");
          return std::nullopt;
        }
        if (!it->is_number()) fail(at + "." + key, "expected a number");
        return it->get<double>();
      };
      for (const char* kind : {"perspective", "orthographic"}) {
        const auto it = cam.find(kind);
        if (it == cam.end() || !it->is_object()) continue;
        const std::string at = where + "." + kind;
        if (std::string(kind) == "perspective") {
          const double yfov = *number(*it, "yfov", at, true);
          if (!(yfov > 0.0 && yfov < constants::kPi)) fail(at + ".yfov", "expected a vertical field of view in radians in (0, pi), got " + json(yfov).dump());
          if (!(*number(*it, "znear", at, true) > 0.0)) fail(at + ".znear", "expected a near distance > 0");
          for (const char* key : {"aspectRatio", "zfar"}) {
            const auto v = number(*it, key, at, false);
            if (v && !(*v > 0.0)) fail(at + "." + key, "expected a number > 0");
          }
        } else {
          for (const char* key : {"xmag", "ymag"}) {
            if (*number(*it, key, at, true) == 0.0) fail(at + "." + key, "expected a non-zero magnification");
          }
        }
      }
    }
  }

  const json& doc_;
  const std::string& file_;
  std::size_t views_ = 0;
};

}  // namespace

std::string_view glb_json_chunk(std::string_view bytes, const std::string& file) {
  if (bytes.size() < 20 || bytes.substr(0, 4) != "glTF") throw InputError(file, "", "not a GLB file (no 'glTF' header)");
  const std::uint32_t total = le32(bytes, 8), chunk = le32(bytes, 12), type = le32(bytes, 16);
  if (total > bytes.size()) throw InputError(file, "", "GLB header says " + std::to_string(total) + " bytes, the file has " + std::to_string(bytes.size()));
  if (type != 0x4E4F534Au) throw InputError(file, "", "the first GLB chunk is not JSON");
  if (chunk > total - 20) throw InputError(file, "", "the GLB JSON chunk runs past the end of the file");
  return bytes.substr(20, chunk);
}

void preflight_gltf(std::string_view json_text, const std::string& file) {
  const json doc = json::parse(json_text.begin(), json_text.end(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) return;  // tinygltf reports the syntax error
  Checker(doc, file).run();
}

}  // namespace scenes
