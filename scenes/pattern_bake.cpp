#include "scenes/pattern_bake.h"

#include "renderer/error.h"
#include "renderer/pattern.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

namespace scenes {
namespace {

using renderer::Material;
using renderer::Mesh;
using Cell = PatternBaker::Cell;

constexpr int kTile = 32;                 // texels per window cell, each way
constexpr int kColumns = 16, kRows = 17;  // atlas tiles: the base colour and up to 271 windows
constexpr std::size_t kMaxPieces = std::size_t{1} << 20;
constexpr float kWindowMiddle = 0.575f;   // fy halfway between sill (0.3) and lintel (0.85)
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// --- Materials -------------------------------------------------------------------------------

bool has_texture(const renderer::TextureRef& r, std::size_t textures) {
  return r.texture >= 0 && static_cast<std::size_t>(r.texture) < textures;
}

// The uv set none of the material's (non base colour) maps reads, 0 first; -1 when both are read.
int free_uv_set(const Material& m, std::size_t textures) {
  const renderer::TextureRef* maps[] = {&m.metallic_roughness_map, &m.normal_map, &m.occlusion_map, &m.emissive_map};
  for (int set = 0; set < 2; ++set) {
    const bool read = std::any_of(std::begin(maps), std::end(maps), [&](const renderer::TextureRef* r) {
      return has_texture(*r, textures) && (r->uv == 1 ? 1 : 0) == set;
    });
    if (!read) return set;
  }
  return -1;
}

// Cell sizes as surface_albedo clamps them.
float period_h(const Material& m) { return std::max(m.scale, 1e-6f); }
float period_y(const Material& m) { return std::max(m.scale_y, 1e-6f); }

// --- kGrid -----------------------------------------------------------------------------------

int grid_texels(const Material& m) {
  const float w = m.line_width / period_h(m);
  int n = 64;
  while (n < 1024 && static_cast<float>(n) * w < 1.5f) n *= 2;
  return n;
}

glm::vec2 grid_uv(const Material& m, const glm::vec3& p) {
  return glm::vec2(p.x - m.offset, p.z - m.offset) / period_h(m);
}

renderer::Texture grid_texture(const Material& m) {
  const int n = grid_texels(m);
  std::vector<float> texels;
  texels.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * 3);
  for (int b = 0; b < n; ++b) {
    for (int a = 0; a < n; ++a) {
      const glm::vec2 uv((static_cast<float>(a) + 0.5f) / static_cast<float>(n), (static_cast<float>(b) + 0.5f) / static_cast<float>(n));
      const glm::vec2 xz = glm::vec2(m.offset) + uv * period_h(m);
      const glm::vec3 c = renderer::surface_albedo(m, glm::vec3(xz.x, 0.0f, xz.y), glm::vec3(0.0f, 1.0f, 0.0f));
      texels.insert(texels.end(), {c.r, c.g, c.b});
    }
  }
  return renderer::Texture::from_float(n, n, 3, texels, renderer::Wrap::kRepeat, renderer::Wrap::kRepeat);
}

Mesh bake_grid(const Mesh& src, const Material& m, int set) {
  Mesh out = src;
  std::vector<glm::vec2>& uv = set == 1 ? out.uv1 : out.uv0;
  uv.resize(src.positions.size());
  for (std::size_t k = 0; k < uv.size(); ++k) uv[k] = grid_uv(m, src.positions[k]);
  return out;
}

// --- kWindows: cells and the atlas -----------------------------------------------------------

// floor(x) as an int, clamped far inside int's range.
int cell_index(float x) { return static_cast<int>(std::clamp(std::floor(x), -1073741824.0f, 1073741824.0f)); }

glm::vec3 cell_normal(const Cell& c) { return c.axis == 2 ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 0.0f, 1.0f); }

// The world point at (fx, fy) of a cell, halfway through its metre across the face.
glm::vec3 cell_point(const Material& m, const Cell& c, float fx, float fy) {
  const float h = (static_cast<float>(c.i) + fx) * period_h(m), y = (static_cast<float>(c.j) + fy) * period_y(m);
  const float across = static_cast<float>(c.k) + 0.5f;
  return c.axis == 2 ? glm::vec3(across, y, h) : glm::vec3(h, y, across);
}

