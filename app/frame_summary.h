// app/frame_summary.h: a few numbers per frame, kept in the manifest, so `verify` can measure a
// frame against a golden manifest within tolerances when the golden images are not at hand.
//
//   app::FrameSummary s = app::summarize(pixels);           // at render time, into the manifest
//   app::SummaryDifference d = app::compare_summaries(s, app::summarize(fresh));
//
// The summary holds every channel's mean and an RGBA thumbnail: the image split into at most
// kThumbnailSide cells along its longer side (the shorter side by aspect, at least 1), each
// cell the exact area average of its pixels, in the image's channels R G B A (those present).
// About 1.5 KB of JSON per 16:9 frame.
#pragma once

#include "renderer/frame_checksum.h"

#include <map>
#include <string>
#include <vector>

namespace app {

inline constexpr int kThumbnailSide = 8;

struct FrameSummary {
  int width = 0, height = 0;                 // the frame's size
  std::map<std::string, double> mean;        // per channel, over all pixels (non-finite left out)
  int thumb_width = 0, thumb_height = 0;     // thumbnail cells
  std::vector<std::string> thumb_channels;   // of R, G, B, A, in this order, those the frame has
  std::vector<double> thumb;                 // row-major cells, channels interleaved
};

FrameSummary summarize(const renderer::FramePixels& pixels);

// b against a: the largest |b - a| over the thumbnails' values and the channel means, and the
// PSNR (peak 1) over the thumbnails' values; comparable only when sizes and channels agree.
struct SummaryDifference {
  bool comparable = false;
  std::string why;  // when not comparable
  double max_abs = 0.0;
  double psnr_db = 0.0;  // +inf when the thumbnails are identical
};
SummaryDifference compare_summaries(const FrameSummary& a, const FrameSummary& b);

}  // namespace app
