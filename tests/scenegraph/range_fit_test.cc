// The footprint depth filter's window fit from integral images against the direct window sum it
// replaced (scenegraph/src/range_fit.cc).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <bit>
#include <cmath>
#include <random>

#include "../../scenegraph/src/internal.h"

namespace spatialcot::scenegraph {
namespace {

// The direct sum over the (2r + 1)^2 window (what the builder computed per point before).
double DirectFit(int i, const std::vector<int>& seg_of, const std::vector<double>& range, int W,
                 int H, int r, int segment) {
  const int u0 = i % W, v0 = i / W;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  struct S {
    int du, dv;
    double dr;
  };
  std::vector<S> samples;
  uint32_t rows = 0, cols = 0;
  for (int v = std::max(0, v0 - r); v <= std::min(H - 1, v0 + r); ++v) {
    for (int u = std::max(0, u0 - r); u <= std::min(W - 1, u0 + r); ++u) {
      const int k = v * W + u;
      if (seg_of[size_t(k)] != segment) continue;
      samples.push_back({u - u0, v - v0, range[size_t(k)] - range[size_t(i)]});
      rows |= 1u << (v - v0 + r);
      cols |= 1u << (u - u0 + r);
    }
  }
  if (samples.size() < 6) return std::nan("");
  const bool fit_u = std::popcount(cols) >= 3, fit_v = std::popcount(rows) >= 3;
  for (const S& s : samples) {
    const Eigen::Vector3d a(1.0, fit_u ? s.du : 0.0, fit_v ? s.dv : 0.0);
    ata += a * a.transpose();
    atb += a * s.dr;
  }
  if (!fit_u) ata(1, 1) = 1.0;
  if (!fit_v) ata(2, 2) = 1.0;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().cwiseAbs().minCoeff() > 0.1)) {
    return std::nan("");
  }
  return range[size_t(i)] + ldlt.solve(atb)(0);
}

TEST(SegmentRangePlaneFit, MatchesTheDirectWindowSum) {
  constexpr int W = 48, H = 36;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.003, 0.003);
  for (int radius : {1, 2, 3}) {
    // Two segments: a disc with holes and thin strips (one and two pixels wide), ranges a
    // slanted plane plus noise.
    std::vector<int> seg_of(W * H, -1);
    std::vector<double> range(W * H, 0.0);
    for (int v = 0; v < H; ++v) {
      for (int u = 0; u < W; ++u) {
        const int k = v * W + u;
        range[size_t(k)] = 0.8 + 0.004 * u - 0.002 * v + noise(rng);
        const bool disc = (u - 20) * (u - 20) + (v - 18) * (v - 18) < 150 && (u * 7 + v * 3) % 11;
        const bool strip = u == 40 || (v == 3 && u > 30) || (v == 4 && u > 34);
        seg_of[size_t(k)] = disc ? 0 : strip ? 1 : -1;
      }
    }
    for (int segment : {0, 1}) {
      std::vector<int> pixels;
      std::vector<double> ranges;
      for (int k = 0; k < W * H; ++k) {
        if (seg_of[size_t(k)] == segment) {
          pixels.push_back(k);
          ranges.push_back(range[size_t(k)]);
        }
      }
      internal::SegmentRangePlaneFit fit(W, H, radius);
      fit.SetSegment(pixels, ranges);
      int n_fitted = 0;
      for (size_t j = 0; j < pixels.size(); ++j) {
        const double want = DirectFit(pixels[j], seg_of, range, W, H, radius, segment);
        const double got = fit.FittedRange(static_cast<int>(j));
        ASSERT_EQ(std::isnan(want), std::isnan(got)) << "radius " << radius << " pixel " << j;
        if (!std::isnan(want)) {
          EXPECT_NEAR(got, want, 1e-9);
          ++n_fitted;
        }
      }
      EXPECT_GT(n_fitted, 0);
    }
  }
}

TEST(PixelBox, LocatesTheSegmentsPixels) {
  internal::PixelBox box;
  box.Set(10, {12, 13, 25, 47});
  EXPECT_EQ(box.At(12), 0);
  EXPECT_EQ(box.At(25), 2);
  EXPECT_EQ(box.At(47), 3);
  EXPECT_EQ(box.At(14), -1);
  EXPECT_EQ(box.At(0), -1);
  EXPECT_EQ(box.At(99), -1);
}

}  // namespace
}  // namespace spatialcot::scenegraph