// Atlas uv of (fx, fy) in a tile (fy up the cell, v down the image).
glm::vec2 tile_uv(int tile, const glm::vec2& f) {
  return glm::vec2((static_cast<float>(tile % kColumns) + f.x) / static_cast<float>(kColumns),
                   (static_cast<float>(tile / kColumns) + 1.0f - f.y) / static_cast<float>(kRows));
}

renderer::Texture window_texture(const Material& m, const std::vector<Cell>& cells) {
  const int w = kColumns * kTile, h = kRows * kTile;
  std::vector<float> texels;
  texels.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto tile = static_cast<std::size_t>((y / kTile) * kColumns + x / kTile);
      const float fx = (static_cast<float>(x % kTile) + 0.5f) / kTile, fy = 1.0f - (static_cast<float>(y % kTile) + 0.5f) / kTile;
      const glm::vec3 c = tile == 0 || tile > cells.size()
                              ? m.base_color
                              : renderer::surface_albedo(m, cell_point(m, cells[tile - 1], fx, fy), cell_normal(cells[tile - 1]));
      texels.insert(texels.end(), {c.r, c.g, c.b});
    }
  }
  return renderer::Texture::from_float(w, h, 3, texels, renderer::Wrap::kClamp, renderer::Wrap::kClamp);
}

// --- kWindows: clipping triangles at cell boundaries -----------------------------------------

// A polygon corner: its position and its barycentric coordinates in the source triangle.
struct Corner {
  glm::vec3 p;
  glm::vec3 b;
};
using Polygon = std::vector<Corner>;

bool before(const glm::vec3& a, const glm::vec3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); }

// Where the edge a-b crosses coordinate[axis] = c, computed from its ordered ends so that both
// triangles sharing the edge get the same point.
Corner crossing(const Corner& e0, const Corner& e1, int axis, float c) {
  const bool swap = before(e1.p, e0.p);
  const Corner& a = swap ? e1 : e0;
  const Corner& b = swap ? e0 : e1;
  const float t = (c - a.p[axis]) / (b.p[axis] - a.p[axis]);
  Corner x{a.p + t * (b.p - a.p), a.b + t * (b.b - a.b)};
  x.p[axis] = c;
  return x;
}

// The parts of the convex polygon below coordinate[axis] = c and at or above it.
void split(const Polygon& poly, int axis, float c, Polygon& below, Polygon& above) {
  below.clear();
  above.clear();
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Corner& a = poly[k];
    const Corner& b = poly[(k + 1) % poly.size()];
    const bool a_below = a.p[axis] < c, b_below = b.p[axis] < c;
    (a_below ? below : above).push_back(a);
    if (a_below != b_below) {
      const Corner x = crossing(a, b, axis, c);
      below.push_back(x);
      above.push_back(x);
    }
  }
}

// Cuts every polygon at coordinate[axis] = k x step for each integer k strictly inside its range.
std::vector<Polygon> cut(const std::vector<Polygon>& polys, int axis, float step) {
  std::vector<Polygon> out;
  Polygon below, above;
  for (Polygon rest : polys) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (const Corner& c : rest) lo = std::min(lo, c.p[axis]), hi = std::max(hi, c.p[axis]);
    const double k0 = std::floor(lo / step) + 1.0, k1 = std::ceil(hi / step) - 1.0;
    if (k1 - k0 + 1.0 + static_cast<double>(out.size()) > static_cast<double>(kMaxPieces)) {
      throw renderer::Error("a triangle spans too many window cells (more than " + std::to_string(kMaxPieces) + ")");
    }
    for (double k = k0; k <= k1; k += 1.0) {
      split(rest, axis, static_cast<float>(k) * step, below, above);
      if (below.size() >= 3) out.push_back(below);
      rest.swap(above);
    }
    if (rest.size() >= 3) out.push_back(std::move(rest));
  }
  return out;
}

glm::vec3 centroid(const Polygon& poly) {
  glm::vec3 c(0.0f);
  for (const Corner& k : poly) c += k.p;
  return c / static_cast<float>(poly.size());
}

// --- kWindows: the baked mesh ----------------------------------------------------------------

