// flythrough checksum: canonical frame checksums of EXR files (see renderer/frame_checksum.h).
#include "app/commands.h"
#include "renderer/error.h"
#include "renderer/frame_checksum.h"

#include <algorithm>
#include <cstdio>

namespace app {

int run_checksum(const ChecksumOptions& opt) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const fs::path& p : opt.paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> in_dir;
      for (const auto& e : fs::directory_iterator(p, ec)) {
        const std::string name = e.path().filename().string();
        if (name.empty() || name[0] == '.' || e.path().extension() != ".exr" || !e.is_regular_file(ec)) continue;
        in_dir.push_back(e.path());
      }
      if (ec) throw renderer::Error(p.string() + ": cannot list directory: " + ec.message());
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else {
      files.push_back(p);
    }
  }
  int failed = 0;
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
