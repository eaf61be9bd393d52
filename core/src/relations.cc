#include "spatialcot/core/relations.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace spatialcot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this a centre distance has no direction (the angle relations then hold).
constexpr double kNoDirectionM = 1e-12;

// d/dyaw of FootprintHalfExtents (one-sided at multiples of pi/2: sign(0) taken as +1).
Vector2 HalfExtentsYawDerivative(const Footprint& f, double yaw_rad) {
  if (f.shape == ShapeType::kCylinder) return Vector2::Zero();
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double sc = c >= 0.0 ? 1.0 : -1.0, ss = s >= 0.0 ? 1.0 : -1.0;
  const double hx = 0.5 * f.size_m.x(), hy = 0.5 * f.size_m.y();
  return {-sc * s * hx + ss * c * hy, ss * c * hx - sc * s * hy};
}

// Coordinate of a directional relation (0: x, 1: y).
int DirectionalAxis(Relation r) {
  return r == Relation::kLeftOf || r == Relation::kRightOf ? 0 : 1;
}

// The wrapped difference a - b into [-period/2, period/2).
double WrapTo(double a_minus_b, double period) {
  return a_minus_b - period * std::floor(a_minus_b / period + 0.5);
}

// Gradient of atan2(d) with respect to d.
Vector2 Atan2Gradient(const Vector2& d) { return Vector2(-d.y(), d.x()) / d.squaredNorm(); }

}  // namespace

namespace relations_internal {
void ThrowNotDirectional(Relation relation) {
  throw std::invalid_argument("DirectionalValue: '" + RelationName(relation) +
                              "' is not left_of, right_of, in_front_of or behind");
}
}  // namespace relations_internal

bool IsAngularRelation(Relation r) { return r == Relation::kParallel || r == Relation::kFacing; }

bool IsPairRelation(Relation r) {
  return IsDirectionalRelation(r) || IsAngularRelation(r) || r == Relation::kNear;
}

double ParallelValue(const Footprint& subject, const Pose2& X_TS, const Footprint& reference,
                     const Pose2& X_TR, double tolerance_rad, PairGradient* gradient) {
  if (gradient) *gradient = PairGradient{};
  if (subject.shape == ShapeType::kCylinder) return tolerance_rad;
  // The subject's axis angle and its period (pi: one long axis; pi/2: a square's two).
  const bool square = subject.size_m.x() == subject.size_m.y();
  const double period = square ? 0.5 * M_PI : M_PI;
  const double alpha = X_TS.yaw_rad + (subject.size_m.y() > subject.size_m.x() ? 0.5 * M_PI : 0.0);
  // The reference line's angle phi and its gradient with respect to p_TS (p_TR: the negative).
  double phi = 0.0;
  Vector2 dphi_dps = Vector2::Zero();
  double dphi_dyaw_r = 0.0;
  const Vector2 d = X_TS.p() - X_TR.p();
  if (reference.shape == ShapeType::kCylinder) {
    if (d.norm() <= kNoDirectionM) return tolerance_rad;
    phi = std::atan2(d.y(), d.x()) + 0.5 * M_PI;  // the tangent
    dphi_dps = Atan2Gradient(d);
  } else {
    const Vector2 q = X_TR.InverseTransform(X_TS.p());
    const Vector2 h = 0.5 * reference.size_m;
    // Beyond an x-side (|q_x| - h_x largest): that edge runs along R's y axis.
    const bool x_side = std::abs(q.x()) - h.x() >= std::abs(q.y()) - h.y();
    phi = X_TR.yaw_rad + (x_side ? 0.5 * M_PI : 0.0);
    dphi_dyaw_r = 1.0;
  }
  const double w = WrapTo(alpha - phi, period);
  const double theta = std::abs(w);
  if (gradient) {
    const double s = w >= 0.0 ? 1.0 : -1.0;  // d theta / d (alpha - phi)
    gradient->d_yaw_S = -s;
    gradient->d_p_TS = s * dphi_dps;
    gradient->d_p_TR = -s * dphi_dps;
    gradient->d_yaw_R = s * dphi_dyaw_r;
  }
  return tolerance_rad - theta;
}

