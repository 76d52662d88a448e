#include "renderer/atomic_file.h"

#include "renderer/error.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

namespace renderer {
namespace {

void fsync_path(const std::filesystem::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags);
  if (fd < 0) throw Error(p.string() + ": cannot open for fsync: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw Error(p.string() + ": fsync failed: " + std::strerror(err));
}

// This host's name as it appears in temporary names: letters, digits, '-' and '.' only.
const std::string& host_tag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0) return std::string("host");
    std::string t;
    for (const char* c = name; *c && t.size() < 64; ++c) {
      const bool keep = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '-' || *c == '.';
      t += keep ? *c : '_';
    }
    return t.empty() ? std::string("host") : t;
  }();
  return tag;
}

}  // namespace

std::size_t remove_stale_temporaries(const std::filesystem::path& dir) {
  const std::string mine = ".tmp-" + host_tag() + "-";
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const auto at = name.rfind(mine);
    if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
    const std::string rest = name.substr(at + mine.size());  // PID-N
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || rest.find_first_not_of("0123456789-") != std::string::npos) continue;
    const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
    if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) {
      std::error_code rm;
      if (std::filesystem::remove(e.path(), rm)) ++removed;
    }
  }
  return removed;
}

void write_atomically(const std::filesystem::path& final_path,
                      const std::function<void(const std::filesystem::path& tmp)>& writer) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path dir = final_path.has_parent_path() ? final_path.parent_path() : ".";
  std::string tmp_name = ".";
  tmp_name += final_path.filename().string();
  tmp_name += ".tmp-";
  tmp_name += host_tag();
  tmp_name += '-';
  tmp_name += std::to_string(::getpid());
  tmp_name += '-';
  tmp_name += std::to_string(counter.fetch_add(1));
  const std::filesystem::path tmp = dir / tmp_name;
  try {
    writer(tmp);
    fsync_path(tmp, O_RDONLY);
    std::error_code ec;
    std::filesystem::rename(tmp, final_path, ec);
    if (ec) throw Error(final_path.string() + ": cannot rename temporary file into place: " + ec.message());
    fsync_path(dir, O_RDONLY | O_DIRECTORY);
  } catch (const Error&) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error(final_path.string() + ": " + e.what());
  }
}

void write_whole_file(const std::filesystem::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path.string() + ": cannot create file: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ::ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw Error(path.string() + ": write failed: " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw Error(path.string() + ": write failed on close: " + std::strerror(errno));
}

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  write_atomically(path, [&](const std::filesystem::path& tmp) { write_whole_file(tmp, bytes); });
}

}  // namespace renderer
