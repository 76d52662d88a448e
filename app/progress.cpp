#include "app/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <utility>

namespace app {

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(seconds, 0.0));
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

Progress::Progress(int total_frames, bool quiet, std::string noun)
    : total_(total_frames),
      quiet_(quiet),
      tty_(::isatty(STDERR_FILENO) != 0),
      noun_(std::move(noun)),
      start_(std::chrono::steady_clock::now()) {}

void Progress::update(int done, int frame_number, std::uint64_t samples, const std::string& note) {
  if (quiet_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(samples) / elapsed : 0.0;
  const double eta = done > 0 ? elapsed / done * (total_ - done) : 0.0;
  std::fprintf(stderr, "%sflythrough: %s %d/%d (#%d)  %.2f Msamples/s  elapsed %s  ETA %s%s%s%s", tty_ ? "\r" : "",
               noun_.c_str(), done, total_, frame_number, rate * 1e-6, format_duration(elapsed).c_str(), format_duration(eta).c_str(),
               note.empty() ? "" : "  ", note.c_str(), tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

double Progress::finish() {
  if (!quiet_ && tty_) std::fputc('\n', stderr);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace app
