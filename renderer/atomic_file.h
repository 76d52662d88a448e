// renderer/atomic_file.h: write a file so that no partial file ever sits under its final name.
//
//   renderer::write_atomically("out/frame.0001.exr", [&](const std::filesystem::path& tmp) {
//     write_the_file(tmp);
//   });
//
// The writer fills a hidden temporary file in the same directory (".NAME.tmp-PID-N"); it is then
// fsync'ed and renamed over the final name (atomic on POSIX file systems) and the directory is
// fsync'ed. If the writer throws, or any step fails, the temporary is removed and
// renderer::Error (naming the final path) is thrown; an existing final file is left untouched.
#pragma once

#include <filesystem>
#include <functional>

namespace renderer {

void write_atomically(const std::filesystem::path& final_path,
                      const std::function<void(const std::filesystem::path& tmp)>& writer);

}  // namespace renderer
