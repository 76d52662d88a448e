#include "scenes/gltf_compression.h"

#include "scenes/error.h"
#include "scenes/gltf_preflight.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <type_traits>

namespace scenes {
namespace {

using nlohmann::json;

// The loader's bound on accessor element counts (2^27, ~134M), and one on a decoded view's bytes.
constexpr std::uint64_t kMaxElements = std::uint64_t{1} << 27;
constexpr std::uint64_t kMaxDecodedBytes = std::uint64_t{1} << 31;
// No valid meshopt attribute stream expands by more than this: each 16-element group of each
// byte costs at least 2 header bits, so 256 elements x 1 byte take at least 4 bytes.
constexpr std::uint64_t kMaxAttributeExpansion = 64;

constexpr const char* kMeshopt[] = {"EXT_meshopt_compression", "KHR_meshopt_compression"};
constexpr const char* kDraco = "KHR_draco_mesh_compression";
// One zero byte: what tinygltf is given instead of a placeholder buffer's missing data.
constexpr const char* kStandInUri = "data:application/octet-stream;base64,AA==";

std::string str(std::uint64_t v) { return std::to_string(v); }

// One extension object's fields, read from its JSON with their exact values (tinygltf's own
// copy keeps only 32 bits of an integer); each failure names the field.
class Fields {
 public:
  Fields(const json& obj, std::string where, const std::string& file) : obj_(obj), where_(std::move(where)), file_(file) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_, where_, what); }
  [[noreturn]] void fail(const char* key, const std::string& what) const { throw InputError(file_, where_ + "." + key, what); }
  const std::string& where() const { return where_; }
  const std::string& file() const { return file_; }
  const json& json_object() const { return obj_; }

  // A non-negative integer; `fallback` when absent, an error when absent without one.
  std::uint64_t count(const char* key, std::optional<std::uint64_t> fallback = std::nullopt) const {
    const auto it = obj_.find(key);
    if (it == obj_.end()) {
      if (fallback) return *fallback;
      fail(key, "missing");
    }
    if (it->is_number_unsigned()) return it->get<std::uint64_t>();
    if (it->is_number_integer()) fail(key, "must not be negative, got " + std::to_string(it->get<std::int64_t>()));
    fail(key, "expected a non-negative integer");
  }
  // An index into an array of `size` elements.
  std::size_t index(const char* key, std::size_t size) const {
    const std::uint64_t i = count(key);
    if (i >= size) fail(key, "refers to no existing element (" + str(i) + ", there are " + str(size) + ")");
    return static_cast<std::size_t>(i);
  }
  std::string text(const char* key, std::optional<std::string> fallback = std::nullopt) const {
    const auto it = obj_.find(key);
    if (it == obj_.end()) {
      if (fallback) return *fallback;
      fail(key, "missing");
    }
    if (!it->is_string()) fail(key, "expected a string");
    return it->get<std::string>();
  }
  const json& object(const char* key) const {
    const auto it = obj_.find(key);
    if (it == obj_.end()) fail(key, "missing");
    if (!it->is_object()) fail(key, "expected an object");
    return *it;
  }

 private:
  const json& obj_;
  std::string where_;
  const std::string& file_;
};

// The extension object `name` from an element's kept extensions JSON.
json extension_json(const std::string& extensions_json, const char* name, const std::string& where, const std::string& file) {
  const json doc = json::parse(extensions_json, nullptr, /*allow_exceptions=*/false);
  const auto it = doc.is_object() ? doc.find(name) : doc.end();
  if (it == doc.end() || !it->is_object()) throw InputError(file, where, "expected an object");
  return *it;
}

