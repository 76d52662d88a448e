#include "app/shot_hash.h"

#include "renderer/error.h"
#include "renderer/sha256.h"
#include "scenes/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw renderer::Error(p.string() + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool has_extension(const fs::path& p, const char* ext) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ext;
}

std::string percent_decode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// A glTF/GLB file and, for .gltf, the files its buffers and images name by relative URI.
void add_gltf(const fs::path& file, json& inputs) {
  inputs.push_back(renderer::sha256_file(file));
  if (!has_extension(file, ".gltf")) return;
  const json j = json::parse(read_text(file), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return;  // the loader reports malformed files
  for (const char* list : {"buffers", "images"}) {
    if (!j.contains(list) || !j[list].is_array()) continue;
    for (const json& item : j[list]) {
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
      const std::string uri = item["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0 || uri.find("://") != std::string::npos) continue;  // embedded, or not a file
      const fs::path p = file.parent_path() / percent_decode(uri);
      std::error_code ec;
      inputs.push_back(fs::is_regular_file(p, ec) ? renderer::sha256_file(p) : "missing:" + uri);
    }
  }
}

}  // namespace

std::string shot_hash(const std::optional<fs::path>& file, const scenes::Shot& shot) {
  json doc = {{"format", "flythrough-shot-hash"}, {"version", 1}};
  json inputs = json::array();
  if (!file) {
    doc["shot"] = "builtin:default";
  } else if (has_extension(*file, ".gltf") || has_extension(*file, ".glb")) {
    doc["shot"] = "model";
    add_gltf(*file, inputs);
  } else {
    json j = json::parse(read_text(*file), nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) throw scenes::InputError(file->string(), "", "not a JSON object");
    j.erase("output");
    doc["shot"] = std::move(j);
  }
  for (const scenes::GltfFile& g : shot.scene.files) {
    if (!g.builtin) add_gltf(g.path, inputs);
  }
  if (shot.scene.sky && shot.scene.sky->type == renderer::Sky::Type::kEnvironment) {
    inputs.push_back(renderer::sha256_file(shot.scene.sky->file));
  }
  const scenes::OutputSpec& o = shot.output;
  doc["output"] = {{"width", o.width},           {"height", o.height}, {"spp", o.spp},  {"integrator", o.integrator},
                   {"max_bounces", o.max_bounces}, {"fps", o.fps},       {"aovs", o.aovs}};
  if (shot.motion_blur()) {  // absent without motion blur: hashes of earlier shots stay valid
    doc["output"]["shutter"] = {o.shutter_open, o.shutter_close};
    doc["output"]["motion_steps"] = o.motion_steps;
  }
  if (o.portable) {
    doc["output"]["portable"] = true;  // other pixels than native mode (only where set: older hashes stay)
  }
  doc["inputs"] = std::move(inputs);
  return renderer::sha256_hex(doc.dump());
}

}  // namespace app
