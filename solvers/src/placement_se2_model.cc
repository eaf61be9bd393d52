// The SE(2) model: rows with exact first and second derivatives (placement_se2.h).
#include <algorithm>
#include <cmath>
#include <limits>

#include "placement_se2.h"
#include "spatialcot/core/relations.h"

namespace spatialcot::solvers::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The angular relations are solved with this much to spare (the solve margin's counterpart for
// radians), so the exact check passes.
constexpr double kAngleMarginRad = 1e-4;

// Rows keeping every point of object k inside the convex CCW polygon (outward normals).
void AddContainmentRows(const Se2Model& m, int k, const Polygon2& ccw, std::vector<Se2Row>* out) {
  const Se2Object& o = m.objs[k];
  for (size_t i = 0; i < ccw.size(); ++i) {
    const Vector2 e = ccw[(i + 1) % ccw.size()] - ccw[i];
    if (e.norm() < 1e-12) continue;
    const Vector2 n = Vector2(e.y(), -e.x()).normalized();
    for (const Vector2& v : o.points) {
      Se2Row r;
      r.num_projections = 1;
      r.proj[0] = {k, v, 1.0};
      r.phi_rad = std::atan2(n.y(), n.x());
      r.constant = o.point_radius_m - n.dot(ccw[i]) + m.margin_m;
      out->push_back(r);
    }
  }
}

// first + margin <= second along phi, for every point pair: the extent of object `lo` ends
// before the extent of `hi` starts.
void AddOrderRows(const Se2Model& m, int lo, int hi, double phi, double margin,
                  std::vector<Se2Row>* out) {
  for (const Vector2& va : m.objs[lo].points) {
    for (const Vector2& vb : m.objs[hi].points) {
      Se2Row r;
      r.num_projections = 2;
      r.proj[0] = {lo, va, 1.0};
      r.proj[1] = {hi, vb, -1.0};
      r.phi_rad = phi;
      r.constant = m.objs[lo].point_radius_m + m.objs[hi].point_radius_m + margin + m.margin_m;
      out->push_back(r);
    }
  }
}

Status AddRelationRows(const PlacementProblem& problem, const Predicate& pred, Se2Model* m) {
  std::vector<int> subjects;
  if (pred.subjects.empty()) {
    for (size_t k = 0; k < m->objs.size(); ++k) {
      if (m->objs[k].movable) subjects.push_back(static_cast<int>(k));
    }
  } else {
    for (const auto& id : pred.subjects) subjects.push_back(problem.FindIndex(id));
  }
  const std::string name = RelationName(pred.relation);
  auto& rows = m->static_rows;
  switch (pred.relation) {
    case Relation::kLeftOf:
    case Relation::kRightOf:
    case Relation::kInFrontOf:
    case Relation::kBehind:
    case Relation::kNear: {
      if (pred.reference.empty()) {
        return FailedPreconditionError("relation " + name +
                                       " with matched references is not modelled in SE(2)");
      }
      const int ref = problem.FindIndex(pred.reference);
      for (int s : subjects) {
        if (s == ref) continue;
        switch (pred.relation) {
          case Relation::kLeftOf:
            AddOrderRows(*m, s, ref, 0.0, pred.margin_m, &rows);
            break;
          case Relation::kRightOf:
            AddOrderRows(*m, ref, s, 0.0, pred.margin_m, &rows);
            break;
          case Relation::kInFrontOf:
            AddOrderRows(*m, s, ref, M_PI / 2, pred.margin_m, &rows);
            break;
          case Relation::kBehind:
            AddOrderRows(*m, ref, s, M_PI / 2, pred.margin_m, &rows);
            break;
          default: {
            Se2Row r;
            r.kind = Se2RowKind::kDistance;
            r.obj_a = s;
            r.obj_b = ref;
            if (std::isfinite(pred.max_m)) {
              r.sign = 1.0;
              r.constant = -pred.max_m + m->margin_m;
              rows.push_back(r);
            }
            if (pred.min_m > 0.0) {
              r.sign = -1.0;
              r.constant = pred.min_m + m->margin_m;
              rows.push_back(r);
            }
          }
        }
      }
      return Status::Ok();
    }
    case Relation::kInside: {
      const Polygon2 ccw = MakeCounterClockwise(pred.region_T);
      if (!IsConvexCcw(ccw)) {
        return FailedPreconditionError("inside a non-convex region is not modelled in SE(2)");
      }
      for (int k : subjects) {
        if (m->objs[k].movable) AddContainmentRows(*m, k, ccw, &rows);
      }
      return Status::Ok();
    }
    case Relation::kAligned: {
      // Centres in a strip (core AlignedPairValue): the spread across the axis (y for a row "x")
      // within twice the tolerance; "any" takes the axis that holds better at the candidates (a
      // strip along x or y is one of the strips core's AlignedValue accepts).
      bool across_y = pred.axis != "y";
      if (pred.axis == "any") {
        double sx = 0, sy = 0;
        for (int a : subjects) {
          for (int b : subjects) {
            const Vector2 d = m->objs[a].candidate_p - m->objs[b].candidate_p;
            sx = std::max(sx, std::abs(d.x()));
            sy = std::max(sy, std::abs(d.y()));
          }
        }
        across_y = sy <= sx;
      }
      for (int a : subjects) {
        for (int b : subjects) {
          if (a == b) continue;
          Se2Row r;
          r.num_projections = 2;
          r.proj[0] = {a, Vector2::Zero(), 1.0};
          r.proj[1] = {b, Vector2::Zero(), -1.0};
          r.phi_rad = across_y ? M_PI / 2 : 0.0;
          r.constant = -2.0 * pred.tolerance_m + m->margin_m;  // core AlignedPairValue
          rows.push_back(r);
        }
      }
      return Status::Ok();
    }
    case Relation::kParallel:
    case Relation::kFacing: {
      if (pred.reference.empty()) {
        return FailedPreconditionError("relation " + name +
                                       " with matched references is not modelled in SE(2)");
      }
      const int ref = problem.FindIndex(pred.reference);
      for (int s : subjects) {
        if (s == ref) continue;
        Se2Row r;
        r.kind = Se2RowKind::kPairRelation;
        r.obj_a = s;
        r.obj_b = ref;
        r.predicate = &pred;
        r.constant = kAngleMarginRad;
        rows.push_back(r);
      }
      return Status::Ok();
    }
    case Relation::kOn:
    case Relation::kWithinTable:
    case Relation::kNoOverlap:
      return Status::Ok();  // the level / implied, as in the fixed-yaw model
    default:
      return FailedPreconditionError("relation " + name + " is not modelled in SE(2)");
  }
}

}  // namespace

