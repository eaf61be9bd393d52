// Fast first stage of the placement refinement: sequential convex programming with a dual
// coordinate-ascent (Hildreth / projected Gauss-Seidel) QP solver written for this structure.
//
// The objective is sum |p - c|^2 (identity Hessian). Every requirement is a row a . p <= b over
// one or two objects: region half-planes, left/right/front/behind and aligned are linear already;
// each nearby pair's separation (separating axes for box-box, exact distance for box-disc and
// disc-disc) is convex in the positions, so its tangent at the current layout is a lower bound
// and the linear row "tangent >= clearance + margin" is conservative (it implies the pair
// constraint anywhere). With an identity Hessian the QP's dual coordinate ascent is one
// projection per row: p = c - sum lambda_r a_r, lambda_r >= 0, each row update a closed form.
// The rows are re-linearized at the new layout (multipliers warm-started by pair) until the
// layout stops moving or the objective gains less than 0.1 %. A converged round's layout holds
// the true pair constraints (the rows are conservative; pairs beyond the broad phase's slack
// are re-collected and checked each round); from a feasible linearization point the QP is
// feasible and the objective cannot increase. From jammed candidates a linearization can be
// infeasible: the multipliers are capped (an exact L1 penalty, cap raised while rows stay
// violated) and failing rounds re-linearize half-way back, and after 12 rounds without a
// feasible one the stage gives up (the caller then constructs a layout and polishes it here).
#include <algorithm>
#include <cmath>

#include "placement_internal.h"

