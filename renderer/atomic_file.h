// renderer/atomic_file.h: write a file so that no partial file ever sits under its final name.
//
//   renderer::write_atomically("out/frame.0001.exr", [&](const std::filesystem::path& tmp) {
//     write_the_file(tmp);
//   });
//
// The writer fills a hidden temporary file in the same directory (".NAME.tmp-HOST-PID-N"); it is then
// fsync'ed and renamed over the final name (atomic on POSIX file systems) and the directory is
// fsync'ed. If the writer throws, or any step fails, the temporary is removed and
// renderer::Error (naming the final path) is thrown; an existing final file is left untouched.
#pragma once

#include <filesystem>
#include <cstddef>
#include <functional>
#include <string_view>

namespace renderer {

void write_atomically(const std::filesystem::path& final_path,
                      const std::function<void(const std::filesystem::path& tmp)>& writer);

// Creates or truncates `path` and writes all of `bytes`, checking every write and the close:
// a full disk (ENOSPC, e.g. /dev/full), an exceeded file-size limit or an I/O error throws
// renderer::Error naming the file and the reason. Not atomic by itself.
void write_whole_file(const std::filesystem::path& path, std::string_view bytes);

// Removes the temporaries in `dir` that a killed process of this host left behind (kill -9
// gives it no chance to): names ".NAME.tmp-HOST-PID-N" with this host's name and a PID that no
// longer runs. Temporaries of live processes and of other hosts (shards sharing the directory
// over a network file system) are left alone. Returns how many were removed; never throws.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

// write_atomically with write_whole_file: `path` holds either its old contents or `bytes`.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace renderer