void Se2Gradient::Add(int i, double v) {
  for (int k = 0; k < n; ++k) {
    if (idx[k] == i) {
      val[k] += v;
      return;
    }
  }
  idx[n] = i;
  val[n] = v;
  ++n;
}

Pose2 Se2Model::PoseAt(int k, const double* X) const {
  const Se2Object& o = objs[k];
  if (o.ix < 0) return o.pose;
  return {X[o.ix], X[o.ix + 1], o.iyaw >= 0 ? X[o.iyaw] : o.pose.yaw_rad};
}

double Se2Model::Eval(const Se2Row& row, const double* X, Se2Gradient* grad,
                      const Se2HessianSink* hess, double lambda) const {
  auto h = [&](int i, int j, double v) {
    if (hess && i >= 0 && j >= 0) (*hess)(std::max(i, j), std::min(i, j), lambda * v);
  };
  if (grad) grad->n = 0;
  if (row.kind == Se2RowKind::kDistance) {
    const Se2Object &a = objs[row.obj_a], &b = objs[row.obj_b];
    const Vector2 d = PoseAt(row.obj_a, X).p() - PoseAt(row.obj_b, X).p();
    const double nrm = std::max(d.norm(), 1e-9);
    const Vector2 u = d / nrm;
    if (grad) {
      if (a.ix >= 0) grad->Add(a.ix, row.sign * u.x()), grad->Add(a.ix + 1, row.sign * u.y());
      if (b.ix >= 0) grad->Add(b.ix, -row.sign * u.x()), grad->Add(b.ix + 1, -row.sign * u.y());
    }
    if (hess) {
      const Eigen::Matrix2d H = row.sign * (Eigen::Matrix2d::Identity() - u * u.transpose()) / nrm;
      const int ia[2] = {a.ix, b.ix};
      const double sg[2] = {1.0, -1.0};
      for (int p = 0; p < 2; ++p) {
        for (int q = 0; q <= p; ++q) {
          if (ia[p] < 0 || ia[q] < 0) continue;
          for (int r = 0; r < 2; ++r) {
            for (int c = 0; c < 2; ++c) {
              if (p == q && c > r) continue;  // lower triangle of a diagonal block
              h(ia[p] + r, ia[q] + c, sg[p] * sg[q] * H(r, c));
            }
          }
        }
      }
    }
    return row.sign * d.norm() + row.constant;
  }
  if (row.kind == Se2RowKind::kYawDifference) {
    const double ya = PoseAt(row.obj_a, X).yaw_rad;
    const double yb = row.obj_b >= 0 ? PoseAt(row.obj_b, X).yaw_rad : 0.0;
    if (grad) {
      if (objs[row.obj_a].iyaw >= 0) grad->Add(objs[row.obj_a].iyaw, row.sign);
      if (row.obj_b >= 0 && objs[row.obj_b].iyaw >= 0) grad->Add(objs[row.obj_b].iyaw, -row.sign);
    }
    return row.sign * (ya - yb) + row.constant;
  }
  if (row.kind == Se2RowKind::kPairRelation) {
    const Se2Object &a = objs[row.obj_a], &b = objs[row.obj_b];
    PairGradient pg;
    const double v = PairRelationValue(*row.predicate, a.footprint, PoseAt(row.obj_a, X),
                                       b.footprint, PoseAt(row.obj_b, X), grad ? &pg : nullptr);
    if (grad) {
      if (a.ix >= 0) grad->Add(a.ix, -pg.d_p_TS.x()), grad->Add(a.ix + 1, -pg.d_p_TS.y());
      if (a.iyaw >= 0) grad->Add(a.iyaw, -pg.d_yaw_S);
      if (b.ix >= 0) grad->Add(b.ix, -pg.d_p_TR.x()), grad->Add(b.ix + 1, -pg.d_p_TR.y());
      if (b.iyaw >= 0) grad->Add(b.iyaw, -pg.d_yaw_R);
    }
    return row.constant - v;
  }
  const double phi = row.iphi >= 0 ? X[row.iphi] : row.phi_rad;
  const double c = std::cos(phi), s = std::sin(phi);
  double value = row.constant;
  for (int k = 0; k < row.num_projections; ++k) {
    const Se2Projection& pr = row.proj[k];
    const Se2Object& o = objs[pr.obj];
    const Pose2 pose = PoseAt(pr.obj, X);
    const double al = phi - pose.yaw_rad, ca = std::cos(al), sa = std::sin(al);
    const double vx = pr.v.x(), vy = pr.v.y(), sg = pr.sign;
    const double rot = vx * ca + vy * sa;  // n . R v
    value += sg * (pose.x * c + pose.y * s + rot);
    if (grad) {
      if (o.ix >= 0) grad->Add(o.ix, sg * c), grad->Add(o.ix + 1, sg * s);
      if (o.iyaw >= 0) grad->Add(o.iyaw, sg * (vx * sa - vy * ca));
      if (row.iphi >= 0) {
        grad->Add(row.iphi, sg * (-pose.x * s + pose.y * c - vx * sa + vy * ca));
      }
    }
    if (hess) {
      if (row.iphi >= 0 && o.ix >= 0) {
        h(row.iphi, o.ix, -sg * s);
        h(row.iphi, o.ix + 1, sg * c);
      }
      if (o.iyaw >= 0) h(o.iyaw, o.iyaw, -sg * rot);
      if (o.iyaw >= 0 && row.iphi >= 0) h(row.iphi, o.iyaw, sg * rot);
      if (row.iphi >= 0) h(row.iphi, row.iphi, -sg * (pose.x * c + pose.y * s + rot));
    }
  }
  if (row.iphi >= 0 && row.b_coef != 0.0) {
    value += row.b_coef * X[row.iphi + 1];
    if (grad) grad->Add(row.iphi + 1, row.b_coef);
  }
  return value;
}

