// The bad-input catalogue (tests/bad_inputs/catalogue.json, #17): shot files, deform blocks,
// glTF/GLB files, lattices, manifests and command lines that must be refused (or handled) with
// one clear message. Each case is its own test: it runs the command line under a time limit
// (and, outside sanitiser builds, a memory limit) and fails on a wrong exit code, a missing
// message fragment, a crash, a hang, a sanitiser report, a message not in the house style or
// a non-finite pixel in any frame written.
#include "renderer/frame_checksum.h"
#include "tests/app/cli_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kCatalogue = fs::path(FLYTHROUGH_SOURCE_DIR) / "tests" / "bad_inputs" / "catalogue.json";
constexpr int kTimeLimitS = 60;             // a case that takes longer hangs

// The sample models beside the repository ($SHARED in a case).
std::string shared_models() { return (fs::path(FLYTHROUGH_SOURCE_DIR) / ".." / "shared" / "gltf").string(); }

const json& catalogue() {
  static const json doc = [] {
    std::ifstream in(kCatalogue);
    return json::parse(in);
  }();
  return doc;
}

std::vector<std::size_t> case_indices() {
  std::vector<std::size_t> v(catalogue().at("cases").size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

class BadInput : public cli_support::CliTest, public ::testing::WithParamInterface<std::size_t> {
 protected:
  BadInput() : CliTest("bad_input") {}

  const json& the_case() const { return catalogue().at("cases").at(GetParam()); }

  // Writes the case's files and returns the command line to run.
  std::string prepare() const {
    const json& c = the_case();
    json shot = catalogue().at("base_shot");
    if (c.contains("shot_patch")) shot.merge_patch(c.at("shot_patch"));
    std::string text = c.contains("shot_text") ? c.at("shot_text").get<std::string>() : shot.dump(1);
    for (auto at = text.find("$SHARED"); at != std::string::npos; at = text.find("$SHARED")) text.replace(at, 7, shared_models());
    std::ofstream(dir_ / "shot.json") << text;
    if (c.contains("gltf_patch")) {
      json model = catalogue().at("base_gltf");
      if (!c.at("gltf_patch").is_null()) model.merge_patch(c.at("gltf_patch"));
      std::ofstream(dir_ / "model.gltf") << (c.at("gltf_patch").is_null() ? std::string("{\"asset\": not json") : model.dump(1));
    }
    if (c.contains("files")) {
      for (const auto& [name, content] : c.at("files").items()) std::ofstream(dir_ / name) << content.get<std::string>();
    }
    if (c.contains("run")) return c.at("run").get<std::string>();
    if (c.contains("gltf_patch")) return "\"$F\" render model.gltf --frames 0-0 --resolution 16x9 --integrator preview --out o -q";
    return "\"$F\" render shot.json --frames 0-0 --out o -q";
  }

  // Every value of every EXR written under dir_ is finite (Z, the depth AOV, may be +inf: a
  // ray that hit nothing), except in the files the case damaged on purpose ("tampered").
  void expect_finite_frames() const {
    std::vector<fs::path> tampered;
    if (the_case().contains("tampered")) {
      for (const json& t : the_case().at("tampered")) tampered.push_back(dir_ / t.get<std::string>());
    }
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      if (e.path().extension() != ".exr" || e.path().filename().string()[0] == '.') continue;
      if (std::find(tampered.begin(), tampered.end(), e.path()) != tampered.end()) continue;
      const renderer::FramePixels px = renderer::read_frame_pixels(e.path());
      for (const renderer::FrameChannel& ch : px.channels) {
        for (std::size_t i = 0; i < ch.bits.size(); ++i) {
          const double v = ch.value(i);
          ASSERT_TRUE(std::isfinite(v) || (ch.name == "Z" && v > 0.0)) << e.path() << " channel " << ch.name << " pixel " << i;
        }
      }
    }
  }
};

TEST_P(BadInput, ExitsWithItsCodeAndMessageWithinLimits) {
  const json& c = the_case();
  const std::string line = prepare();
#ifdef FLYTHROUGH_SANITIZED
  const std::string limits;  // sanitisers reserve terabytes of address space
#else
  constexpr long kMemoryLimitKb = 6'000'000;  // virtual memory per process (ulimit -v)
  const std::string limits = "ulimit -v " + std::to_string(kMemoryLimitKb) + " && ";
#endif
  const cli_support::Result r = sh(limits + "export SHARED=" + cli_support::shell_quote(shared_models()) +
                      " ASAN_OPTIONS=exitcode=86:detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:exitcode=86 && timeout -k 5 " +
                      std::to_string(kTimeLimitS) + " bash -c " + cli_support::shell_quote(line));
  if (std::getenv("FLYTHROUGH_CATALOGUE_PRINT")) std::cout << "[" << c.at("name") << "] exit " << r.code << ": " << r.err << "\n";
  ASSERT_NE(r.code, 124) << "hangs: not done in " << kTimeLimitS << " s";
  EXPECT_EQ(r.code, c.at("exit").get<int>()) << r.err;
  for (const char* report : {"runtime error:", "AddressSanitizer", "LeakSanitizer", "terminate called", "Assertion"}) {
    EXPECT_EQ(r.err.find(report), std::string::npos) << r.err;
  }
  const std::string message = c.at("message");
  EXPECT_NE(r.err.find(message), std::string::npos) << "expected \"" << message << "\" in:\n" << r.err;
  if (r.code == 2) {  // an input error: its last line in the house style
    const std::string trimmed = r.err.substr(0, r.err.find_last_not_of('\n') + 1);
    const std::string last = trimmed.substr(trimmed.rfind('\n') == std::string::npos ? 0 : trimmed.rfind('\n') + 1);
    EXPECT_EQ(last.rfind("flythrough: ", 0), 0u) << r.err;
  }
  expect_finite_frames();
}

std::string case_name(const ::testing::TestParamInfo<std::size_t>& info) {
  return catalogue().at("cases").at(info.param).at("name").get<std::string>();
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(case_indices()), case_name);

TEST(BadInputCatalogue, HoldsAtLeastEightyCasesAcrossEveryInputKind) {
  std::size_t shot = 0, gltf = 0, cli = 0, manifest = 0, lattice = 0, deform = 0;
  for (const json& c : catalogue().at("cases")) {
    const std::string name = c.at("name");
    shot += c.contains("shot_patch") || c.contains("shot_text");
    gltf += c.contains("gltf_patch") || name.rfind("glb_", 0) == 0;
    cli += name.rfind("cli_", 0) == 0;
    manifest += name.rfind("manifest_", 0) == 0;
    lattice += name.rfind("lattice_", 0) == 0;
    deform += name.rfind("deform_", 0) == 0;
    EXPECT_FALSE(c.at("message").get<std::string>().empty()) << name << ": every case names the message it expects";
  }
  EXPECT_GE(catalogue().at("cases").size(), 80u);
  for (std::size_t n : {shot, gltf, cli, manifest, lattice, deform}) EXPECT_GE(n, 4u);
}

}  // namespace
