#include "spatialcot/solvers/placement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "placement_internal.h"
#include "spatialcot/core/relations.h"

namespace spatialcot::solvers {
namespace internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The extents the directional relations read (core FootprintHalfExtents at the yaw).
Vector2 AabbHalf(const Footprint& f, double yaw) {
  return FootprintHalfExtents(f, {0.0, 0.0, yaw});
}

std::vector<std::pair<Vector2, double>> HalfPlanes(const Polygon2& ccw) {
  std::vector<std::pair<Vector2, double>> out;
  for (size_t i = 0; i < ccw.size(); ++i) {
    const Vector2 e = ccw[(i + 1) % ccw.size()] - ccw[i];
    if (e.norm() < 1e-12) continue;
    const Vector2 n = Vector2(e.y(), -e.x()).normalized();  // outward for CCW
    out.emplace_back(n, n.dot(ccw[i]));
  }
  return out;
}

// Separation of a footprint from a convex polygon (SAT over the polygon normals and the box
// normals; disc: distance of the centre to the polygon minus radius). Gradient w.r.t. position.
double PolygonSeparation(const ObjInfo& o, const Polygon2& ccw, const Vector2& p, Vector2* grad) {
  if (o.footprint.shape == ShapeType::kCylinder) {
    const double h = 1e-7;
    const double v = SignedDistanceToPolygon(ccw, p);
    if (grad) {
      *grad = Vector2((SignedDistanceToPolygon(ccw, p + Vector2(h, 0)) -
                       SignedDistanceToPolygon(ccw, p - Vector2(h, 0))) /
                          (2 * h),
                      (SignedDistanceToPolygon(ccw, p + Vector2(0, h)) -
                       SignedDistanceToPolygon(ccw, p - Vector2(0, h))) /
                          (2 * h));
    }
    return v - o.footprint.radius_m();
  }
  std::vector<Vector2> axes;
  for (const auto& [n, b] : HalfPlanes(ccw)) axes.push_back(n);
  axes.emplace_back(o.cos_yaw, o.sin_yaw);
  axes.emplace_back(-o.sin_yaw, o.cos_yaw);
  double best = -kInf;
  for (const Vector2& u : axes) {
    double lo = kInf, hi = -kInf;
    for (const auto& v : ccw) {
      lo = std::min(lo, u.dot(v));
      hi = std::max(hi, u.dot(v));
    }
    const double c = u.dot(p), r = o.ProjectionRadius(u);
    // Separation along +u (object beyond hi) and -u (object before lo).
    const double s1 = (c - r) - hi, s2 = lo - (c + r);
    if (s1 > best) {
      best = s1;
      if (grad) *grad = u;
    }
    if (s2 > best) {
      best = s2;
      if (grad) *grad = -u;
    }
  }
  return best;
}

double NumericExcursion(const ObjInfo& o, const Polygon2& region, const Vector2& p, Vector2* grad) {
  auto f = [&](const Vector2& q) {
    return FootprintExcursion(o.footprint, Pose2{q.x(), q.y(), o.yaw_rad}, region);
  };
  if (grad) {
    const double h = 1e-7;
    *grad = Vector2((f(p + Vector2(h, 0)) - f(p - Vector2(h, 0))) / (2 * h),
                    (f(p + Vector2(0, h)) - f(p - Vector2(0, h))) / (2 * h));
  }
  return f(p);
}

// Terms keeping object k inside a region (polygon CCW).
// `halfplanes`: the polygon's half-planes when it is convex (computed once by the caller), else
// empty.
void AddInsideTerms(const Model& m, int k, const Polygon2& ccw,
                    const std::vector<std::pair<Vector2, double>>& halfplanes,
                    const std::string& kind, std::vector<Term>* out) {
  const ObjInfo& o = m.objs[k];
  if (!halfplanes.empty()) {
    for (const auto& [n, b] : halfplanes) {
      Term t;
      t.type = TermType::kLinear;
      t.kind = kind;
      t.a = o.id;
      t.objs = {k};
      const double r = o.ProjectionRadius(n);
      const Vector2 nn = n;
      const double bb = b;
      t.eval = [nn, bb, r](const Vector2* p, Vector2* g) {
        if (g) g[0] = nn;
        return nn.dot(p[0]) + r - bb;
      };
      out->push_back(std::move(t));
    }
    return;
  }
  Term t;
  t.type = TermType::kGeneric;
  t.kind = kind;
  t.a = o.id;
  t.objs = {k};
  const ObjInfo oc = o;
  const Polygon2 region = ccw;
  t.eval = [oc, region](const Vector2* p, Vector2* g) {
    return NumericExcursion(oc, region, p[0], g);
  };
  out->push_back(std::move(t));
}

// Per-pair violation of a binary relation (<= 0 holds), for the assignment of `references`: the
// negated core value (core/relations.h) at the fixed yaws' extents.
double BinaryValue(const Predicate& pred, const ObjInfo& s, const ObjInfo& r, const Vector2& ps,
                   const Vector2& pr) {
  if (IsDirectionalRelation(pred.relation)) {
    return -DirectionalValue(pred.relation, ps, s.half_aabb, pr, r.half_aabb, pred.margin_m);
  }
  if (pred.relation == Relation::kNear) return -NearValue(ps, pr, pred.min_m, pred.max_m);
  return 0.0;
}

// Bottleneck assignment of subjects to distinct references: minimizes the largest pair value.
// Returns the reference index per subject (empty when there are fewer references than subjects).
std::vector<int> BottleneckAssignment(const std::vector<std::vector<double>>& cost,
                                      double* bottleneck) {
  const int ns = static_cast<int>(cost.size());
  const int nr = ns == 0 ? 0 : static_cast<int>(cost[0].size());
  if (ns == 0 || nr < ns) {
    *bottleneck = kInf;
    return {};
  }
  std::vector<double> thresholds;
  for (const auto& row : cost) thresholds.insert(thresholds.end(), row.begin(), row.end());
  std::sort(thresholds.begin(), thresholds.end());
  auto match = [&](double th, std::vector<int>* assign) {
    std::vector<int> ref_of(nr, -1);
    std::function<bool(int, std::vector<char>&)> augment = [&](int s, std::vector<char>& seen) {
      for (int r = 0; r < nr; ++r) {
        if (cost[s][r] > th || seen[r]) continue;
        seen[r] = 1;
        if (ref_of[r] < 0 || augment(ref_of[r], seen)) {
          ref_of[r] = s;
          return true;
        }
      }
      return false;
    };
    for (int s = 0; s < ns; ++s) {
      std::vector<char> seen(nr, 0);
      if (!augment(s, seen)) return false;
    }
    assign->assign(ns, -1);
    for (int r = 0; r < nr; ++r) {
      if (ref_of[r] >= 0) (*assign)[ref_of[r]] = r;
    }
    return true;
  };
  size_t lo = 0, hi = thresholds.size() - 1;
  std::vector<int> best;
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    std::vector<int> a;
    if (match(thresholds[mid], &a))
      hi = mid;
    else
      lo = mid + 1;
  }
  match(thresholds[lo], &best);
  *bottleneck = thresholds[lo];
  return best;
}