double Se2Model::Objective(const double* X, double* grad) const {
  double f = 0.0;
  for (const Se2Object& o : objs) {
    if (o.ix < 0) continue;
    const double dx = X[o.ix] - o.candidate_p.x(), dy = X[o.ix + 1] - o.candidate_p.y();
    f += candidate_weight * (dx * dx + dy * dy);
    if (grad) {
      grad[o.ix] = 2 * candidate_weight * dx;
      grad[o.ix + 1] = 2 * candidate_weight * dy;
    }
    if (o.iyaw >= 0) {
      const double dt = X[o.iyaw] - o.candidate_yaw_rad;
      f += turn_weight * dt * dt;
      if (grad) grad[o.iyaw] = 2 * turn_weight * dt;
    }
  }
  return f;
}

void Se2Model::AddPairRows(int i, int j, int iphi, std::vector<Se2Row>* rows) const {
  const double half = 0.5 * (problem->clearance_m + margin_m);
  for (int side = 0; side < 2; ++side) {
    const int k = side == 0 ? i : j;
    for (const Vector2& v : objs[k].points) {
      Se2Row r;
      r.num_projections = 1;
      r.proj[0] = {k, v, side == 0 ? 1.0 : -1.0};
      r.iphi = iphi;
      r.b_coef = side == 0 ? -1.0 : 1.0;
      r.constant = objs[k].point_radius_m + half;
      rows->push_back(r);
    }
  }
}

