#include "animation/image_morph.h"

#include <algorithm>
#include <cmath>

namespace animation {
namespace {

constexpr double kSnap = 1e-6;  // pixels: a sample this close to a pixel centre takes that pixel

// Adds weight x the bilinear sample of img at pixel position p to acc (img.channels values);
// returns false (adding nothing) when p lies outside [0, W] x [0, H].
bool add_sample(const ImageView& img, const glm::dvec2& p, double weight, double* acc) {
  if (!(p.x >= 0.0 && p.x <= img.width && p.y >= 0.0 && p.y <= img.height)) return false;
  if (weight == 0.0) return true;
  double u = p.x - 0.5, v = p.y - 0.5;
  const double ru = std::round(u), rv = std::round(v);
  if (std::abs(u - ru) < kSnap) u = ru;
  if (std::abs(v - rv) < kSnap) v = rv;
  const double fu = std::floor(u), fv = std::floor(v);
  const double au = u - fu, av = v - fv;
  const int x0 = static_cast<int>(fu), y0 = static_cast<int>(fv);
  const auto ch = static_cast<std::size_t>(img.channels);
  auto texel = [&](int x, int y) {
    x = std::clamp(x, 0, img.width - 1);
    y = std::clamp(y, 0, img.height - 1);
    return img.pixels.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * ch;
  };
  const double w[4] = {(1 - au) * (1 - av), au * (1 - av), (1 - au) * av, au * av};
  const float* t[4] = {texel(x0, y0), texel(x0 + 1, y0), texel(x0, y0 + 1), texel(x0 + 1, y0 + 1)};
  for (int k = 0; k < 4; ++k) {
    if (w[k] == 0.0) continue;
    for (std::size_t c = 0; c < ch; ++c) acc[c] += weight * w[k] * static_cast<double>(t[k][c]);
  }
  return true;
}

}  // namespace

ImageMorph::ImageMorph(Ffd2d start, Ffd2d end) : start_(std::move(start)), end_(std::move(end)) {}

MorphRowStats ImageMorph::render_row(const Ffd2d& lattice_t, double t, int y, const ImageView& a, const ImageView& b,
                                     std::span<float> out) const {
  MorphRowStats stats;
  const auto ch = static_cast<std::size_t>(a.channels);
  const bool usable = compatible(start_, end_) && compatible(start_, lattice_t) && a.width == b.width && a.height == b.height &&
                      a.channels == b.channels && out.size() >= static_cast<std::size_t>(a.width) * ch && a.channels <= 64;
  std::fill(out.begin(), out.end(), 0.0f);
  if (!usable) {
    stats.failed = a.width;
    return stats;
  }
  std::optional<glm::dvec2> guess;
  double acc[64];
  for (int x = 0; x < a.width; ++x) {
    const glm::dvec2 target(x + 0.5, y + 0.5);
    const Ffd2dInverse inv = lattice_t.invert(target, guess);
    if (!inv.ok) {
      ++stats.failed;
      guess.reset();
      continue;
    }
    guess = inv.st;
    std::fill(acc, acc + ch, 0.0);
    if (!add_sample(a, start_.evaluate(inv.st), 1.0 - t, acc)) ++stats.outside_a;
    if (!add_sample(b, end_.evaluate(inv.st), t, acc)) ++stats.outside_b;
    float* o = out.data() + static_cast<std::size_t>(x) * ch;
    for (std::size_t c = 0; c < ch; ++c) o[c] = static_cast<float>(acc[c]);
  }
  return stats;
}

}  // namespace animation