// `length` bytes at `offset` of buffers[b]'s loaded data (checked without wrap-around).
// `what` names the range in the message ("bufferViews[2]: "), the element being f's.
const unsigned char* buffer_bytes(const tinygltf::Model& m, std::size_t b, std::uint64_t offset, std::uint64_t length,
                                  const Fields& f, const std::string& what = "") {
  const std::vector<unsigned char>& d = m.buffers[b].data;
  if (offset > d.size() || length > d.size() - offset) {
    f.fail(what + "bytes " + str(offset) + " + " + str(length) + " run past the end of buffers[" + str(b) + "] (" + str(d.size()) +
           (d.empty() ? " bytes: a placeholder without data)" : " bytes)"));
  }
  return d.data() + offset;
}

int append_buffer(tinygltf::Model& m, std::vector<unsigned char> data) {
  tinygltf::Buffer b;
  b.data = std::move(data);
  m.buffers.push_back(std::move(b));
  return static_cast<int>(m.buffers.size()) - 1;
}

// A new buffer holding `data` and one view over all of it; returns the view's index.
int append_view(tinygltf::Model& m, std::vector<unsigned char> data, int target) {
  tinygltf::BufferView v;
  v.byteLength = data.size();
  v.buffer = append_buffer(m, std::move(data));
  v.target = target;
  m.bufferViews.push_back(std::move(v));
  return static_cast<int>(m.bufferViews.size()) - 1;
}

// ---- EXT_meshopt_compression ------------------------------------------------------------------

struct MeshoptView {
  std::uint64_t offset, length, stride, count;
  std::string mode, filter;
};

// The extension's layout rules (the specification's list), checked before the decoders see
// them: meshoptimizer asserts on strides and counts it cannot handle.
void check_meshopt_layout(const MeshoptView& v, const Fields& f) {
  if (v.count > kMaxElements) f.fail("count", str(v.count) + " exceeds the supported " + str(kMaxElements));
  if (v.mode == "ATTRIBUTES") {
    if (v.stride == 0 || v.stride % 4 != 0 || v.stride > 256) f.fail("byteStride", "expected a multiple of 4 from 4 to 256 for ATTRIBUTES, got " + str(v.stride));
    if (v.filter == "OCTAHEDRAL" && v.stride != 4 && v.stride != 8) f.fail("byteStride", "expected 4 or 8 for the OCTAHEDRAL filter, got " + str(v.stride));
    if (v.filter == "QUATERNION" && v.stride != 8) f.fail("byteStride", "expected 8 for the QUATERNION filter, got " + str(v.stride));
    if (v.filter != "NONE" && v.filter != "OCTAHEDRAL" && v.filter != "QUATERNION" && v.filter != "EXPONENTIAL") {
      f.fail("filter", "expected NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL, got \"" + v.filter + "\"");
    }
  } else if (v.mode == "TRIANGLES" || v.mode == "INDICES") {
    if (v.stride != 2 && v.stride != 4) f.fail("byteStride", "expected 2 or 4 for " + v.mode + ", got " + str(v.stride));
    if (v.filter != "NONE") f.fail("filter", "must be NONE for " + v.mode + ", got \"" + v.filter + "\"");
    if (v.mode == "TRIANGLES" && v.count % 3 != 0) f.fail("count", "must be a multiple of 3 for TRIANGLES, got " + str(v.count));
  } else {
    f.fail("mode", "expected ATTRIBUTES, TRIANGLES or INDICES, got \"" + v.mode + "\"");
  }
  if (v.count * v.stride > kMaxDecodedBytes) f.fail("decodes to " + str(v.count * v.stride) + " bytes, more than the supported " + str(kMaxDecodedBytes));
}

// Streams too short for what they claim to hold are refused before the output is allocated
// (the index decoders' own minimum sizes; the attribute codec's largest expansion).
void check_meshopt_size(const MeshoptView& v, const Fields& f) {
  const std::uint64_t out = v.count * v.stride;
  const bool too_short = v.mode == "ATTRIBUTES" ? out > kMaxAttributeExpansion * v.length
                         : v.mode == "TRIANGLES" ? v.length < 1 + v.count / 3 + 16
                                                 : v.length < 1 + v.count + 4;
  if (too_short) f.fail("byteLength " + str(v.length) + " is too short to hold " + str(v.count) + " " + v.mode + " elements");
}