std::pair<double, double> Se2Model::InitialSeparator(int i, int j, const double* X) const {
  const Pose2 pi = PoseAt(i, X), pj = PoseAt(j, X);
  std::vector<Vector2> axes;
  const Vector2 d = pj.p() - pi.p();
  if (d.norm() > 1e-9) axes.push_back(d.normalized());
  for (const Pose2* p : {&pi, &pj}) {
    const Vector2 a(std::cos(p->yaw_rad), std::sin(p->yaw_rad)), b(-a.y(), a.x());
    for (const Vector2& u : {a, b, Vector2(-a), Vector2(-b)}) axes.push_back(u);
  }
  if (axes.empty()) axes.emplace_back(1, 0);
  auto extent = [&](int k, const Pose2& pose, const Vector2& u, bool upper) {
    double best = upper ? -kInf : kInf;
    const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    for (const Vector2& v : objs[k].points) {
      const Vector2 w(pose.x + c * v.x() - s * v.y(), pose.y + s * v.x() + c * v.y());
      const double t = u.dot(w);
      best = upper ? std::max(best, t + objs[k].point_radius_m)
                   : std::min(best, t - objs[k].point_radius_m);
    }
    return best;
  };
  double best_gap = -kInf, phi = 0.0, b = 0.0;
  for (const Vector2& u : axes) {
    const double hi_i = extent(i, pi, u, true), lo_j = extent(j, pj, u, false);
    if (lo_j - hi_i > best_gap) {
      best_gap = lo_j - hi_i;
      phi = std::atan2(u.y(), u.x());
      b = 0.5 * (hi_i + lo_j);
    }
  }
  return {phi, b};
}

