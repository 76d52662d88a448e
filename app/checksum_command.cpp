// flythrough checksum: canonical frame checksums of EXR files (see renderer/frame_checksum.h).
#include "app/commands.h"
#include "renderer/error.h"
#include "renderer/frame_checksum.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace app {

int run_checksum(const ChecksumOptions& opt) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  int failed = 0;
  for (const fs::path& p : opt.paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> in_dir;
      int hidden = 0;
      for (const auto& e : fs::directory_iterator(p, ec)) {
        const std::string name = e.path().filename().string();
        if (e.path().extension() != ".exr" || !e.is_regular_file(ec)) continue;
        if (name[0] == '.') ++hidden;  // a render's temporaries
        else in_dir.push_back(e.path());
      }
      if (ec) throw renderer::Error(p.string() + ": cannot list directory: " + ec.message());
      if (in_dir.empty()) {
        std::fprintf(stderr, "flythrough: %s: no EXR frames in this directory%s\n", p.string().c_str(),
                     hidden ? (" (" + std::to_string(hidden) + " hidden .exr file" + (hidden == 1 ? "" : "s") + " skipped: names starting with '.' are a render's temporaries)").c_str() : "");
        ++failed;
      }
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else {
      files.push_back(p);
    }
  }
  for (const fs::path& f : files) {
    try {
      const std::string sum = renderer::file_checksum(f);
      std::printf("%s  %s\n", f.string().c_str(), sum.c_str());
    } catch (const renderer::Error& e) {
      std::fflush(stdout);
      std::fprintf(stderr, "flythrough: %s\n", e.what());
      ++failed;
    }
  }
  return failed > 0 ? kExitRuntime : kExitOk;
}

}  // namespace app
