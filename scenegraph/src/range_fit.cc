// The footprint depth filter's window fit from integral images (internal.h).
#include <algorithm>
#include <cmath>
#include <limits>

#include "internal.h"

namespace spatialcot::scenegraph::internal {

void PixelBox::Set(int width, const std::vector<int>& pixels) {
  W = width;
  if (pixels.empty()) {
    w = h = 0;
    index.clear();
    return;
  }
  int ua = W, ub = -1, va = pixels.front() / W, vb = va;
  for (int i : pixels) {
    const int u = i % W, v = i / W;
    ua = std::min(ua, u);
    ub = std::max(ub, u);
    va = std::min(va, v);
    vb = std::max(vb, v);
  }
  u0 = ua;
  v0 = va;
  w = ub - ua + 1;
  h = vb - va + 1;
  index.assign(size_t(w) * h, -1);
  for (size_t j = 0; j < pixels.size(); ++j) {
    const int i = pixels[j];
    index[size_t(i / W - v0) * w + (i % W - u0)] = static_cast<int>(j);
  }
}

SegmentRangePlaneFit::SegmentRangePlaneFit(int width, int height, int radius_px)
    : W_(width), H_(height), r_(radius_px) {}

void SegmentRangePlaneFit::SetSegment(const std::vector<int>& pixels,
                                      const std::vector<double>& range) {
  pixels_ = &pixels;
  range_ = &range;
  have_last_ = false;
  if (pixels.empty()) {
    bw_ = bh_ = 0;
    return;
  }
  int u0 = W_, u1 = -1, v0 = H_, v1 = -1;
  for (int i : pixels) {
    const int u = i % W_, v = i / W_;
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
  }
  bu_ = u0;
  bv_ = v0;
  bw_ = u1 - u0 + 1;
  bh_ = v1 - v0 + 1;
  r_ref_ = range.front();
  const int iw = bw_ + 1;
  integral_.assign(size_t(iw) * (bh_ + 1), Sums{});
  for (size_t j = 0; j < pixels.size(); ++j) {
    const int i = pixels[j];
    const double x = i % W_ - bu_, y = i / W_ - bv_;
    const double r = range[j] - r_ref_;
    Sums& c = integral_[size_t(y + 1) * iw + size_t(x + 1)];
    const double v[kChannels] = {1.0, x, y, x * x, y * y, x * y, r, x * r, y * r};
    for (int k = 0; k < kChannels; ++k) c.s[k] = v[k];
  }
  for (int y = 1; y <= bh_; ++y) {
    for (int x = 1; x <= bw_; ++x) {
      Sums& c = integral_[size_t(y) * iw + x];
      const Sums& a = integral_[size_t(y - 1) * iw + x];
      const Sums& b = integral_[size_t(y) * iw + x - 1];
      const Sums& d = integral_[size_t(y - 1) * iw + x - 1];
      for (int k = 0; k < kChannels; ++k) c.s[k] += a.s[k] + b.s[k] - d.s[k];
    }
  }
  const auto count = [&](int xa, int xb, int ya, int yb) {  // pixels in [xa, xb] x [ya, yb]
    xa = std::max(xa, 0);
    ya = std::max(ya, 0);
    xb = std::min(xb, bw_ - 1);
    yb = std::min(yb, bh_ - 1);
    if (xa > xb || ya > yb) return 0.0;
    return integral_[size_t(yb + 1) * iw + xb + 1].s[0] - integral_[size_t(ya) * iw + xb + 1].s[0] -
           integral_[size_t(yb + 1) * iw + xa].s[0] + integral_[size_t(ya) * iw + xa].s[0];
  };
  // Column x is present in the window of row y when it has a segment pixel within r rows of y;
  // row y is present in the window of column x when it has one within r columns of x.
  cols_prefix_.assign(size_t(iw) * bh_, 0);
  for (int y = 0; y < bh_; ++y) {
    for (int x = 0; x < bw_; ++x) {
      cols_prefix_[size_t(y) * iw + x + 1] =
          cols_prefix_[size_t(y) * iw + x] + (count(x, x, y - r_, y + r_) > 0);
    }
  }
  const int ih = bh_ + 1;
  rows_prefix_.assign(size_t(ih) * bw_, 0);
  for (int x = 0; x < bw_; ++x) {
    for (int y = 0; y < bh_; ++y) {
      rows_prefix_[size_t(x) * ih + y + 1] =
          rows_prefix_[size_t(x) * ih + y] + (count(x - r_, x + r_, y, y) > 0);
    }
  }
}

double SegmentRangePlaneFit::FittedRange(int j) const {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const int i = (*pixels_)[size_t(j)];
  const int x0 = i % W_ - bu_, y0 = i / W_ - bv_;
  if (x0 < 0 || y0 < 0 || x0 >= bw_ || y0 >= bh_) return kNaN;
  const int xa = std::max(0, x0 - r_), xb = std::min(bw_ - 1, x0 + r_);
  const int ya = std::max(0, y0 - r_), yb = std::min(bh_ - 1, y0 + r_);
  const int iw = bw_ + 1, ih = bh_ + 1;
  const Sums& s11 = integral_[size_t(yb + 1) * iw + xb + 1];
  const Sums& s01 = integral_[size_t(ya) * iw + xb + 1];
  const Sums& s10 = integral_[size_t(yb + 1) * iw + xa];
  const Sums& s00 = integral_[size_t(ya) * iw + xa];
  double S[kChannels];
  for (int k = 0; k < kChannels; ++k) S[k] = s11.s[k] - s01.s[k] - s10.s[k] + s00.s[k];
  const double n = S[0];
  if (n < 6) return kNaN;
  const double X = x0, Y = y0;
  const double r0 = (*range_)[size_t(j)] - r_ref_;
  // Sums over the window of du = x - x0, dv = y - y0 and dr = r - r0.
  const double su = S[1] - X * n, sv = S[2] - Y * n;
  const double suu = S[3] - 2 * X * S[1] + X * X * n;
  const double svv = S[4] - 2 * Y * S[2] + Y * Y * n;
  const double suv = S[5] - X * S[2] - Y * S[1] + X * Y * n;
  const double sr = S[6] - r0 * n;
  const double sur = S[7] - r0 * S[1] - X * S[6] + X * r0 * n;
  const double svr = S[8] - r0 * S[2] - Y * S[6] + Y * r0 * n;
  const int n_cols = cols_prefix_[size_t(y0) * iw + xb + 1] - cols_prefix_[size_t(y0) * iw + xa];
  const int n_rows = rows_prefix_[size_t(x0) * ih + yb + 1] - rows_prefix_[size_t(x0) * ih + ya];
  // A slope only along a direction the window spans at least three pixels (a pen three pixels
  // wide gives no slope across it worth its noise).
  const bool fit_u = n_cols >= 3, fit_v = n_rows >= 3;
  Eigen::Matrix3d ata;
  ata << n, fit_u ? su : 0.0, fit_v ? sv : 0.0,                         //
      fit_u ? su : 0.0, fit_u ? suu : 1.0, fit_u && fit_v ? suv : 0.0,  //
      fit_v ? sv : 0.0, fit_u && fit_v ? suv : 0.0, fit_v ? svv : 1.0;
  const Eigen::Vector3d atb(sr, fit_u ? sur : 0.0, fit_v ? svr : 0.0);
  if (!have_last_ || ata != last_ata_) {
    last_ata_ = ata;
    last_ldlt_.compute(ata);
    last_ok_ =
        last_ldlt_.info() == Eigen::Success && last_ldlt_.vectorD().cwiseAbs().minCoeff() > 0.1;
    have_last_ = true;
  }
  if (!last_ok_) return kNaN;
  return (*range_)[size_t(j)] + last_ldlt_.solve(atb)(0);
}

}  // namespace spatialcot::scenegraph::internal
