// The ray tests and shading of the tabletop renderer (sim/src/render.cc), in one place for every
// renderer that must give the same pixels: sim's Render and datagen's fast table renderer (which
// only skips tests that cannot hit). Inline, so the fast renderer's inner loop keeps them inlined.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "spatialcot/core/geometry.h"

namespace spatialcot::sim::ray {

/// The table top's thickness: its edge band spans z in [-kTableThicknessM, 0] (m).
inline constexpr double kTableThicknessM = 0.04;
/// Hits nearer than this along the ray (m) are the ray's own origin surface, not a hit.
inline constexpr double kEps = 1e-9;
inline constexpr std::array<uint8_t, 3> kTableRgb{156, 118, 84};
inline constexpr std::array<uint8_t, 3> kFloorRgb{112, 112, 118};
inline constexpr std::array<uint8_t, 3> kBackgroundRgb{58, 60, 66};
inline constexpr std::array<uint8_t, 3> kUnknownRgb{128, 128, 128};

/// A hit in an object's local frame: distance along the ray, outward normal, whether on the top.
struct LocalHit {
  double t = std::numeric_limits<double>::infinity();
  Vector3 normal_L = Vector3::UnitZ();
  bool top = false;
};

/// The ray o + t d (local frame) against the box [lo, hi]: the entering face, or no hit.
inline LocalHit HitBox(const Vector3& o, const Vector3& d, const Vector3& lo, const Vector3& hi) {
  LocalHit hit;
  double t_enter = -std::numeric_limits<double>::infinity();
  double t_exit = std::numeric_limits<double>::infinity();
  int enter_axis = -1;
  double enter_sign = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < lo[k] || o[k] > hi[k]) return hit;
      continue;
    }
    double t1 = (lo[k] - o[k]) / d[k];
    double t2 = (hi[k] - o[k]) / d[k];
    double sign = -1.0;  // entering through the low face: outward normal -axis
    if (t1 > t2) {
      std::swap(t1, t2);
      sign = 1.0;
    }
    if (t1 > t_enter) {
      t_enter = t1;
      enter_axis = k;
      enter_sign = sign;
    }
    t_exit = std::min(t_exit, t2);
  }
  if (enter_axis < 0 || t_enter > t_exit || t_enter <= kEps) return hit;
  hit.t = t_enter;
  hit.normal_L = Vector3::Zero();
  hit.normal_L[enter_axis] = enter_sign;
  hit.top = enter_axis == 2 && enter_sign > 0;
  return hit;
}

/// The ray o + t d (local frame) against the upright cylinder of radius r on z in [0, h].
inline LocalHit HitCylinder(const Vector3& o, const Vector3& d, double r, double h) {
  LocalHit hit;
  // Side.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = 2.0 * (o.x() * d.x() + o.y() * d.y());
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      for (const double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
        if (t <= kEps || t >= hit.t) continue;
        const double z = o.z() + t * d.z();
        if (z < 0.0 || z > h) continue;
        const Vector3 p = o + t * d;
        hit.t = t;
        hit.normal_L = Vector3(p.x(), p.y(), 0.0).normalized();
        hit.top = false;
        break;  // the nearer valid side root
      }
    }
  }
  // Caps.
  if (std::abs(d.z()) > 1e-15) {
    for (const double zc : {h, 0.0}) {
      const double t = (zc - o.z()) / d.z();
      if (t <= kEps || t >= hit.t) continue;
      const Vector3 p = o + t * d;
      if (p.x() * p.x() + p.y() * p.y() > r * r) continue;
      hit.t = t;
      hit.normal_L = Vector3(0.0, 0.0, zc > 0.0 ? 1.0 : -1.0);
      hit.top = zc > 0.0;
    }
  }
  return hit;
}

/// The brightness factor of a surface with normal n seen along `view`: a fixed light from above
/// left and a little rim term that keeps faces turned from the light readable.
inline double ShadeFactor(const Vector3& n, const Vector3& view) {
  static const Vector3 light = Vector3(-0.35, -0.45, 1.0).normalized();
  const double diffuse = std::max(0.0, n.dot(light));
  const double facing = std::max(0.0, -n.dot(view));
  return std::min(1.0, 0.30 + 0.60 * diffuse + 0.15 * facing);
}

/// `rgb` shaded by ShadeFactor, each channel rounded.
inline std::array<uint8_t, 3> Shade(std::array<uint8_t, 3> rgb, const Vector3& n,
                                    const Vector3& view) {
  const double k = ShadeFactor(n, view);
  std::array<uint8_t, 3> out;
  for (int i = 0; i < 3; ++i) out[i] = static_cast<uint8_t>(std::lround(rgb[i] * k));
  return out;
}

/// Even-odd crossing test (the boundary has measure zero for rendering).
inline bool InsidePolygon(const Polygon2& poly, const Vector2& p) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vector2& a = poly[i];
    const Vector2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

}  // namespace spatialcot::sim::ray