template <class T>
T at(const std::vector<T>& a, const glm::uvec3& t, const glm::vec3& b) {
  return b.x * a[t.x] + b.y * a[t.y] + b.z * a[t.z];
}

// Appends vertices to `out`: the source mesh's attributes at a point of one of its triangles,
// with the bake's uvs in set `set`.
class VertexSink {
 public:
  VertexSink(const Mesh& src, int set, Mesh& out) : src_(src), set_(set), out_(out) {
    out_.name = src.name;
    out_.node = src.node;
    out_.material = src.material;
    out_.prototype = src.prototype;
    out_.dynamic = src.dynamic;
  }

  std::uint32_t add(const glm::uvec3& t, const glm::vec3& b, const glm::vec3& p, const glm::vec2& uv) {
    const std::size_t nv = src_.positions.size();
    out_.positions.push_back(p);
    if (src_.normals.size() == nv) out_.normals.push_back(unit(at(src_.normals, t, b)));
    for (int set = 0; set < 2; ++set) {
      const std::vector<glm::vec2>& in = set == 0 ? src_.uv0 : src_.uv1;
      std::vector<glm::vec2>& o = set == 0 ? out_.uv0 : out_.uv1;
      if (set == set_) o.push_back(uv);
      else if (in.size() == nv) o.push_back(at(in, t, b));
    }
    if (src_.colors.size() == nv) out_.colors.push_back(at(src_.colors, t, b));
    if (src_.tangents.size() == nv) {
      const glm::vec4 tg = at(src_.tangents, t, b);
      out_.tangents.push_back(glm::vec4(unit(glm::vec3(tg)), src_.tangents[t.x].w));
    }
    return static_cast<std::uint32_t>(out_.positions.size() - 1);
  }

  // A convex polygon of triangle t as a fan, uv per corner.
  template <class Uv>
  void polygon(const glm::uvec3& t, const Polygon& poly, Uv uv) {
    const std::uint32_t first = static_cast<std::uint32_t>(out_.positions.size());
    for (const Corner& c : poly) add(t, c.b, c.p, uv(c.p));
    for (std::uint32_t k = 1; k + 1 < poly.size(); ++k) out_.triangles.push_back({first, first + k, first + k + 1});
  }

 private:
  static glm::vec3 unit(const glm::vec3& v) {
    const float l = glm::length(v);
    return l > 0.0f && std::isfinite(l) ? v / l : v;
  }

  const Mesh& src_;
  int set_;
  Mesh& out_;
};

// The shading normal at the triangle's centroid (the geometric one without vertex normals).
glm::vec3 centroid_normal(const Mesh& mesh, const glm::uvec3& t) {
  if (!mesh.normals.empty()) {
    const glm::vec3 n = mesh.normals[t.x] + mesh.normals[t.y] + mesh.normals[t.z];
    const float l = glm::length(n);
    if (l > 0.0f && std::isfinite(l)) return n / l;
  }
  const glm::vec3 g = glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]);
  const float l = glm::length(g);
  return l > 0.0f && std::isfinite(l) ? g / l : glm::vec3(0.0f, 1.0f, 0.0f);  // degenerate: never hit
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

PatternBaker::PatternBaker(const renderer::SceneDesc& scene) : materials_(scene.materials), entries_(scene.materials.size()) {
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    const Material& m = materials_[i];
    if (m.pattern == renderer::Pattern::kSolid || has_texture(m.base_color_map, scene.textures.size())) continue;
    entries_[i].uv_set = free_uv_set(m, scene.textures.size());
  }
}

bool PatternBaker::bakes(std::uint32_t m) const { return m < entries_.size() && entries_[m].uv_set >= 0; }

int PatternBaker::uv_set(std::uint32_t m) const { return bakes(m) ? entries_[m].uv_set : -1; }

Mesh PatternBaker::bake(const Mesh& mesh) {
  if (!bakes(mesh.material)) return mesh;
  for (const glm::uvec3& t : mesh.triangles) {
    if (std::max({t.x, t.y, t.z}) >= mesh.positions.size()) throw renderer::Error("pattern bake: mesh " + mesh.name + ": a triangle indexes past the vertex count");
  }
  const Material& m = materials_[mesh.material];
  if (m.pattern == renderer::Pattern::kGrid) return bake_grid(mesh, m, entries_[mesh.material].uv_set);
  try {
    return bake_windows(mesh);
  } catch (const renderer::Error& e) {
    throw renderer::Error("pattern bake: mesh " + mesh.name + ": " + e.what());
  }
}

