#include "animation/image_morph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace animation {
namespace {

constexpr int kW = 48, kH = 32, kC = 4;

struct Img {
  std::vector<float> px = std::vector<float>(static_cast<std::size_t>(kW * kH * kC), 0.0f);
  ImageView view() const { return {kW, kH, kC, px}; }
  float& at(int x, int y, int c) { return px[static_cast<std::size_t>((y * kW + x) * kC + c)]; }
  float at(int x, int y, int c) const { return px[static_cast<std::size_t>((y * kW + x) * kC + c)]; }
};

Img noise(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(0.0f, 2.0f);
  Img m;
  for (float& v : m.px) v = d(rng);
  return m;
}

// A Gaussian blob of radius r (sigma) centred at c, alpha 1 everywhere.
Img blob(glm::dvec2 c, double r) {
  Img m;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const double d2 = (x + 0.5 - c.x) * (x + 0.5 - c.x) + (y + 0.5 - c.y) * (y + 0.5 - c.y);
      const auto v = static_cast<float>(std::exp(-d2 / (2 * r * r)));
      m.at(x, y, 0) = m.at(x, y, 1) = m.at(x, y, 2) = v;
      m.at(x, y, 3) = 1.0f;
    }
  }
  return m;
}

Img render(const ImageMorph& morph, double t, const Img& a, const Img& b, MorphRowStats* total = nullptr) {
  Img out;
  const Ffd2d lt = morph.lattice_at(t);
  for (int y = 0; y < kH; ++y) {
    const MorphRowStats s = morph.render_row(lt, t, y, a.view(), b.view(),
                                             std::span<float>(out.px).subspan(static_cast<std::size_t>(y * kW * kC), kW * kC));
    if (total) total->failed += s.failed, total->outside_a += s.outside_a, total->outside_b += s.outside_b;
  }
  return out;
}

Ffd2d identity() { return Ffd2d::identity(3, 3, {0, 0}, {kW, kH}); }

// Interior control points moved, the boundary kept: the lattice still covers the image exactly.
Ffd2d warped(double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<glm::dvec2> c = identity().points();
  for (int j = 1; j < 3; ++j) {
    for (int i = 1; i < 3; ++i) c[static_cast<std::size_t>(j * 4 + i)] += amount * glm::dvec2(d(rng) * kW / 3, d(rng) * kH / 3);
  }
  return *Ffd2d::create(3, 3, c);
}

TEST(ImageMorph, IdentityLatticesGiveTheExactCrossDissolve) {
  const Img a = noise(1), b = noise(2);
  const ImageMorph morph(identity(), identity());
  for (double t : {0.0, 0.25, 0.6, 1.0}) {
    MorphRowStats s;
    const Img out = render(morph, t, a, b, &s);
    EXPECT_EQ(s.failed, 0);
    for (std::size_t k = 0; k < out.px.size(); ++k) {
      const auto expect = static_cast<float>((1.0 - t) * static_cast<double>(a.px[k]) + t * static_cast<double>(b.px[k]));
      ASSERT_EQ(out.px[k], expect) << "t " << t << " index " << k;
    }
  }
}

TEST(ImageMorph, EndsReproduceTheInputsForACurvedLattice) {
  const Img a = noise(3), b = noise(4);
  const ImageMorph morph(warped(0.4, 7), warped(0.4, 8));
  const Img at0 = render(morph, 0.0, a, b), at1 = render(morph, 1.0, a, b);
  for (std::size_t k = 0; k < a.px.size(); ++k) {
    ASSERT_FLOAT_EQ(at0.px[k], a.px[k]) << k;
    ASSERT_FLOAT_EQ(at1.px[k], b.px[k]) << k;
  }
  // In between the lattice really moves pixels: the halfway frame is not the cross-dissolve.
  const Img mid = render(morph, 0.5, a, b);
  double diff = 0;
  for (std::size_t k = 0; k < a.px.size(); ++k) diff += std::abs(mid.px[k] - 0.5f * (a.px[k] + b.px[k]));
  EXPECT_GT(diff / static_cast<double>(a.px.size()), 0.05);
}