Term BinaryTerm(const Model& m, const Predicate& pred, int si, int ri) {
  Term t;
  t.kind = RelationName(pred.relation);
  t.a = m.objs[si].id;
  t.b = m.objs[ri].id;
  t.objs = {si, ri};
  const Vector2 hs = m.objs[si].half_aabb, hr = m.objs[ri].half_aabb;
  const double margin = pred.margin_m;
  const Relation relation = pred.relation;
  // A directional relation (core/relations.h), linear in the positions at a fixed yaw.
  t.type = TermType::kLinear;
  t.eval = [=](const Vector2* p, Vector2* g) {
    Vector2 d;
    const double v = DirectionalValue(relation, p[0], hs, p[1], hr, margin, g ? &d : nullptr);
    if (g) {
      g[0] = -d;
      g[1] = d;
    }
    return -v;
  };
  return t;
}

}  // namespace

double ObjInfo::ProjectionRadius(const Vector2& u) const {
  if (footprint.shape == ShapeType::kCylinder) return footprint.radius_m();
  const double c = cos_yaw, s = sin_yaw;
  return 0.5 * (footprint.size_m.x() * std::abs(u.x() * c + u.y() * s) +
                footprint.size_m.y() * std::abs(-u.x() * s + u.y() * c));
}

double PairSeparation(const ObjInfo& a, const ObjInfo& b, const Vector2& d, Vector2* grad_d) {
  const bool da = a.footprint.shape == ShapeType::kCylinder;
  const bool db = b.footprint.shape == ShapeType::kCylinder;
  if (da && db) {
    const double n = d.norm();
    if (grad_d) *grad_d = n > 1e-12 ? Vector2(d / n) : Vector2(1, 0);
    return n - a.footprint.radius_m() - b.footprint.radius_m();
  }
  if (da != db) {
    // Box-disc: exact signed distance of the disc centre to the box, minus the radius.
    const ObjInfo& box = da ? b : a;
    const ObjInfo& disc = da ? a : b;
    const Vector2 dd = da ? Vector2(-d) : d;  // disc centre relative to box centre
    const double c = box.cos_yaw, s = box.sin_yaw;
    const Vector2 q(c * dd.x() + s * dd.y(), -s * dd.x() + c * dd.y());
    const Vector2 h = 0.5 * box.footprint.size_m;
    const Vector2 e = q.cwiseAbs() - h;
    Vector2 gq;
    double dist;
    if (e.x() > 0 || e.y() > 0) {
      const Vector2 v = e.cwiseMax(0.0);
      dist = v.norm();
      gq = Vector2(q.x() >= 0 ? v.x() : -v.x(), q.y() >= 0 ? v.y() : -v.y()) / dist;
    } else if (e.x() > e.y()) {
      dist = e.x();
      gq = Vector2(q.x() >= 0 ? 1 : -1, 0);
    } else {
      dist = e.y();
      gq = Vector2(0, q.y() >= 0 ? 1 : -1);
    }
    Vector2 g(c * gq.x() - s * gq.y(), s * gq.x() + c * gq.y());
    if (da) g = -g;
    if (grad_d) *grad_d = g;
    return dist - disc.footprint.radius_m();
  }
  double best = -kInf;
  const Vector2 axes[4] = {{a.cos_yaw, a.sin_yaw},
                           {-a.sin_yaw, a.cos_yaw},
                           {b.cos_yaw, b.sin_yaw},
                           {-b.sin_yaw, b.cos_yaw}};
  for (const Vector2& u : axes) {
    const double proj = u.dot(d);
    const double sep = std::abs(proj) - a.ProjectionRadius(u) - b.ProjectionRadius(u);
    if (sep > best) {
      best = sep;
      if (grad_d) *grad_d = proj >= 0 ? u : Vector2(-u);
    }
  }
  return best;
}

static std::vector<Term> static_terms_copy(const Model& m) { return m.static_terms; }

Term Model::PairTerm(int i, int j) const {
  Term t;
  t.type = TermType::kSeparation;
  t.kind = "overlap";
  t.a = objs[i].id;
  t.b = objs[j].id;
  t.objs = {i, j};
  const ObjInfo a = objs[i], b = objs[j];
  const double c = problem->clearance_m;
  t.eval = [a, b, c](const Vector2* p, Vector2* g) {
    Vector2 gd;
    const double sep = PairSeparation(a, b, p[1] - p[0], &gd);
    if (g) {
      g[0] = gd;
      g[1] = -gd;
    }
    return c - sep;
  };
  return t;
}

std::vector<std::pair<int, int>> Model::NearbyPairs(const std::vector<Vector2>& p,
                                                    double slack) const {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(objs.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!objs[i].movable && !objs[j].movable) continue;
      const double gap = (p[i] - p[j]).norm() - objs[i].bounding_radius - objs[j].bounding_radius;
      if (gap < problem->clearance_m + slack) out.emplace_back(i, j);
    }
  }
  return out;
}

std::vector<Vector2> Model::Positions(const double* x) const {
  std::vector<Vector2> p(objs.size());
  for (size_t k = 0; k < objs.size(); ++k) {
    p[k] = objs[k].movable ? Vector2(x[2 * objs[k].var], x[2 * objs[k].var + 1]) : objs[k].fixed_p;
  }
  return p;
}

std::vector<Pose2> Model::Poses(const std::vector<Vector2>& p) const {
  std::vector<Pose2> out(objs.size());
  for (size_t k = 0; k < objs.size(); ++k) out[k] = {p[k].x(), p[k].y(), objs[k].yaw_rad};
  return out;
}

double Model::EvalTerm(const Term& t, const std::vector<Vector2>& p,
                       std::vector<Vector2>* grad) const {
  Vector2 pp[2], gg[2];
  for (size_t k = 0; k < t.objs.size(); ++k) pp[k] = p[t.objs[k]];
  const double v = t.eval(pp, grad ? gg : nullptr);
  if (grad) grad->assign(gg, gg + t.objs.size());
  return v;
}