// The view's decoded bytes (count x byteStride), the filter applied.
std::vector<unsigned char> decode_meshopt_stream(const MeshoptView& v, const unsigned char* in, const Fields& f) {
  const auto n = static_cast<std::size_t>(v.count), stride = static_cast<std::size_t>(v.stride), len = static_cast<std::size_t>(v.length);
  std::vector<unsigned char> out(n * stride);
  const int rc = v.mode == "ATTRIBUTES" ? meshopt_decodeVertexBuffer(out.data(), n, stride, in, len)
                 : v.mode == "TRIANGLES" ? meshopt_decodeIndexBuffer(out.data(), n, stride, in, len)
                                         : meshopt_decodeIndexSequence(out.data(), n, stride, in, len);
  if (rc != 0) f.fail("the compressed data does not decode (meshoptimizer error " + std::to_string(rc) + ")");
  if (v.filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out.data(), n, stride);
  if (v.filter == "QUATERNION") meshopt_decodeFilterQuat(out.data(), n, stride);
  if (v.filter == "EXPONENTIAL") meshopt_decodeFilterExp(out.data(), n, stride);
  return out;
}

// Decodes bufferViews[vi] (extension object in `f`) into a new buffer the view then points at.
void decode_meshopt_view(tinygltf::Model& m, std::size_t vi, const Fields& f) {
  const std::size_t src = f.index("buffer", m.buffers.size());
  const MeshoptView v{f.count("byteOffset", 0), f.count("byteLength"), f.count("byteStride"), f.count("count"), f.text("mode"), f.text("filter", "NONE")};
  check_meshopt_layout(v, f);
  tinygltf::BufferView& bv = m.bufferViews[vi];
  if (v.count * v.stride != bv.byteLength) {
    f.fail("count " + str(v.count) + " x byteStride " + str(v.stride) + " = " + str(v.count * v.stride) +
           " bytes, but the bufferView's byteLength is " + str(bv.byteLength));
  }
  if (bv.byteStride != 0 && bv.byteStride != v.stride) f.fail("byteStride", str(v.stride) + " differs from the bufferView's " + str(bv.byteStride));
  const unsigned char* in = buffer_bytes(m, src, v.offset, v.length, f);
  check_meshopt_size(v, f);
  const int b = append_buffer(m, decode_meshopt_stream(v, in, f));  // `bv` stays valid: only buffers grow
  bv.buffer = b;
  bv.byteOffset = 0;
  if (v.mode == "ATTRIBUTES") bv.byteStride = static_cast<std::size_t>(v.stride);
}

void decode_meshopt_views(tinygltf::Model& m, const std::string& file) {
  for (std::size_t vi = 0; vi < m.bufferViews.size(); ++vi) {
    for (const char* name : kMeshopt) {
      if (!m.bufferViews[vi].extensions.count(name)) continue;
      const std::string where = "bufferViews[" + str(vi) + "].extensions." + name;
      const json ext = extension_json(m.bufferViews[vi].extensions_json_string, name, where, file);
      decode_meshopt_view(m, vi, Fields(ext, where, file));
      m.bufferViews[vi].extensions.erase(name);
      break;
    }
  }
}

// ---- KHR_draco_mesh_compression ---------------------------------------------------------------

bool is_float(draco::DataType t) { return t == draco::DT_FLOAT32 || t == draco::DT_FLOAT64; }