namespace spatialcot::solvers::internal {
namespace {

struct Body {
  bool movable = false;
  bool disc = false;
  int var = -1;
  double hx = 0, hy = 0;  // half extents (box) or radius in both (disc)
  double c = 1, s = 0;    // cos / sin of the yaw
  Vector2 half_aabb = Vector2::Zero();
  Vector2 cand = Vector2::Zero();
  double ProjRadius(const Vector2& u) const {
    if (disc) return hx;
    return hx * std::abs(u.x() * c + u.y() * s) + hy * std::abs(-u.x() * s + u.y() * c);
  }
};

// Separation of bodies a, b (a lower bound of the exact signed distance: SAT for box-box, exact
// for the others) and its gradient with respect to d = p_b - p_a. Same as PairSeparation with
// the trigonometry precomputed.
double Separation(const Body& a, const Body& b, const Vector2& d, Vector2* grad) {
  if (a.disc && b.disc) {
    const double n = d.norm();
    *grad = n > 1e-12 ? Vector2(d / n) : Vector2(1, 0);
    return n - a.hx - b.hx;
  }
  if (a.disc != b.disc) {
    const Body& box = a.disc ? b : a;
    const Body& disc = a.disc ? a : b;
    const Vector2 dd = a.disc ? Vector2(-d) : d;  // disc centre relative to the box centre
    const Vector2 q(box.c * dd.x() + box.s * dd.y(), -box.s * dd.x() + box.c * dd.y());
    const double ex = std::abs(q.x()) - box.hx, ey = std::abs(q.y()) - box.hy;
    Vector2 gq;
    double dist;
    if (ex > 0 || ey > 0) {
      const Vector2 v(std::max(ex, 0.0), std::max(ey, 0.0));
      dist = v.norm();
      gq = Vector2(q.x() >= 0 ? v.x() : -v.x(), q.y() >= 0 ? v.y() : -v.y()) / dist;
    } else if (ex > ey) {
      dist = ex;
      gq = Vector2(q.x() >= 0 ? 1 : -1, 0);
    } else {
      dist = ey;
      gq = Vector2(0, q.y() >= 0 ? 1 : -1);
    }
    Vector2 g(box.c * gq.x() - box.s * gq.y(), box.s * gq.x() + box.c * gq.y());
    *grad = a.disc ? Vector2(-g) : g;
    return dist - disc.hx;
  }
  double best = -std::numeric_limits<double>::infinity();
  const Vector2 axes[4] = {{a.c, a.s}, {-a.s, a.c}, {b.c, b.s}, {-b.s, b.c}};
  const double own[4] = {a.hx, a.hy, b.hx, b.hy};
  for (int k = 0; k < 4; ++k) {
    const Vector2& u = axes[k];
    const double proj = u.dot(d);
    const double r = own[k] + (k < 2 ? b.ProjRadius(u) : a.ProjRadius(u));
    const double sep = std::abs(proj) - r;
    if (sep > best) {
      best = sep;
      *grad = proj >= 0 ? u : Vector2(-u);
    }
  }
  return best;
}

// One row a_i . p_i + a_j . p_j <= b; j < 0 for a unary row. Fixed objects are folded into b
// (their coefficient is zero).
struct Row {
  int i = -1, j = -1;
  Vector2 ai = Vector2::Zero(), aj = Vector2::Zero();
  double b = 0.0;
  double inv_s = 0.0;  // 1 / |a|^2 over the movable parts
  double norm = 0.0;   // |a|
  double lambda = 0.0;
  int term = -1;  // static term index, -1 for a pair row
};

}  // namespace

bool SolveFast(const Model& model, std::vector<Vector2>* p_io, const RefineOptions& options,
               SolveStats* stats, double extra_slack_m) {
  const int n = static_cast<int>(model.objs.size());
  const double clearance = model.problem->clearance_m;
  const double margin = options.solve_margin_m;
  std::vector<Vector2>& p = *p_io;
  std::vector<Body> bodies(n);
  for (int k = 0; k < n; ++k) {
    const ObjInfo& o = model.objs[k];
    Body& b = bodies[k];
    b.movable = o.movable;
    b.var = o.var;
    b.disc = o.footprint.shape == ShapeType::kCylinder;
    b.hx = b.disc ? o.footprint.radius_m() : 0.5 * o.footprint.size_m.x();
    b.hy = b.disc ? o.footprint.radius_m() : 0.5 * o.footprint.size_m.y();
    b.c = o.cos_yaw;
    b.s = o.sin_yaw;
    b.half_aabb = o.half_aabb;
    b.cand = o.candidate_p;
    if (!o.movable) p[k] = o.fixed_p;
  }
  if (model.movable.empty()) {
    stats->termination = "no movable objects";
    return true;
  }
  // Static terms: linear ones are linearized once, the others (near max, outside, non-convex
  // regions) at every round.
  const int nt = static_cast<int>(model.static_terms.size());
  std::vector<Row> static_rows(nt);
  std::vector<char> static_linear(nt, 0);
  std::vector<Row> rows;
  rows.reserve(nt + 8 * n);
  // Pair multipliers, warm-started across rounds (dense: n is small).
  std::vector<double> pair_lambda(static_cast<size_t>(n) * n, 0.0);
  std::vector<int> pair_seen(static_cast<size_t>(n) * n, -1);
  std::vector<Vector2> p_lin(n);
  Vector2 pp[2], gg[2];

  auto finish_row = [&](Row* r) {
    double s = 0.0;
    if (bodies[r->i].movable) s += r->ai.squaredNorm();
    if (r->j >= 0 && bodies[r->j].movable) s += r->aj.squaredNorm();
    r->inv_s = s > 1e-18 ? 1.0 / s : 0.0;
    r->norm = std::sqrt(s);
  };
  // Linearizes static term t at p into a row (g(p) + grad . (q - p) <= -margin).
  auto linearize_static = [&](int t, Row* r) {
    const Term& term = model.static_terms[t];
    for (size_t k = 0; k < term.objs.size(); ++k) pp[k] = p[term.objs[k]];
    const double g = term.eval(pp, gg);
    r->term = t;
    r->i = term.objs[0];
    r->j = term.objs.size() > 1 ? term.objs[1] : -1;
    double b = -margin - g;
    for (size_t k = 0; k < term.objs.size(); ++k) b += gg[k].dot(pp[k]);
    r->ai = gg[0];
    r->aj = term.objs.size() > 1 ? gg[1] : Vector2::Zero();
    if (!bodies[r->i].movable) {
      b -= r->ai.dot(p[r->i]);
      r->ai.setZero();
    }
    if (r->j >= 0 && !bodies[r->j].movable) {
      b -= r->aj.dot(p[r->j]);
      r->aj.setZero();
    }
    r->b = b;
    finish_row(r);
  };
  for (int t = 0; t < nt; ++t) {
    static_linear[t] = model.static_terms[t].type == TermType::kLinear;
    linearize_static(t, &static_rows[t]);
  }

  // Objective and positions from the multipliers: p = c - sum lambda a.
  auto positions_from_lambda = [&]() {
    for (int k : model.movable) p[k] = bodies[k].cand;
    for (const Row& r : rows) {
      if (r.lambda == 0.0) continue;
      if (bodies[r.i].movable) p[r.i] -= r.lambda * r.ai;
      if (r.j >= 0 && bodies[r.j].movable) p[r.j] -= r.lambda * r.aj;
    }
  };
  // Pairs whose axis-aligned boxes come within clearance + slack.
  auto near_pair = [&](int i, int j, double slack) {
    const double t = clearance + margin + slack;
    return std::abs(p[i].x() - p[j].x()) < bodies[i].half_aabb.x() + bodies[j].half_aabb.x() + t &&
           std::abs(p[i].y() - p[j].y()) < bodies[i].half_aabb.y() + bodies[j].half_aabb.y() + t;
  };
  // True constraints at p (conservative: SAT separation), every term within the tolerance.
  auto holds = [&](double tol) {
    Vector2 g;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (!bodies[i].movable && !bodies[j].movable) continue;
        if (!near_pair(i, j, 0.0)) continue;
        if (clearance - Separation(bodies[i], bodies[j], p[j] - p[i], &g) > tol) return false;
      }
    }
    for (int t = 0; t < nt; ++t) {
      if (static_linear[t]) {
        // A linear term is its row: g(p) = a . p - b - margin.
        const Row& r = static_rows[t];
        double g = r.ai.dot(p[r.i]) - r.b - margin;
        if (r.j >= 0) g += r.aj.dot(p[r.j]);
        if (g > tol) return false;
        continue;
      }
      const Term& term = model.static_terms[t];
      for (size_t k = 0; k < term.objs.size(); ++k) pp[k] = p[term.objs[k]];
      if (term.eval(pp, nullptr) > tol) return false;
    }
    return true;
  };
  auto objective = [&]() {
    double f = 0.0;
    for (int k : model.movable) f += (p[k] - bodies[k].cand).squaredNorm();
    return f;
  };

  const double slack = 0.03 + extra_slack_m;
  const int max_rounds = 40;
  const int max_sweeps_round = 100;
  const int give_up_round = 12;  // rounds without a feasible one before giving up
  const double omega = 1.0;
  constexpr int kFullEvery = 4;
  constexpr double kActiveSlack = 0.02;
  std::vector<int> active;
  active.reserve(rows.capacity());
  const double move_tol = 1e-7;
  // Rows aim at the margin, so a sweep that misses no row by more than a third of it is
  // feasible; it is converged when the multipliers also barely change.
  const double viol_tol = margin / 3.0;
  const double loose_move_tol = 5e-5;
  std::vector<Vector2> best_p;
  double best_f = std::numeric_limits<double>::infinity();
  int sweeps_total = 0;
  // Cap of every multiplier (an exact L1 penalty with weight mu: bounded even when a
  // linearization is infeasible); raised when a converged round still misses rows.
  double mu = 1.0;
  bool last_ok = false;
  double prev_ok_f = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) p_lin[k] = p[k];
  for (int round = 0; round < max_rounds; ++round) {
    if (round >= give_up_round && best_p.empty()) break;
    // Rows at the current layout, multipliers carried over. While rounds fail, linearize
    // half-way back to the previous point (the tangent of a convex separation is a valid
    // bound anywhere; damping stops two linearizations from alternating).
    if (round >= 2 && !last_ok) {
      for (int k : model.movable) p[k] = 0.5 * (p[k] + p_lin[k]);
    }
    rows.clear();
    for (int t = 0; t < nt; ++t) {
      Row r = static_rows[t];
      if (!static_linear[t]) {
        const double lambda = r.lambda;
        linearize_static(t, &r);
        r.lambda = lambda;
      }
      if (r.inv_s > 0.0) rows.push_back(r);
    }
    const size_t first_pair = rows.size();
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (!bodies[i].movable && !bodies[j].movable) continue;
        if (!near_pair(i, j, slack)) continue;
        Row r;
        r.i = i;
        r.j = j;
        Vector2 g;
        const Vector2 d = p[j] - p[i];
        const double sep = Separation(bodies[i], bodies[j], d, &g);
        // sep + g . (d' - d) >= clearance + margin  <=>  g . p_i - g . p_j <= sep - g.d - c - m
        r.ai = g;
        r.aj = -g;
        double b = sep - g.dot(d) - clearance - margin;
        if (!bodies[i].movable) {
          b -= r.ai.dot(p[i]);
          r.ai.setZero();
        }
        if (!bodies[j].movable) {
          b -= r.aj.dot(p[j]);
          r.aj.setZero();
        }
        r.b = b;
        finish_row(&r);
        const size_t key = static_cast<size_t>(i) * n + j;
        r.lambda = pair_seen[key] >= 0 ? pair_lambda[key] : 0.0;
        rows.push_back(r);
      }
    }
    for (int k = 0; k < n; ++k) p_lin[k] = p[k];
    positions_from_lambda();
    // Dual coordinate ascent, forward and backward sweeps. Every kFullEvery-th sweep visits all
    // rows and collects the active ones (positive multiplier or within kActiveSlack of binding);
    // the sweeps in between visit only those. Convergence is decided on full sweeps.
    bool converged = false;
    const int nr = static_cast<int>(rows.size());
    for (Row& r : rows) {
      if (r.j < 0) r.j = r.i;  // unary: a_j = 0, the update of p[j] is a no-op
    }
    for (int sweep = 0; sweep < max_sweeps_round; ++sweep) {
      const bool full = sweep % kFullEvery == 0;
      double max_move = 0.0, max_viol = 0.0;
      const bool fwd = (sweep / kFullEvery) % 2 == 0;
      const int count = full ? nr : static_cast<int>(active.size());
      if (full) active.clear();
      for (int q = 0; q < count; ++q) {
        const int idx = full ? (fwd ? q : nr - 1 - q) : active[fwd ? q : count - 1 - q];
        Row& r = rows[idx];
        Vector2& pi = p[r.i];
        Vector2& pj = p[r.j];
        const double v = r.ai.dot(pi) + r.aj.dot(pj) - r.b;
        if (full) {
          max_viol = std::max(max_viol, v);
          if (r.lambda > 0.0 || v > -kActiveSlack) active.push_back(idx);
        }
        double delta = omega * v * r.inv_s;
        if (r.lambda + delta < 0.0) delta = -r.lambda;
        if (r.lambda + delta > mu) delta = mu - r.lambda;
        if (delta == 0.0) continue;
        r.lambda += delta;
        pi -= delta * r.ai;
        pj -= delta * r.aj;
        max_move = std::max(max_move, std::abs(delta) * r.norm);
      }
      ++sweeps_total;
      if (full && (max_move < move_tol || (max_viol < viol_tol && max_move < loose_move_tol))) {
        converged = true;
        break;
      }
    }
    for (Row& r : rows) {
      if (r.j == r.i) r.j = -1;
    }
    // Keep the multipliers for the next round.
    for (size_t q = 0; q < rows.size(); ++q) {
      const Row& r = rows[q];
      if (q < first_pair) {
        static_rows[r.term].lambda = r.lambda;
      } else {
        const size_t key = static_cast<size_t>(r.i) * n + r.j;
        pair_lambda[key] = r.lambda;
        pair_seen[key] = round;
      }
    }
    double moved = 0.0;
    for (int k : model.movable) moved = std::max(moved, (p[k] - p_lin[k]).norm());
    const bool ok = converged && holds(0.0);
    if (converged && !ok) mu *= 4.0;
    last_ok = ok;
    if (ok) {
      const double f = objective();
      const bool improved = f < best_f;
      if (improved) {
        best_f = f;
        best_p = p;
      }
      // Stop once the layout no longer moves between linearizations or the objective gains
      // less than 0.1 %.
      if (moved < 1e-5 || !improved || f > (1.0 - 1e-3) * prev_ok_f) break;
      prev_ok_f = f;
    }
  }
  stats->iterations += sweeps_total;
  if (best_p.empty()) {
    stats->termination = "fast: no feasible layout";
    return false;
  }
  p = best_p;
  stats->termination = "fast: converged";
  return true;
}

}  // namespace spatialcot::solvers::internal