TEST(ImageMorph, TranslatedLatticeMovesAFeatureLinearlyInTime) {
  const glm::dvec2 c(14.0, 12.0), d(16.0, 6.0);
  const Img a = blob(c, 2.5), b = blob(c + d, 2.5);
  std::vector<glm::dvec2> moved = identity().points();
  for (glm::dvec2& p : moved) p += d;
  const ImageMorph morph(identity(), *Ffd2d::create(3, 3, moved));
  for (double t : {0.0, 0.2, 0.5, 0.8, 1.0}) {
    MorphRowStats s;
    const Img out = render(morph, t, a, b, &s);
    double sum = 0, sx = 0, sy = 0;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        const double v = out.at(x, y, 0);
        sum += v, sx += v * (x + 0.5), sy += v * (y + 0.5);
      }
    }
    const glm::dvec2 centroid(sx / sum, sy / sum), expect = c + t * d;
    EXPECT_NEAR(centroid.x, expect.x, 0.05) << t;
    EXPECT_NEAR(centroid.y, expect.y, 0.05) << t;
    // Pixels left of / above the moving lattice's corner are not covered: black, alpha 0.
    const int uncovered = static_cast<int>(std::ceil(t * d.x - 0.5)) * kH;
    EXPECT_GE(s.failed, uncovered) << t;
    if (t > 0.1) {
      EXPECT_EQ(out.at(0, 0, 3), 0.0f);
    }
    // The bottom-right pixel samples B beyond its edge until t = 1: only A's share (1 - t) is left.
    EXPECT_NEAR(out.at(kW - 1, kH - 1, 3), t < 1.0 ? 1.0 - t : 1.0, 1e-6) << t;
  }
}

TEST(ImageMorph, SamplesOutsideAnImageContributeNothing) {
  // The start lattice reaches beyond A's right edge: pixels there take only B's share.
  std::vector<glm::dvec2> c = identity().points();
  for (glm::dvec2& p : c) p.x = p.x * 2.0;  // A sampled at 2x: the right half of the output leaves A
  const Img a = blob({24, 16}, 100.0), b = blob({24, 16}, 100.0);  // nearly constant, alpha 1
  const ImageMorph morph(*Ffd2d::create(3, 3, c), identity());
  const double t = 0.25;
  MorphRowStats s;
  const Img out = render(morph, t, a, b, &s);
  EXPECT_GT(s.outside_a, 0);
  EXPECT_EQ(s.outside_b, 0);
  // The in-between lattice spans 1.75 W: output pixel x samples A at x 2 / 1.75, beyond A for x > 0.875 W.
  const int right = kW - 1, left = 0;
  EXPECT_NEAR(out.at(left, 5, 3), 1.0f, 1e-6);
  EXPECT_NEAR(out.at(right, 5, 3), static_cast<float>(t), 1e-6);  // alpha: B's share only
}

TEST(ImageMorph, RowsAreIndependentOfOrder) {
  const Img a = noise(5), b = noise(6);
  const ImageMorph morph(warped(0.5, 1), warped(0.5, 2));
  const Img forward = render(morph, 0.37, a, b);
  Img backward;
  const Ffd2d lt = morph.lattice_at(0.37);
  for (int y = kH - 1; y >= 0; --y) {
    morph.render_row(lt, 0.37, y, a.view(), b.view(), std::span<float>(backward.px).subspan(static_cast<std::size_t>(y * kW * kC), kW * kC));
  }
  EXPECT_EQ(forward.px, backward.px);
}

TEST(ImageMorph, MismatchedInputsFailEveryPixel) {
  const Img a = noise(1);
  std::vector<float> small(static_cast<std::size_t>(10 * 10 * kC), 1.0f);
  const ImageMorph morph(identity(), identity());
  std::vector<float> row(static_cast<std::size_t>(kW * kC), 5.0f);
  const MorphRowStats s = morph.render_row(morph.lattice_at(0.5), 0.5, 0, a.view(), ImageView{10, 10, kC, small}, row);
  EXPECT_EQ(s.failed, kW);
  for (float v : row) EXPECT_EQ(v, 0.0f);
  const ImageMorph mixed(identity(), Ffd2d::identity(2, 3, {0, 0}, {kW, kH}));
  EXPECT_FALSE(ImageMorph::compatible(mixed.start(), mixed.end()));
}

}  // namespace
}  // namespace animation