// One point's components converted to T (the accessor's component type). Draco converts
// integers to integers and floats to floats as they are, and normalises integers it stores as
// normalised when asked for floats; a float it stores for a normalised integer accessor is
// scaled here (as glTF defines normalised integers). False when a value does not fit T.
template <typename T>
bool convert(const draco::PointAttribute& att, draco::AttributeValueIndex avi, int n, bool normalized, unsigned char* dst) {
  T v[4] = {};
  if constexpr (std::is_integral_v<T>) {
    if (normalized && is_float(att.data_type())) {
      float x[4] = {};
      if (!att.ConvertValue<float>(avi, static_cast<std::int8_t>(n), x)) return false;
      constexpr double hi = static_cast<double>(std::numeric_limits<T>::max());
      constexpr double lo = std::is_signed_v<T> ? -hi : 0.0;
      for (int c = 0; c < n; ++c) {
        if (!std::isfinite(x[c])) return false;
        v[c] = static_cast<T>(std::lround(std::clamp(static_cast<double>(x[c]) * hi, lo, hi)));
      }
      std::memcpy(dst, v, sizeof(T) * static_cast<std::size_t>(n));
      return true;
    }
  }
  if (!att.ConvertValue<T>(avi, static_cast<std::int8_t>(n), v)) return false;
  std::memcpy(dst, v, sizeof(T) * static_cast<std::size_t>(n));
  return true;
}

bool convert_point(const draco::PointAttribute& att, draco::AttributeValueIndex avi, const tinygltf::Accessor& a, int n, unsigned char* dst) {
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return convert<float>(att, avi, n, a.normalized, dst);
    case TINYGLTF_COMPONENT_TYPE_BYTE: return convert<std::int8_t>(att, avi, n, a.normalized, dst);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return convert<std::uint8_t>(att, avi, n, a.normalized, dst);
    case TINYGLTF_COMPONENT_TYPE_SHORT: return convert<std::int16_t>(att, avi, n, a.normalized, dst);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return convert<std::uint16_t>(att, avi, n, a.normalized, dst);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return convert<std::uint32_t>(att, avi, n, a.normalized, dst);
    default: return false;
  }
}

std::unique_ptr<draco::Mesh> decode_draco_mesh(const tinygltf::Model& m, const Fields& f) {
  const std::size_t vi = f.index("bufferView", m.bufferViews.size());
  const tinygltf::BufferView& bv = m.bufferViews[vi];
  if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= m.buffers.size()) f.fail("bufferViews[" + str(vi) + "] refers to a missing buffer");
  const unsigned char* data = buffer_bytes(m, static_cast<std::size_t>(bv.buffer), bv.byteOffset, bv.byteLength, f, "bufferViews[" + str(vi) + "]: ");
  draco::DecoderBuffer in;
  in.Init(reinterpret_cast<const char*>(data), bv.byteLength);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok()) f.fail("the Draco data does not decode: " + decoded.status().error_msg_string());
  std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  if (!mesh) f.fail("the Draco data does not decode to a mesh");
  if (mesh->num_points() > kMaxElements || std::uint64_t{mesh->num_faces()} * 3 > kMaxElements) {
    f.fail("decodes to " + str(mesh->num_points()) + " points and " + str(mesh->num_faces()) + " triangles, more than the supported " + str(kMaxElements));
  }
  return mesh;
}

// The decoded triangles as a new UNSIGNED_INT index accessor; returns its index.
int draco_indices(tinygltf::Model& m, const draco::Mesh& mesh, int declared, const Fields& f, std::vector<std::string>& warnings) {
  std::vector<unsigned char> bytes(std::size_t{mesh.num_faces()} * 3 * sizeof(std::uint32_t));
  for (draco::FaceIndex fi(0); fi < mesh.num_faces(); ++fi) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t p = mesh.face(fi)[k].value();
      if (p >= mesh.num_points()) f.fail("triangle " + str(fi.value()) + " refers to point " + str(p) + " of " + str(mesh.num_points()));
      std::memcpy(bytes.data() + (std::size_t{fi.value()} * 3 + static_cast<std::size_t>(k)) * 4, &p, 4);
    }
  }
  tinygltf::Accessor a;
  if (declared >= 0 && static_cast<std::size_t>(declared) < m.accessors.size()) {
    a = m.accessors[static_cast<std::size_t>(declared)];
    if (a.count != std::size_t{mesh.num_faces()} * 3) {
      warnings.push_back(f.where() + ": decoded " + str(std::size_t{mesh.num_faces()} * 3) + " indices, accessors[" + str(static_cast<std::uint64_t>(declared)) +
                         "] says " + str(a.count) + " (using the decoded ones)");
    }
  }
  a.bufferView = append_view(m, std::move(bytes), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  a.byteOffset = 0;
  a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  a.normalized = false;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = std::size_t{mesh.num_faces()} * 3;
  a.sparse.isSparse = false;
  m.accessors.push_back(std::move(a));
  return static_cast<int>(m.accessors.size()) - 1;
}

