#include "app/frame_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace app {

FrameSummary summarize(const renderer::FramePixels& p) {
  FrameSummary s;
  s.width = p.width;
  s.height = p.height;
  const int longer = std::max(p.width, p.height);
  const auto side = [&](int len) { return std::max(1, static_cast<int>(std::lround(static_cast<double>(kThumbnailSide) * len / longer))); };
  s.thumb_width = longer > 0 ? side(p.width) : 0;
  s.thumb_height = longer > 0 ? side(p.height) : 0;
  const auto cells = static_cast<std::size_t>(s.thumb_width) * static_cast<std::size_t>(s.thumb_height);
  // Which cell each column and row falls in, splitting the image as evenly as integers allow.
  std::vector<std::size_t> cell_x(static_cast<std::size_t>(std::max(p.width, 0))), cell_y(static_cast<std::size_t>(std::max(p.height, 0)));
  for (int x = 0; x < p.width; ++x) cell_x[static_cast<std::size_t>(x)] = static_cast<std::size_t>(x * s.thumb_width / p.width);
  for (int y = 0; y < p.height; ++y) cell_y[static_cast<std::size_t>(y)] = static_cast<std::size_t>(y * s.thumb_height / p.height);
  for (const char* name : {"R", "G", "B", "A"}) {
    if (p.find(name)) s.thumb_channels.emplace_back(name);
  }
  const std::size_t nk = s.thumb_channels.size();
  s.thumb.assign(cells * nk, 0.0);
  std::vector<std::size_t> counts(cells * nk, 0);
  for (const renderer::FrameChannel& c : p.channels) {
    const auto slot = std::find(s.thumb_channels.begin(), s.thumb_channels.end(), c.name);
    const std::size_t k = static_cast<std::size_t>(slot - s.thumb_channels.begin());
    double sum = 0.0;
    std::size_t count = 0, i = 0;
    for (int y = 0; y < p.height; ++y) {
      for (int x = 0; x < p.width; ++x, ++i) {
        const double v = c.value(i);
        if (!std::isfinite(v)) continue;
        sum += v, ++count;
        if (k == nk) continue;  // not a thumbnail channel
        const std::size_t at = (cell_y[static_cast<std::size_t>(y)] * static_cast<std::size_t>(s.thumb_width) + cell_x[static_cast<std::size_t>(x)]) * nk + k;
        s.thumb[at] += v, ++counts[at];
      }
    }
    s.mean[c.name] = count > 0 ? sum / static_cast<double>(count) : 0.0;
  }
  for (std::size_t i = 0; i < s.thumb.size(); ++i) s.thumb[i] = counts[i] > 0 ? s.thumb[i] / static_cast<double>(counts[i]) : 0.0;
  return s;
}

SummaryDifference compare_summaries(const FrameSummary& a, const FrameSummary& b) {
  SummaryDifference d;
  if (a.width != b.width || a.height != b.height) {
    d.why = "sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " against " + std::to_string(b.width) + "x" +
            std::to_string(b.height);
    return d;
  }
  if (a.thumb_channels != b.thumb_channels || a.thumb.size() != b.thumb.size() || a.thumb_width != b.thumb_width) {
    d.why = "the thumbnails have other channels or sizes";
    return d;
  }
  d.comparable = true;
  double sq = 0.0;
  for (std::size_t i = 0; i < a.thumb.size(); ++i) {
    const double e = b.thumb[i] - a.thumb[i];
    d.max_abs = std::max(d.max_abs, std::abs(e));
    sq += e * e;
  }
  for (const auto& [name, m] : a.mean) {
    if (const auto it = b.mean.find(name); it != b.mean.end()) d.max_abs = std::max(d.max_abs, std::abs(it->second - m));
  }
  const double mse = a.thumb.empty() ? 0.0 : sq / static_cast<double>(a.thumb.size());
  d.psnr_db = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  return d;
}

}  // namespace app
