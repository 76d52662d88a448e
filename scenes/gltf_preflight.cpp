#include "scenes/gltf_preflight.h"

#include "scenes/error.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <limits>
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
    const std::vector<std::uint64_t> buffer_lengths = buffers();
    buffer_views(buffer_lengths);
    accessors();
    images();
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