// Draco attribute `id` as a new accessor shaped like accessors[declared]; returns its index.
int draco_attribute(tinygltf::Model& m, const draco::Mesh& mesh, std::uint64_t id, int declared, const Fields& f,
                    std::vector<std::string>& warnings) {
  if (declared < 0 || static_cast<std::size_t>(declared) >= m.accessors.size()) f.fail("the primitive's accessor " + std::to_string(declared) + " does not exist");
  tinygltf::Accessor a = m.accessors[static_cast<std::size_t>(declared)];
  const std::string awhere = "accessors[" + std::to_string(declared) + "]";
  const draco::PointAttribute* att = id <= 0xffffffffu ? mesh.GetAttributeByUniqueId(static_cast<std::uint32_t>(id)) : nullptr;
  if (!att) f.fail("no Draco attribute has the unique id " + str(id));
  const int n = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  const int csize = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
  if (n < 1 || n > 4 || csize < 1) f.fail(awhere + " must be a SCALAR or VECn of a glTF component type to hold Draco attribute " + str(id));
  const std::size_t points = mesh.num_points(), esize = static_cast<std::size_t>(n) * static_cast<std::size_t>(csize);
  if (!att->is_mapping_identity() && att->indices_map_size() < points) f.fail("Draco attribute " + str(id) + " maps fewer points than the mesh has");
  std::vector<unsigned char> bytes(points * esize);
  for (draco::PointIndex p(0); p < mesh.num_points(); ++p) {
    const draco::AttributeValueIndex avi = att->mapped_index(p);
    if (avi.value() >= att->size() || !convert_point(*att, avi, a, n, bytes.data() + std::size_t{p.value()} * esize)) {
      f.fail("point " + str(p.value()) + " of Draco attribute " + str(id) + " does not fit " + awhere + "'s componentType " + std::to_string(a.componentType));
    }
  }
  if (a.count != points) warnings.push_back(f.where() + ": decoded " + str(points) + " points, " + awhere + " says " + str(a.count) + " (using the decoded ones)");
  a.bufferView = append_view(m, std::move(bytes), TINYGLTF_TARGET_ARRAY_BUFFER);
  a.byteOffset = 0;
  a.count = points;
  a.sparse.isSparse = false;
  m.accessors.push_back(std::move(a));
  return static_cast<int>(m.accessors.size()) - 1;
}

void decode_draco_primitive(tinygltf::Model& m, std::size_t mi, std::size_t pi, const Fields& f, std::vector<std::string>& warnings) {
  // `prim` refers into m.meshes, which does not grow (accessors, views and buffers do).
  tinygltf::Primitive& prim = m.meshes[mi].primitives[pi];
  const json& attributes = f.object("attributes");
  const std::unique_ptr<draco::Mesh> mesh = decode_draco_mesh(m, f);
  prim.indices = draco_indices(m, *mesh, prim.indices, f, warnings);
  prim.mode = TINYGLTF_MODE_TRIANGLES;  // Draco decodes triangle lists, whatever the strip said
  const Fields attr_fields(attributes, f.where() + ".attributes", f.file());
  for (const auto& item : attributes.items()) {
    const std::string& name = item.key();
    const std::uint64_t id = attr_fields.count(name.c_str());
    const auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) {
      warnings.push_back(f.where() + ".attributes." + name + ": not an attribute of the primitive; ignored");
      continue;
    }
    const Fields one(f.json_object(), f.where() + ".attributes." + name, f.file());
    it->second = draco_attribute(m, *mesh, id, it->second, one, warnings);
  }
}