Result<Model> BuildModel(const PlacementProblem& problem) {
  SPATIALCOT_RETURN_IF_ERROR(problem.Validate());
  Model m;
  m.problem = &problem;
  for (const auto& o : problem.objects) {
    ObjInfo info;
    info.id = o.id;
    info.footprint = o.footprint;
    info.movable = o.movable;
    const Pose2& pose = o.movable ? o.candidate_pose : o.current_pose;
    info.yaw_rad = pose.yaw_rad;
    info.cos_yaw = std::cos(info.yaw_rad);
    info.sin_yaw = std::sin(info.yaw_rad);
    info.fixed_p = o.current_pose.p();
    info.candidate_p = o.movable ? o.candidate_pose.p() : o.current_pose.p();
    info.half_aabb = AabbHalf(o.footprint, info.yaw_rad);
    info.bounding_radius = o.footprint.BoundingRadius();
    if (o.movable) {
      info.var = static_cast<int>(m.movable.size());
      m.movable.push_back(static_cast<int>(m.objs.size()));
    }
    m.objs.push_back(info);
  }
  const Polygon2 region = MakeCounterClockwise(problem.region);
  m.region_convex = IsConvexCcw(region);
  if (m.region_convex) m.region_halfplanes = HalfPlanes(region);
  m.static_terms.reserve(4 * m.movable.size() + 2 * problem.constraints.size());
  for (int k : m.movable) {
    AddInsideTerms(m, k, region, m.region_halfplanes, "region", &m.static_terms);
  }

  auto subjects_of = [&](const Predicate& pred) {
    std::vector<int> s;
    if (pred.subjects.empty()) {
      s = m.movable;
    } else {
      for (const auto& id : pred.subjects) s.push_back(problem.FindIndex(id));
    }
    return s;
  };
  for (const Predicate& pred : problem.constraints) {
    const std::vector<int> subjects = subjects_of(pred);
    switch (pred.relation) {
      case Relation::kLeftOf:
      case Relation::kRightOf:
      case Relation::kInFrontOf:
      case Relation::kBehind:
      case Relation::kNear: {
        std::vector<int> refs;
        if (!pred.reference.empty()) {
          refs.push_back(problem.FindIndex(pred.reference));
        } else {
          for (const auto& id : pred.references) refs.push_back(problem.FindIndex(id));
        }
        std::vector<int> assign(subjects.size(), 0);
        if (refs.size() > 1 || (pred.reference.empty() && !refs.empty())) {
          std::vector<std::vector<double>> cost(subjects.size(), std::vector<double>(refs.size()));
          for (size_t s = 0; s < subjects.size(); ++s) {
            for (size_t r = 0; r < refs.size(); ++r) {
              cost[s][r] =
                  subjects[s] == refs[r]
                      ? kInf
                      : BinaryValue(pred, m.objs[subjects[s]], m.objs[refs[r]],
                                    m.objs[subjects[s]].candidate_p, m.objs[refs[r]].candidate_p);
            }
          }
          double bottleneck;
          assign = BottleneckAssignment(cost, &bottleneck);
          if (assign.empty() || !std::isfinite(bottleneck)) {
            return InfeasibleError("relation " + RelationName(pred.relation) + ": " +
                                   std::to_string(subjects.size()) +
                                   " subjects cannot be matched to distinct references among " +
                                   std::to_string(refs.size()));
          }
        }
        for (size_t s = 0; s < subjects.size(); ++s) {
          const int si = subjects[s], ri = refs[assign[s]];
          if (pred.relation == Relation::kNear) {
            const ObjInfo a = m.objs[si], b = m.objs[ri];
            Term tmax;
            tmax.type = TermType::kNearMax;
            tmax.kind = "near";
            tmax.a = a.id;
            tmax.b = b.id;
            tmax.objs = {si, ri};
            const double mx = pred.max_m, mn = pred.min_m;
            if (std::isfinite(mx)) {
              // The two sides of core NearValue as separate terms (max: convex in the pair).
              tmax.eval = [mx](const Vector2* p, Vector2* g) {
                Vector2 d;
                const double v = NearValue(p[0], p[1], -kInf, mx, g ? &d : nullptr);
                if (g) {
                  g[0] = -d;
                  g[1] = d;
                }
                return -v;
              };
              m.static_terms.push_back(tmax);
            }
            if (mn > 0.0) {
              Term tmin = tmax;
              tmin.type = TermType::kSeparation;
              tmin.eval = [mn](const Vector2* p, Vector2* g) {
                Vector2 d;
                const double v = NearValue(p[0], p[1], mn, kInf, g ? &d : nullptr);
                if (g) {
                  g[0] = -d;
                  g[1] = d;
                }
                return -v;
              };
              m.static_terms.push_back(tmin);
            }
          } else {
            m.static_terms.push_back(BinaryTerm(m, pred, si, ri));
          }
        }
        break;
      }
      case Relation::kInside: {
        const Polygon2 r = MakeCounterClockwise(pred.region_T);
        const std::vector<std::pair<Vector2, double>> hp =
            IsConvexCcw(r) ? HalfPlanes(r) : std::vector<std::pair<Vector2, double>>{};
        for (int k : subjects) {
          if (m.objs[k].movable) AddInsideTerms(m, k, r, hp, "inside", &m.static_terms);
        }
        break;
      }
      case Relation::kOutside: {
        const Polygon2 r = MakeCounterClockwise(pred.region_T);
        for (int k : subjects) {
          if (!m.objs[k].movable) continue;
          Term t;
          t.type = IsConvexCcw(r) ? TermType::kSeparation : TermType::kGeneric;
          t.kind = "outside";
          t.a = m.objs[k].id;
          t.objs = {k};
          const ObjInfo o = m.objs[k];
          t.eval = [o, r](const Vector2* p, Vector2* g) {
            Vector2 gg;
            const double sep = PolygonSeparation(o, r, p[0], &gg);
            if (g) g[0] = -gg;
            return -sep;
          };
          m.static_terms.push_back(std::move(t));
        }
        break;
      }
      case Relation::kAligned: {
        // core AlignedValue >= 0 as its linear pieces (AlignedPairValue on every ordered pair);
        // for axis "any" the strip along x or y, whichever the candidates spread less across (a
        // sufficient form: a strip in another direction is not searched).
        int coord = pred.axis == "y" ? 0 : 1;
        if (pred.axis == "any") {
          double sx = 0, sy = 0;
          for (int a : subjects) {
            for (int b : subjects) {
              sx = std::max(sx, std::abs(m.objs[a].candidate_p.x() - m.objs[b].candidate_p.x()));
              sy = std::max(sy, std::abs(m.objs[a].candidate_p.y() - m.objs[b].candidate_p.y()));
            }
          }
          coord = sy <= sx ? 1 : 0;
        }
        const double tol = pred.tolerance_m;
        for (size_t a = 0; a < subjects.size(); ++a) {
          for (size_t b = 0; b < subjects.size(); ++b) {
            if (a == b) continue;
            Term t;
            t.type = TermType::kLinear;
            t.kind = "aligned";
            t.a = m.objs[subjects[a]].id;
            t.b = m.objs[subjects[b]].id;
            t.objs = {subjects[a], subjects[b]};
            t.eval = [coord, tol](const Vector2* p, Vector2* g) {
              Vector2 d;
              const double v = AlignedPairValue(p[0], p[1], coord, tol, g ? &d : nullptr);
              if (g) {
                g[0] = -d;
                g[1] = d;
              }
              return -v;
            };
            m.static_terms.push_back(std::move(t));
          }
        }
        break;
      }
      default:
        break;  // on / within_table / no_overlap: implied or not a placement matter
    }
  }
  return m;
}