renderer::Texture PatternBaker::texture(std::uint32_t m) const {
  if (!bakes(m)) throw renderer::Error("pattern bake: material " + std::to_string(m) + " is not baked");
  const Material& mat = materials_[m];
  return mat.pattern == renderer::Pattern::kGrid ? grid_texture(mat) : window_texture(mat, entries_[m].cells);
}

int PatternBaker::window_tile(std::uint32_t m, const Cell& cell) {
  Entry& e = entries_[m];
  const glm::vec3 key = renderer::surface_albedo(materials_[m], cell_point(materials_[m], cell, 0.5f, kWindowMiddle), cell_normal(cell));
  const auto it = std::find(e.glass.begin(), e.glass.end(), key);
  if (it != e.glass.end()) return static_cast<int>(it - e.glass.begin()) + 1;
  if (e.glass.size() + 1 < static_cast<std::size_t>(kColumns * kRows)) {
    e.glass.push_back(key);
    e.cells.push_back(cell);
    return static_cast<int>(e.glass.size());
  }
  // A full atlas (not with surface_albedo's 256 brightnesses): the nearest glass colour.
  const auto nearest = std::min_element(e.glass.begin(), e.glass.end(), [&](const glm::vec3& a, const glm::vec3& b) {
    return glm::distance(a, key) < glm::distance(b, key);
  });
  return static_cast<int>(nearest - e.glass.begin()) + 1;
}

Mesh PatternBaker::bake_windows(const Mesh& src) {
  const Material& m = materials_[src.material];
  Mesh out;
  VertexSink sink(src, entries_[src.material].uv_set, out);
  const glm::vec2 base_uv = tile_uv(0, glm::vec2(0.5f));
  auto base = [&](const glm::vec3&) { return base_uv; };
  std::vector<std::uint32_t> shared(src.positions.size(), kNone);  // base-colour copies of source vertices
  for (const glm::uvec3& t : src.triangles) {
    const glm::vec3 n = centroid_normal(src, t);
    const Polygon tri{{src.positions[t.x], {1, 0, 0}}, {src.positions[t.y], {0, 1, 0}}, {src.positions[t.z], {0, 0, 1}}};
    if (std::abs(n.y) > 0.5f || !finite(tri[0].p) || !finite(tri[1].p) || !finite(tri[2].p)) {  // roofs and floors
      glm::uvec3 o;
      for (int k = 0; k < 3; ++k) {
        if (shared[t[k]] == kNone) shared[t[k]] = sink.add(t, tri[static_cast<std::size_t>(k)].b, tri[static_cast<std::size_t>(k)].p, base_uv);
        o[k] = shared[t[k]];
      }
      out.triangles.push_back(o);
      continue;
    }
    const int axis = std::abs(n.x) > std::abs(n.z) ? 2 : 0, across = 2 - axis;
    std::vector<Polygon> upper;
    for (Polygon& piece : cut({tri}, 1, period_y(m))) {
      if (centroid(piece).y / period_y(m) < 1.0f) sink.polygon(t, piece, base);  // the ground floor
      else upper.push_back(std::move(piece));
    }
    for (const Polygon& piece : cut(cut(upper, axis, period_h(m)), across, 1.0f)) {
      const glm::vec3 c = centroid(piece);
      const Cell cell{axis, cell_index(c[axis] / period_h(m)), cell_index(c.y / period_y(m)), cell_index(c[across])};
      const int tile = window_tile(src.material, cell);
      sink.polygon(t, piece, [&](const glm::vec3& p) {
        const glm::vec2 f(p[axis] / period_h(m) - static_cast<float>(cell.i), p.y / period_y(m) - static_cast<float>(cell.j));
        return tile_uv(tile, glm::clamp(f, 0.0f, 1.0f));
      });
    }
  }
  return out;
}

}  // namespace scenes