void decode_draco_primitives(tinygltf::Model& m, const std::string& file, std::vector<std::string>& warnings) {
  for (std::size_t mi = 0; mi < m.meshes.size(); ++mi) {
    for (std::size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      tinygltf::Primitive& prim = m.meshes[mi].primitives[pi];
      if (!prim.extensions.count(kDraco)) continue;
      // The extension is for TRIANGLES and TRIANGLE_STRIP; the loader skips points and lines.
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP) continue;
      const std::string where = "meshes[" + str(mi) + "].primitives[" + str(pi) + "].extensions." + kDraco;
      const json ext = extension_json(prim.extensions_json_string, kDraco, where, file);
      decode_draco_primitive(m, mi, pi, Fields(ext, where, file), warnings);
      m.meshes[mi].primitives[pi].extensions.erase(kDraco);
    }
  }
}

// ---- Stand-ins for tinygltf --------------------------------------------------------------------

bool uses(const json& doc, const char* name) {
  const auto used = doc.find("extensionsUsed");
  if (used == doc.end() || !used->is_array()) return false;
  for (const json& e : *used) {
    if (e.is_string() && e.get<std::string>() == name) return true;
  }
  return false;
}

// The element `key` of `obj` as an index below `size`, or -1 (absent, not an index, too big).
std::int64_t index_at(const json& obj, const char* key, std::size_t size) {
  const auto it = obj.find(key);
  if (it == obj.end() || !it->is_number_unsigned() || it->get<std::uint64_t>() >= size) return -1;
  return static_cast<std::int64_t>(it->get<std::uint64_t>());
}
std::size_t array_size(const json& doc, const char* key) {
  const auto it = doc.find(key);
  return it != doc.end() && it->is_array() ? it->size() : 0;
}

// Buffers without a uri that tinygltf would not accept as they are (a GLB's buffer 0 is its
// binary chunk); images inside them are refused (tinygltf would decode them from the stand-in).
std::vector<int> placeholder_buffers(const json& doc, bool glb, const std::string& file) {
  std::vector<int> out;
  const std::size_t nb = array_size(doc, "buffers");
  for (std::size_t i = glb ? 1 : 0; i < nb; ++i) {
    if (doc["buffers"][i].is_object() && !doc["buffers"][i].contains("uri")) out.push_back(static_cast<int>(i));
  }
  const std::set<int> held(out.begin(), out.end());
  const std::size_t nv = array_size(doc, "bufferViews");
  for (std::size_t i = 0; i < array_size(doc, "images") && !held.empty(); ++i) {
    const json& img = doc["images"][i];
    const std::int64_t v = img.is_object() ? index_at(img, "bufferView", nv) : -1;
    const json* view = v >= 0 ? &doc["bufferViews"][static_cast<std::size_t>(v)] : nullptr;
    const std::int64_t b = view && view->is_object() ? index_at(*view, "buffer", nb) : -1;
    if (b >= 0 && held.count(static_cast<int>(b))) {
      throw InputError(file, "images[" + str(i) + "].bufferView", "lies in buffers[" + str(static_cast<std::uint64_t>(b)) + "], which has no uri (a placeholder without data)");
    }
  }
  return out;
}