bool ProjectFeasible(const Model& model, std::vector<Vector2>* p, const RefineOptions& options,
                     RandomGenerator& rng, int max_sweeps, SolveStats* stats) {
  const double margin = 2.0 * options.solve_margin_m;
  std::vector<Term> terms;
  std::vector<Vector2> grad;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    if (sweep % 10 == 0) {
      terms = static_terms_copy(model);
      for (const auto& [i, j] : model.NearbyPairs(*p, 0.05)) terms.push_back(model.PairTerm(i, j));
    }
    std::vector<int> order(terms.size());
    std::iota(order.begin(), order.end(), 0);
    rng.Shuffle(order);
    bool any = false;
    for (int ti : order) {
      const Term& t = terms[ti];
      const double g = model.EvalTerm(t, *p, &grad);
      if (g <= -0.5 * margin) continue;
      double norm2 = 0.0;
      for (size_t k = 0; k < t.objs.size(); ++k) {
        if (model.objs[t.objs[k]].movable) norm2 += grad[k].squaredNorm();
      }
      if (norm2 < 1e-18) continue;
      any = true;
      // Over-relaxed step to g = -margin along the gradient.
      const double step = 1.2 * (g + margin) / norm2;
      for (size_t k = 0; k < t.objs.size(); ++k) {
        if (model.objs[t.objs[k]].movable) (*p)[t.objs[k]] -= step * grad[k];
      }
    }
    stats->iterations += 1;
    if (!any) {
      // Re-collect the pairs: the sweep is only conclusive with all nearby pairs present.
      bool clean = true;
      for (const auto& [i, j] : model.NearbyPairs(*p, 0.0)) {
        if (model.EvalTerm(model.PairTerm(i, j), *p, nullptr) > -0.5 * margin) clean = false;
      }
      if (clean) {
        stats->termination = "projection converged";
        return true;
      }
      sweep = (sweep / 10) * 10 + 9;  // force a re-collection
    }
  }
  stats->termination = "projection sweep limit";
  return false;
}

bool GreedyConstruct(const Model& model, std::vector<Vector2>* p, const RefineOptions& options,
                     RandomGenerator& rng, double shuffle, double step_m, SolveStats* stats) {
  const double margin = 2.0 * options.solve_margin_m;
  const int n = static_cast<int>(model.objs.size());
  std::vector<int> order = model.movable;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return model.objs[a].footprint.Area() > model.objs[b].footprint.Area();
  });
  for (size_t i = 0; i + 1 < order.size(); ++i) {
    if (rng.Bernoulli(shuffle)) std::swap(order[i], order[i + 1]);
  }
  const std::vector<Vector2> p_start = *p;
  std::vector<std::vector<std::pair<int, int>>> rings;
  std::vector<std::pair<int, int>> scratch;
  // An object that finds no spot moves to the front of the order and the layout is rebuilt.
  for (int attempt = 0; attempt < 6; ++attempt) {
    *p = p_start;
    std::vector<char> placed(n, 0);
    for (int k = 0; k < n; ++k) placed[k] = model.objs[k].movable ? 0 : 1;
    int failed = -1;
    // Terms by object: static terms whose objects are all placed once k is.
    const auto [lo, hi] = PolygonBounds(model.problem->region);
    const int max_ring = static_cast<int>(std::ceil((hi - lo).norm() / step_m)) + 1;
    std::vector<Vector2> grad;
    for (int k : order) {
      std::vector<const Term*> checks;
      for (const Term& t : model.static_terms) {
        if (std::find(t.objs.begin(), t.objs.end(), k) == t.objs.end()) continue;
        bool ready = true;
        for (int o : t.objs) ready = ready && (o == k || placed[o]);
        if (ready) checks.push_back(&t);
      }
      std::vector<Term> pairs;
      for (int o = 0; o < n; ++o) {
        if (o != k && placed[o]) pairs.push_back(model.PairTerm(std::min(o, k), std::max(o, k)));
      }
      const Vector2 c = model.objs[k].candidate_p;
      auto ok_at = [&](const Vector2& q) {
        (*p)[k] = q;
        for (const Term* t : checks) {
          if (model.EvalTerm(*t, *p, nullptr) > -margin) return false;
        }
        for (const Term& t : pairs) {
          const int other = t.objs[0] == k ? t.objs[1] : t.objs[0];
          const double gap = ((*p)[other] - q).norm() - model.objs[other].bounding_radius -
                             model.objs[k].bounding_radius;
          if (gap > model.problem->clearance_m + margin) continue;
          if (model.EvalTerm(t, *p, nullptr) > -margin) return false;
        }
        return true;
      };
      bool found = false;
      for (int ring = 0; ring <= max_ring && !found; ++ring) {
        // Grid offsets on the square ring at Chebyshev distance `ring`, nearest first by
        // Euclidean norm (computed once per ring and shared by all objects).
        // Rings beyond kCachedRings (a region metres wide) are made on the fly, not kept.
        constexpr int kCachedRings = 256;
        const std::vector<std::pair<int, int>>* ring_pts = nullptr;
        if (ring < static_cast<int>(rings.size())) {
          ring_pts = &rings[ring];
        } else {
          scratch.clear();
          if (ring == 0) {
            scratch.emplace_back(0, 0);
          } else {
            for (int i = -ring; i <= ring; ++i) {
              scratch.emplace_back(i, -ring);
              scratch.emplace_back(i, ring);
              if (i > -ring && i < ring) {
                scratch.emplace_back(-ring, i);
                scratch.emplace_back(ring, i);
              }
            }
            std::stable_sort(scratch.begin(), scratch.end(), [](const auto& a, const auto& b) {
              return a.first * a.first + a.second * a.second <
                     b.first * b.first + b.second * b.second;
            });
          }
          if (ring == static_cast<int>(rings.size()) && ring < kCachedRings) {
            rings.push_back(scratch);
            ring_pts = &rings.back();
          } else {
            ring_pts = &scratch;
          }
        }
        for (const auto& [ix, iy] : *ring_pts) {
          const Vector2 q = c + step_m * Vector2(ix, iy);
          ++stats->iterations;
          if (q.x() < lo.x() || q.y() < lo.y() || q.x() > hi.x() || q.y() > hi.y()) continue;
          if (ok_at(q)) {
            found = true;
            break;
          }
        }
      }
      if (!found) {
        stats->termination = "no free spot for " + model.objs[k].id;
        failed = k;
        break;
      }
      placed[k] = 1;
    }
    if (failed < 0) {
      stats->termination = "constructed";
      return true;
    }
    order.erase(std::find(order.begin(), order.end(), failed));
    order.insert(order.begin(), failed);
  }
  return false;
}