double FacingValue(const Pose2& X_TS, const Vector2& p_TR, double tolerance_rad,
                   PairGradient* gradient) {
  if (gradient) *gradient = PairGradient{};
  const Vector2 d = p_TR - X_TS.p();
  if (d.norm() <= kNoDirectionM) return tolerance_rad;
  const double psi = std::atan2(d.y(), d.x());
  const double w = WrapTo(X_TS.yaw_rad - psi, 2.0 * M_PI);
  if (gradient) {
    const double s = w >= 0.0 ? 1.0 : -1.0;
    const Vector2 dpsi_dd = Atan2Gradient(d);  // d = p_TR - p_TS
    gradient->d_yaw_S = -s;
    gradient->d_p_TR = s * dpsi_dd;
    gradient->d_p_TS = -s * dpsi_dd;
  }
  return tolerance_rad - std::abs(w);
}

double PairRelationValue(const Predicate& p, const Footprint& subject, const Pose2& X_TS,
                         const Footprint& reference, const Pose2& X_TR, PairGradient* gradient) {
  if (gradient) *gradient = PairGradient{};
  if (IsDirectionalRelation(p.relation)) {
    Vector2 g;
    const double v = DirectionalValue(p.relation, X_TS.p(), FootprintHalfExtents(subject, X_TS),
                                      X_TR.p(), FootprintHalfExtents(reference, X_TR), p.margin_m,
                                      gradient ? &g : nullptr);
    if (gradient) {
      const int k = DirectionalAxis(p.relation);
      gradient->d_p_TS = g;
      gradient->d_p_TR = -g;
      // Both extents enter with a minus sign (each narrows the gap as it grows).
      gradient->d_yaw_S = -HalfExtentsYawDerivative(subject, X_TS.yaw_rad)[k];
      gradient->d_yaw_R = -HalfExtentsYawDerivative(reference, X_TR.yaw_rad)[k];
    }
    return v;
  }
  switch (p.relation) {
    case Relation::kNear: {
      Vector2 g;
      const double v = NearValue(X_TS.p(), X_TR.p(), p.min_m, p.max_m, gradient ? &g : nullptr);
      if (gradient) {
        gradient->d_p_TS = g;
        gradient->d_p_TR = -g;
      }
      return v;
    }
    case Relation::kParallel:
      return ParallelValue(subject, X_TS, reference, X_TR, p.tolerance_rad, gradient);
    case Relation::kFacing:
      return FacingValue(X_TS, X_TR.p(), p.tolerance_rad, gradient);
    default:
      throw std::invalid_argument("PairRelationValue: '" + RelationName(p.relation) +
                                  "' is not a relation between two footprints");
  }
}

double AlignedValue(const std::vector<Vector2>& c, const std::string& axis, double tolerance_m) {
  auto half_width = [&](const Vector2& normal) {
    double lo = kInf, hi = -kInf;
    for (const auto& q : c) {
      lo = std::min(lo, q.dot(normal));
      hi = std::max(hi, q.dot(normal));
    }
    return 0.5 * (hi - lo);
  };
  if (axis != "x" && axis != "y" && axis != "any") {
    throw std::invalid_argument("AlignedValue: axis '" + axis + "' is not x, y or any");
  }
  double hw = 0.0;
  if (c.size() >= 2) {
    if (axis == "x") {
      hw = half_width(Vector2::UnitY());
    } else if (axis == "y") {
      hw = half_width(Vector2::UnitX());
    } else {
      // The narrowest strip has one side along a hull edge: try every pair's direction.
      hw = kInf;
      for (size_t i = 0; i < c.size(); ++i)
        for (size_t j = i + 1; j < c.size(); ++j) {
          const Vector2 d = c[j] - c[i];
          if (d.norm() < kNoDirectionM) continue;
          hw = std::min(hw, half_width(Vector2(-d.y(), d.x()).normalized()));
        }
      if (!std::isfinite(hw)) hw = 0.0;
    }
  }
  return tolerance_m - hw;
}

}  // namespace spatialcot