// Draco primitives' index accessors without a bufferView, each pointed at its primitive's Draco
// bufferView (which must exist) in `doc`.
std::vector<int> point_draco_indices(json& doc, const std::string& file) {
  std::vector<int> out;
  const std::size_t na = array_size(doc, "accessors"), nv = array_size(doc, "bufferViews");
  for (std::size_t mi = 0; mi < array_size(doc, "meshes"); ++mi) {
    json& mesh = doc["meshes"][mi];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (std::size_t pi = 0; pi < mesh["primitives"].size(); ++pi) {
      const json& prim = mesh["primitives"][pi];
      if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object()) continue;
      const auto ext = prim["extensions"].find(kDraco);
      if (ext == prim["extensions"].end() || !ext->is_object()) continue;
      const std::string where = "meshes[" + str(mi) + "].primitives[" + str(pi) + "].extensions." + kDraco + ".bufferView";
      const std::int64_t view = index_at(*ext, "bufferView", nv);
      if (view < 0) throw InputError(file, where, "refers to no existing bufferView (there are " + str(nv) + ")");
      const std::int64_t acc = index_at(prim, "indices", na);
      if (acc < 0 || !doc["accessors"][static_cast<std::size_t>(acc)].is_object() || doc["accessors"][static_cast<std::size_t>(acc)].contains("bufferView")) continue;
      doc["accessors"][static_cast<std::size_t>(acc)]["bufferView"] = view;
      out.push_back(static_cast<int>(acc));
    }
  }
  return out;
}

std::uint32_t le32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}
void put_le32(std::string& s, std::uint32_t v) {
  char raw[4];
  std::memcpy(raw, &v, 4);
  s.append(raw, 4);
}

// `glb` with its JSON chunk replaced by `json_text` (padded with spaces to 4 bytes), the chunks
// after it kept as they are.
std::string replace_glb_json(std::string_view glb, std::string_view old_json, std::string json_text, const std::string& file) {
  while (json_text.size() % 4 != 0) json_text += ' ';
  const std::uint32_t total = le32(glb, 8);  // checked by glb_json_chunk: >= 20 + old_json.size(), <= glb.size()
  const std::string_view rest = glb.substr(20 + old_json.size(), total - 20 - old_json.size());
  const std::uint64_t new_total = 20 + std::uint64_t{json_text.size()} + rest.size();
  if (new_total >= (std::uint64_t{1} << 32)) throw InputError(file, "", "the GLB container would exceed 4 GiB");
  std::string out(glb.substr(0, 8));
  put_le32(out, static_cast<std::uint32_t>(new_total));
  put_le32(out, static_cast<std::uint32_t>(json_text.size()));
  put_le32(out, 0x4E4F534Au);  // "JSON"
  out += json_text;
  out += rest;
  return out;
}

}  // namespace

std::optional<LoadPatch> patch_for_tinygltf(std::string_view bytes, bool glb, const std::string& file) {
  const std::string_view text = glb ? glb_json_chunk(bytes, file) : bytes;
  json doc = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) return std::nullopt;
  LoadPatch patch;
  if (uses(doc, kMeshopt[0]) || uses(doc, kMeshopt[1])) patch.placeholder_buffers = placeholder_buffers(doc, glb, file);
  if (uses(doc, kDraco)) patch.draco_indices = point_draco_indices(doc, file);
  if (patch.placeholder_buffers.empty() && patch.draco_indices.empty()) return std::nullopt;
  for (int b : patch.placeholder_buffers) {
    json& buffer = doc["buffers"][static_cast<std::size_t>(b)];
    buffer["uri"] = kStandInUri;
    buffer["byteLength"] = 1;
  }
  patch.bytes = glb ? replace_glb_json(bytes, text, doc.dump(), file) : doc.dump();
  return patch;
}

void decompress_gltf(tinygltf::Model& model, const LoadPatch& patch, const std::string& file, std::vector<std::string>& warnings) {
  for (int b : patch.placeholder_buffers) {
    if (b < 0 || static_cast<std::size_t>(b) >= model.buffers.size()) continue;
    model.buffers[static_cast<std::size_t>(b)].data.clear();
    model.buffers[static_cast<std::size_t>(b)].uri.clear();
  }
  for (int a : patch.draco_indices) {
    if (a >= 0 && static_cast<std::size_t>(a) < model.accessors.size()) model.accessors[static_cast<std::size_t>(a)].bufferView = -1;
  }
  decode_meshopt_views(model, file);
  decode_draco_primitives(model, file, warnings);
}

}  // namespace scenes
