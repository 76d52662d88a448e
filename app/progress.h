// app/progress.h: one progress line on stderr per frame (frame i/N, samples/s, ETA); `noun`
// names the unit of work ("frame" by default, "cell" for compare's contact sheet).
// On a terminal the line is redrawn in place; otherwise one line per frame is printed.
// Silent when constructed quiet.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace app {

class Progress {
 public:
  Progress(int total_frames, bool quiet, std::string noun = "frame");
  // Reports that `done` of the total frames are finished; `samples` camera samples so far;
  // `note` (may be empty) is appended, e.g. what the frame's scene update did.
  void update(int done, int frame_number, std::uint64_t samples, const std::string& note = "");
  // Ends the line (terminal mode) and returns elapsed seconds.
  double finish();

 private:
  int total_;
  bool quiet_, tty_;
  std::string noun_;
  std::chrono::steady_clock::time_point start_;
};

std::string format_duration(double seconds);  // "1:05", "1:02:03"

}  // namespace app