bool IsConvexCcw(const Polygon2& poly) {
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Vector2 a = poly[(i + 1) % n] - poly[i];
    const Vector2 b = poly[(i + 2) % n] - poly[(i + 1) % n];
    if (a.x() * b.y() - a.y() * b.x() < -1e-12) return false;
  }
  return true;
}

}  // namespace internal

using internal::ObjInfo;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double NowMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The exact check of a pair relation: the negated core value (core/relations.h); for parallel
// and facing an angle, radians.
double ExactBinary(const Predicate& pred, const PlacementObject& s, const Pose2& ps,
                   const PlacementObject& r, const Pose2& pr) {
  return -PairRelationValue(pred, s.footprint, ps, r.footprint, pr);
}

bool SegmentsCross(const Vector2& a, const Vector2& b, const Vector2& c, const Vector2& d) {
  auto cross = [](const Vector2& u, const Vector2& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// How deep the footprint reaches into the polygon (<= 0 when entirely outside).
double ExactOutsideViolation(const Footprint& f, const Pose2& pose, const Polygon2& region) {
  if (f.shape == ShapeType::kCylinder) {
    return f.radius_m() - SignedDistanceToPolygon(region, pose.p());
  }
  const Polygon2 box = RectangleCorners(pose, f.size_m);
  double worst = -kInf;
  for (const auto& c : box) worst = std::max(worst, -SignedDistanceToPolygon(region, c));
  for (const auto& v : region) worst = std::max(worst, -SignedDistanceToPolygon(box, v));
  if (worst <= 0.0) {
    // No vertex inside either: still intersecting when edges cross.
    for (size_t i = 0; i < box.size(); ++i) {
      for (size_t j = 0; j < region.size(); ++j) {
        if (SegmentsCross(box[i], box[(i + 1) % box.size()], region[j],
                          region[(j + 1) % region.size()])) {
          return 1e-3;
        }
      }
    }
  }
  return worst;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
Status PlacementProblem::Validate() const {
  if (region.size() < 3)
    return InvalidArgumentError("placement problem: region needs >= 3 vertices");
  if (std::abs(SignedArea(region)) < 1e-12) {
    return InvalidArgumentError("placement problem: region has zero area");
  }
  for (const Vector2& v : region) {
    if (!v.allFinite())
      return InvalidArgumentError("placement problem: region has a non-finite vertex");
  }
  // A region whose outline crosses itself has no inside to keep objects in (and its bounds may
  // reach far beyond the table: the construction's search grid spans them).
  const size_t nr = region.size();
  for (size_t i = 0; i < nr; ++i) {
    for (size_t j = i + 2; j < nr; ++j) {
      if (i == 0 && j == nr - 1) continue;  // adjacent through the closing edge
      if (SegmentsCrossProperly(region[i], region[(i + 1) % nr], region[j], region[(j + 1) % nr])) {
        std::ostringstream m;
        m << "placement problem: the region's outline crosses itself (edges " << i << " and " << j
          << ")";
        return InvalidArgumentError(m.str());
      }
    }
  }
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) {
    return InvalidArgumentError("placement problem: clearance_m must be finite and >= 0");
  }
  std::set<std::string> ids;
  for (const auto& o : objects) {
    if (o.id.empty()) return InvalidArgumentError("placement problem: an object has an empty id");
    if (!ids.insert(o.id).second) {
      return InvalidArgumentError("placement problem: duplicate object id '" + o.id + "'");
    }
    if (!(o.footprint.size_m.x() > 0.0) || !(o.footprint.size_m.y() > 0.0) ||
        !std::isfinite(o.footprint.size_m.x()) || !std::isfinite(o.footprint.size_m.y())) {
      return InvalidArgumentError("placement problem: object '" + o.id +
                                  "' needs a positive finite size");
    }
    for (const Pose2* p : {&o.current_pose, &o.candidate_pose}) {
      if (!std::isfinite(p->x) || !std::isfinite(p->y) || !std::isfinite(p->yaw_rad)) {
        return InvalidArgumentError("placement problem: object '" + o.id +
                                    "' has a non-finite pose");
      }
    }
  }
  for (size_t c = 0; c < constraints.size(); ++c) {
    const Predicate& p = constraints[c];
    const std::string where = "placement problem: constraint " + std::to_string(c) + " (" +
                              RelationName(p.relation) + ")";
    for (const auto& id : p.subjects) {
      if (!ids.count(id)) return InvalidArgumentError(where + ": unknown subject '" + id + "'");
    }
    const bool binary = IsPairRelation(p.relation);
    if (binary) {
      if (p.subjects.empty()) return InvalidArgumentError(where + ": needs subjects");
      if (p.reference.empty() && p.references.empty()) {
        return InvalidArgumentError(where + ": needs a reference");
      }
      if (!p.reference.empty() && !ids.count(p.reference)) {
        return InvalidArgumentError(where + ": unknown reference '" + p.reference + "'");
      }
      for (const auto& id : p.references) {
        if (!ids.count(id)) return InvalidArgumentError(where + ": unknown reference '" + id + "'");
      }
      for (const auto& id : p.subjects) {
        if (id == p.reference)
          return InvalidArgumentError(where + ": '" + id + "' refers to itself");
      }
    }
    if ((p.relation == Relation::kInside || p.relation == Relation::kOutside) &&
        p.region_T.size() < 3) {
      return InvalidArgumentError(where + ": region_T needs >= 3 vertices");
    }
    if (p.relation == Relation::kAligned && p.axis != "x" && p.axis != "y" && p.axis != "any") {
      return InvalidArgumentError(where + ": axis must be x, y or any");
    }
  }
  return Status::Ok();
}

int PlacementProblem::FindIndex(const std::string& id) const {
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

std::string SolverKindName(SolverKind kind) {
  switch (kind) {
    case SolverKind::kCeres:
      return "ceres";
    case SolverKind::kIpopt:
      return "ipopt";
    case SolverKind::kAuto:
      return "auto";
    case SolverKind::kFast:
      return "fast";
  }
  return "auto";
}

Result<SolverKind> ParseSolverKind(const std::string& name) {
  if (name == "ceres") return SolverKind::kCeres;
  if (name == "ipopt") return SolverKind::kIpopt;
  if (name == "auto") return SolverKind::kAuto;
  if (name == "fast") return SolverKind::kFast;
  return InvalidArgumentError("unknown solver '" + name +
                              "' (expected ceres, ipopt, auto or fast)");
}

void RefineOptions::Validate() const {
  if (max_iterations < 1) throw std::invalid_argument("RefineOptions: max_iterations must be >= 1");
  if (!(candidate_weight > 0.0) || !std::isfinite(candidate_weight)) {
    throw std::invalid_argument("RefineOptions: candidate_weight must be finite and > 0");
  }
  if (!(feasibility_tolerance_m >= 0.0)) {
    throw std::invalid_argument("RefineOptions: feasibility_tolerance_m must be >= 0");
  }
  if (!(solve_margin_m >= 0.0) || solve_margin_m > 0.01) {
    throw std::invalid_argument("RefineOptions: solve_margin_m must be in [0, 0.01]");
  }
  if (max_outer_rounds < 1)
    throw std::invalid_argument("RefineOptions: max_outer_rounds must be >= 1");
  if (max_restarts < 0) throw std::invalid_argument("RefineOptions: max_restarts must be >= 0");
  if (!(restart_sigma_m >= 0.0))
    throw std::invalid_argument("RefineOptions: restart_sigma_m must be >= 0");
  if (rotation_solver == SolverKind::kFast) {
    throw std::invalid_argument("RefineOptions: rotation_solver must be ceres, ipopt or auto");
  }
  if (!(turn_cost_m_per_rad >= 0.0) || !std::isfinite(turn_cost_m_per_rad)) {
    throw std::invalid_argument("RefineOptions: turn_cost_m_per_rad must be finite and >= 0");
  }
  if (!(rotation_trigger_move_m >= 0.0)) {
    throw std::invalid_argument("RefineOptions: rotation_trigger_move_m must be >= 0");
  }
  if (rotation_starts < 1)
    throw std::invalid_argument("RefineOptions: rotation_starts must be >= 1");
}

std::string Violation::ToString() const {
  std::ostringstream os;
  os << kind << " " << a;
  if (!b.empty()) os << " / " << b;
  os << " by " << amount_m << " m";
  return os.str();
}

std::string RefineSummary::BriefReport() const {
  std::ostringstream os;
  os << "Placement refinement (" << solver_used << "): " << (feasible ? "feasible" : "infeasible")
     << ", max violation " << max_violation_m << " m, " << iterations << " iterations, " << restarts
     << " restarts, " << time_ms << " ms, " << termination;
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

std::vector<Violation> CheckPlacement(const PlacementProblem& problem,
                                      const std::vector<Pose2>& poses, double tolerance_m) {
  if (poses.size() != problem.objects.size()) {
    throw std::invalid_argument("CheckPlacement: " + std::to_string(poses.size()) + " poses for " +
                                std::to_string(problem.objects.size()) + " objects");
  }
  std::vector<Violation> out;
  auto add = [&](std::string kind, std::string a, std::string b, double amount) {
    if (amount > tolerance_m) out.push_back({std::move(kind), std::move(a), std::move(b), amount});
  };
  const auto& objs = problem.objects;
  const Polygon2 region = MakeCounterClockwise(problem.region);
  for (size_t i = 0; i < objs.size(); ++i) {
    if (objs[i].movable) {
      add("region", objs[i].id, "", FootprintExcursion(objs[i].footprint, poses[i], region));
    }
    for (size_t j = i + 1; j < objs.size(); ++j) {
      if (!objs[i].movable && !objs[j].movable) continue;
      // Broad phase: the exact distance is at least the gap between the enclosing circles, so a
      // pair whose circles are farther apart than the clearance (plus the tolerance) holds.
      const double circle_gap = (poses[i].p() - poses[j].p()).norm() -
                                objs[i].footprint.BoundingRadius() -
                                objs[j].footprint.BoundingRadius();
      if (circle_gap > problem.clearance_m + std::abs(tolerance_m) + 1e-9) continue;
      const double sd =
          FootprintSignedDistance(objs[i].footprint, poses[i], objs[j].footprint, poses[j]);
      add("overlap", objs[i].id, objs[j].id, problem.clearance_m - sd);
    }
  }
  for (const Predicate& pred : problem.constraints) {
    std::vector<int> subjects;
    if (pred.subjects.empty()) {
      for (size_t k = 0; k < objs.size(); ++k) {
        if (objs[k].movable) subjects.push_back(static_cast<int>(k));
      }
    } else {
      for (const auto& id : pred.subjects) subjects.push_back(problem.FindIndex(id));
    }
    if (std::any_of(subjects.begin(), subjects.end(), [](int s) { return s < 0; })) {
      add(RelationName(pred.relation), "?", "", kInf);
      continue;
    }
    const std::string name = RelationName(pred.relation);
    switch (pred.relation) {
      case Relation::kLeftOf:
      case Relation::kRightOf:
      case Relation::kInFrontOf:
      case Relation::kBehind:
      case Relation::kNear:
      case Relation::kParallel:
      case Relation::kFacing: {
        std::vector<int> refs;
        if (!pred.reference.empty()) {
          refs.push_back(problem.FindIndex(pred.reference));
        } else {
          for (const auto& id : pred.references) refs.push_back(problem.FindIndex(id));
        }
        if (refs.empty() || std::any_of(refs.begin(), refs.end(), [](int r) { return r < 0; })) {
          add(name, objs[subjects[0]].id, "?", kInf);
          break;
        }
        if (!pred.reference.empty()) {
          for (int s : subjects) {
            add(name, objs[s].id, objs[refs[0]].id,
                ExactBinary(pred, objs[s], poses[s], objs[refs[0]], poses[refs[0]]));
          }
        } else {
          std::vector<std::vector<double>> cost(subjects.size(), std::vector<double>(refs.size()));
          for (size_t s = 0; s < subjects.size(); ++s) {
            for (size_t r = 0; r < refs.size(); ++r) {
              cost[s][r] = subjects[s] == refs[r]
                               ? kInf
                               : ExactBinary(pred, objs[subjects[s]], poses[subjects[s]],
                                             objs[refs[r]], poses[refs[r]]);
            }
          }
          double bottleneck;
          const auto assign = internal::BottleneckAssignment(cost, &bottleneck);
          add(name, objs[subjects[0]].id, "(matched references)",
              assign.empty() ? kInf : bottleneck);
        }
        break;
      }
      case Relation::kInside:
        for (int s : subjects) {
          add(name, objs[s].id, "",
              FootprintExcursion(objs[s].footprint, poses[s], MakeCounterClockwise(pred.region_T)));
        }
        break;
      case Relation::kOutside:
        for (int s : subjects) {
          add(name, objs[s].id, "",
              ExactOutsideViolation(objs[s].footprint, poses[s],
                                    MakeCounterClockwise(pred.region_T)));
        }
        break;
      case Relation::kAligned: {
        std::vector<Vector2> centres;
        for (int a : subjects) centres.push_back(poses[a].p());
        add(name, subjects.empty() ? "" : objs[subjects[0]].id, "",
            -AlignedValue(centres, pred.axis, pred.tolerance_m));
        break;
      }
      default:
        break;
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Violation& a, const Violation& b) { return a.amount_m > b.amount_m; });
  return out;
}

namespace internal {
double MaxViolation(const PlacementProblem& problem, const std::vector<Pose2>& poses,
                    double tolerance_m, std::string* worst) {
  const auto v = CheckPlacement(problem, poses, tolerance_m);
  if (v.empty()) return 0.0;
  if (worst) *worst = v.front().ToString();
  return v.front().amount_m;
}
}  // namespace internal

namespace {

// Reasons a problem is infeasible that can be seen without solving. Empty when none.
// `at_any_yaw`: only the reasons that no turn changes (the fits-at-its-yaw check left out).
std::string ObviousInfeasibility(const PlacementProblem& problem, const internal::Model& model,
                                 bool at_any_yaw = false) {
  // (A string stream is only built for a message: constructing one costs more than the checks.)
  const double region_area = std::abs(SignedArea(problem.region));
  double area = 0.0;
  for (const auto& o : problem.objects) area += o.footprint.Area();
  if (area > region_area) {
    std::ostringstream os;
    os << "total footprint area " << area << " m^2 exceeds the region area " << region_area
       << " m^2";
    return os.str();
  }
  const auto [lo, hi] = PolygonBounds(problem.region);
  for (const auto& info : model.objs) {
    if (!info.movable || at_any_yaw) continue;
    if (2 * info.half_aabb.x() > hi.x() - lo.x() + 1e-12 ||
        2 * info.half_aabb.y() > hi.y() - lo.y() + 1e-12) {
      std::ostringstream os;
      os << "object '" << info.id << "' (" << 2 * info.half_aabb.x() << " x "
         << 2 * info.half_aabb.y() << " m at its yaw) does not fit in the region ("
         << hi.x() - lo.x() << " x " << hi.y() - lo.y() << " m)";
      return os.str();
    }
  }
  // Contradictory orderings: a cycle in the left/right or front/back graph.
  for (int axis = 0; axis < 2; ++axis) {
    std::map<std::string, std::set<std::string>> before;  // a must be before b along the axis
    for (const auto& p : problem.constraints) {
      if (p.reference.empty()) continue;
      for (const auto& s : p.subjects) {
        if (axis == 0 && p.relation == Relation::kLeftOf) before[s].insert(p.reference);
        if (axis == 0 && p.relation == Relation::kRightOf) before[p.reference].insert(s);
        if (axis == 1 && p.relation == Relation::kInFrontOf) before[s].insert(p.reference);
        if (axis == 1 && p.relation == Relation::kBehind) before[p.reference].insert(s);
      }
    }
    if (before.empty()) continue;
    std::map<std::string, int> state;
    std::vector<std::string> stack;
    std::string cycle;
    std::function<bool(const std::string&)> dfs = [&](const std::string& u) {
      state[u] = 1;
      stack.push_back(u);
      for (const auto& v : before[u]) {
        if (state[v] == 1) {
          auto it = std::find(stack.begin(), stack.end(), v);
          for (; it != stack.end(); ++it) cycle += *it + " -> ";
          cycle += v;
          return true;
        }
        if (state[v] == 0 && dfs(v)) return true;
      }
      stack.pop_back();
      state[u] = 2;
      return false;
    };
    for (const auto& [u, vs] : before) {
      if (state[u] == 0 && dfs(u)) {
        std::ostringstream os;
        os << "contradictory relations: " << (axis == 0 ? "left-of" : "in-front-of") << " cycle "
           << cycle;
        return os.str();
      }
    }
  }
  for (const auto& p : problem.constraints) {
    if (p.relation != Relation::kNear) continue;
    if (p.min_m > p.max_m) {
      std::ostringstream os;
      os << "near: min_m " << p.min_m << " > max_m " << p.max_m;
      return os.str();
    }
    if (p.reference.empty()) continue;
    const int r = problem.FindIndex(p.reference);
    for (const auto& s : p.subjects) {
      const int k = problem.FindIndex(s);
      // Centre distance of two non-overlapping footprints is at least the sum of their inner
      // radii plus the clearance.
      auto inner = [&](int idx) {
        const auto& f = problem.objects[idx].footprint;
        return f.shape == ShapeType::kCylinder ? f.radius_m() : 0.5 * f.size_m.minCoeff();
      };
      const double min_dist = inner(k) + inner(r) + problem.clearance_m;
      if (p.max_m < min_dist) {
        std::ostringstream os;
        os << "near " << s << " / " << p.reference << ": max_m " << p.max_m
           << " m is below the smallest collision-free centre distance " << min_dist << " m";
        return os.str();
      }
    }
  }
  return "";
}

Result<PlacementSolution> RunRefine(const PlacementProblem& problem, const RefineOptions& options,
                                    SolverKind kind) {
  options.Validate();
  const double t0 = NowMs();
  SPATIALCOT_ASSIGN_OR_RETURN(const internal::Model model, internal::BuildModel(problem));
  const std::string obvious = ObviousInfeasibility(problem, model);
  if (!obvious.empty()) return InfeasibleError("infeasible placement: " + obvious);

  PlacementSolution sol;
  RefineSummary& sum = sol.summary;
  sum.solver_used = kind == SolverKind::kAuto ? "ceres+ipopt" : SolverKindName(kind);
  RandomGenerator rng(options.seed);
  std::vector<Vector2> p0(model.objs.size());
  for (size_t k = 0; k < model.objs.size(); ++k) p0[k] = model.objs[k].candidate_p;
  double best_violation = kInf;
  std::string best_worst;
  // The exact check of a layout; fills the solution (found after `restarts` restarts) when it
  // passes, else keeps the least violating one for the message.
  auto accept = [&](const std::vector<Vector2>& q, const std::string& name,
                    const std::string& termination, int restarts) {
    std::string worst;
    const std::vector<Pose2> poses = model.Poses(q);
    const double v =
        internal::MaxViolation(problem, poses, options.feasibility_tolerance_m, &worst);
    if (v < best_violation) {
      best_violation = v;
      best_worst = worst;
    }
    if (v > 0.0) return false;
    sol.poses = poses;
    for (size_t k = 0; k < problem.objects.size(); ++k) {
      if (!problem.objects[k].movable) sol.poses[k] = problem.objects[k].current_pose;
    }
    sum.feasible = true;
    sum.max_violation_m = 0.0;
    sum.restarts = restarts;
    sum.solver_used = name;
    sum.termination = termination;
    sum.time_ms = NowMs() - t0;
    sum.message = "exact check passed";
    return true;
  };
  if (kind == SolverKind::kFast || (kind == SolverKind::kAuto && options.fast_stage)) {
    std::vector<Vector2> p = p0;
    internal::SolveStats stats;
    const bool found = internal::SolveFast(model, &p, options, &stats);
    sum.iterations += stats.iterations;
    if (found && accept(p, "fast", stats.termination, 0)) return sol;
    // Jammed from the candidates: build a feasible layout object by object, then let the fast
    // stage move it back towards the candidates (linearized at a feasible layout every round
    // stays feasible). A 1 cm search grid first (the polish moves the objects off it), 5 mm
    // when that fails.
    std::vector<Vector2> q = p0;
    internal::SolveStats cstats;
    bool built = internal::GreedyConstruct(model, &q, options, rng, 0.0, 0.01, &cstats);
    if (!built) {
      q = p0;
      built = internal::GreedyConstruct(model, &q, options, rng, 0.0, 0.005, &cstats);
    }
    sum.iterations += cstats.iterations;
    if (built) {
      internal::SolveStats pstats;
      std::vector<Vector2> polished = q;
      const bool polished_ok = internal::SolveFast(model, &polished, options, &pstats);
      sum.iterations += pstats.iterations;
      if (polished_ok && accept(polished, "construction+fast", pstats.termination, 0)) {
        return sol;
      }
      // Travelling back from the constructed layout the objects can meet pairs that were not
      // near there: once more with rows for every pair within 30 cm more.
      polished = q;
      pstats = {};
      const bool wide_ok = internal::SolveFast(model, &polished, options, &pstats, 0.3);
      sum.iterations += pstats.iterations;
      if (wide_ok && accept(polished, "construction+fast", pstats.termination, 0)) return sol;
      if (accept(q, "construction", cstats.termination, 0)) return sol;
    }
    if (kind == SolverKind::kFast) {
      std::ostringstream os;
      os << "infeasible placement: no feasible layout found by the fast stage ("
         << stats.termination << "; construction: " << cstats.termination << ")";
      if (std::isfinite(best_violation)) {
        os << "; largest violation " << best_violation << " m: " << best_worst;
      }
      return InfeasibleError(os.str());
    }
  }
  for (int start = 0; start <= options.max_restarts; ++start) {
    std::vector<Vector2> p = p0;
    if (start > 0) {
      const double sigma = options.restart_sigma_m * start;
      for (int k : model.movable) p[k] += Vector2(rng.Normal(0, sigma), rng.Normal(0, sigma));
    }
    internal::SolveStats stats;
    if (kind == SolverKind::kIpopt) {
      p = internal::SolveIpopt(model, p, options, &stats);
      sum.iterations += stats.iterations;
      if (accept(p, "ipopt", stats.termination, start)) return sol;
      continue;
    }
    // auto restarts skip Ceres: a jammed layout is better rebuilt object by object.
    if (kind == SolverKind::kCeres || start == 0) {
      p = internal::SolveCeres(model, p, options, &stats);
      sum.iterations += stats.iterations;
      if (accept(p, "ceres", stats.termination, start)) return sol;
      if (kind == SolverKind::kCeres) continue;
    }
    // auto: push the Ceres layout apart until every term holds, then let Ipopt move it back
    // towards the candidates; linearized at a feasible layout its constraints stay feasible.
    internal::SolveStats pstats;
    bool have_feasible =
        start == 0 && internal::ProjectFeasible(model, &p, options, rng, 200, &pstats);
    if (!have_feasible) {
      // Jammed: build a layout object by object near the candidates instead.
      p = p0;
      pstats = {};
      have_feasible = internal::GreedyConstruct(model, &p, options, rng, start == 0 ? 0.0 : 0.3,
                                                0.005, &pstats);
    }
    sum.iterations += pstats.iterations;
    if (!have_feasible) continue;
    RefineOptions polish = options;
    polish.max_outer_rounds = std::min(options.max_outer_rounds, 3);
    internal::SolveStats istats;
    const std::vector<Vector2> q = internal::SolveIpopt(model, p, polish, &istats);
    sum.iterations += istats.iterations;
    if (accept(q, "ceres+ipopt", istats.termination, start)) return sol;
    if (accept(p, "ceres+construction", pstats.termination, start)) return sol;
  }
  std::ostringstream os;
  os << "infeasible placement: no feasible layout found after " << options.max_restarts
     << " restarts (" << SolverKindName(kind) << "); largest violation " << best_violation
     << " m: " << best_worst;
  return InfeasibleError(os.str());
}

}  // namespace

namespace internal {
std::string RotationInvariantInfeasibility(const PlacementProblem& problem) {
  const auto model = BuildModel(problem);
  if (!model.ok()) return model.status().message();
  return ObviousInfeasibility(problem, *model, /*at_any_yaw=*/true);
}

Result<PlacementSolution> RefineFixedYaw(const PlacementProblem& problem,
                                         const RefineOptions& options, SolverKind kind) {
  return RunRefine(problem, options, kind);
}
}  // namespace internal

Result<PlacementSolution> Refine(const PlacementProblem& problem, const RefineOptions& options) {
  return internal::RefineWithRotation(problem, options, options.solver);
}
Result<PlacementSolution> RefineWithCeres(const PlacementProblem& problem,
                                          const RefineOptions& options) {
  return internal::RefineWithRotation(problem, options, SolverKind::kCeres);
}
Result<PlacementSolution> RefineWithIpopt(const PlacementProblem& problem,
                                          const RefineOptions& options) {
  return internal::RefineWithRotation(problem, options, SolverKind::kIpopt);
}

}  // namespace spatialcot::solvers