std::vector<std::pair<int, int>> Se2Model::NearbyPairs(const double* X, double slack_m) const {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(objs.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!objs[i].movable && !objs[j].movable) continue;
      const double gap = (PoseAt(i, X).p() - PoseAt(j, X).p()).norm() -
                         objs[i].footprint.BoundingRadius() - objs[j].footprint.BoundingRadius();
      if (gap < problem->clearance_m + slack_m) out.emplace_back(i, j);
    }
  }
  return out;
}

std::vector<Se2Row> Se2Rows(const Se2Model& model, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<Se2Row> rows = model.static_rows;
  for (size_t q = 0; q < pairs.size(); ++q) {
    model.AddPairRows(pairs[q].first, pairs[q].second,
                      model.num_object_vars + 2 * static_cast<int>(q), &rows);
  }
  return rows;
}

double Se2WorstRow(const Se2Model& model, const std::vector<double>& X,
                   const std::vector<std::pair<int, int>>& pairs) {
  double worst = -kInf;
  for (const Se2Row& r : model.static_rows) {
    worst = std::max(worst, model.Eval(r, X.data(), nullptr, nullptr, 0.0));
  }
  // Pairs by the SAT separation at the poses (independent of the separators).
  for (const auto& [i, j] : model.NearbyPairs(X.data(), 0.0)) {
    const Pose2 pi = model.PoseAt(i, X.data()), pj = model.PoseAt(j, X.data());
    const double sd =
        FootprintSignedDistance(model.objs[i].footprint, pi, model.objs[j].footprint, pj);
    worst = std::max(worst, model.problem->clearance_m + model.margin_m * 0.5 - sd);
  }
  (void)pairs;
  return worst;
}

Result<Se2Model> BuildSe2Model(const PlacementProblem& problem, const RefineOptions& options) {
  SPATIALCOT_RETURN_IF_ERROR(problem.Validate());
  Se2Model m;
  m.problem = &problem;
  m.candidate_weight = options.candidate_weight;
  m.turn_weight =
      options.candidate_weight * options.turn_cost_m_per_rad * options.turn_cost_m_per_rad;
  m.margin_m = options.solve_margin_m;
  int nx = 0;
  for (const auto& o : problem.objects) {
    Se2Object so;
    so.footprint = o.footprint;
    so.movable = o.movable;
    so.pose = o.movable ? o.candidate_pose : o.current_pose;
    so.candidate_p = so.pose.p();
    so.candidate_yaw_rad = so.pose.yaw_rad;
    if (o.footprint.shape == ShapeType::kCylinder) {
      so.points = {Vector2::Zero()};
      so.point_radius_m = o.footprint.radius_m();
    } else {
      const Vector2 h = 0.5 * o.footprint.size_m;
      so.points = {{h.x(), h.y()}, {-h.x(), h.y()}, {-h.x(), -h.y()}, {h.x(), -h.y()}};
    }
    if (o.movable) {
      so.ix = nx;
      nx += 2;
      if (o.may_turn && o.footprint.shape != ShapeType::kCylinder) so.iyaw = nx++;
    }
    m.objs.push_back(so);
  }
  m.num_object_vars = nx;
  const Polygon2 region = MakeCounterClockwise(problem.region);
  if (!IsConvexCcw(region)) {
    return FailedPreconditionError("a non-convex region is not modelled in SE(2)");
  }
  for (size_t k = 0; k < m.objs.size(); ++k) {
    if (m.objs[k].movable) AddContainmentRows(m, static_cast<int>(k), region, &m.static_rows);
  }
  for (const Predicate& pred : problem.constraints) {
    SPATIALCOT_RETURN_IF_ERROR(AddRelationRows(problem, pred, &m));
  }
  return m;
}

}  // namespace spatialcot::solvers::internal
