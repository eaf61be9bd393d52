// Hard-constraint refinement with Ipopt: min sum w |p - c|^2 subject to every requirement. The
// convex separation terms (pairs: a separating axis; outside; near-min) are linearized at the
// current layout, which is conservative because they are convex in the positions; the problem
// is re-linearized at the new layout for a few rounds. near-max stays nonlinear (convex).
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <map>

#include "placement_internal.h"

namespace spatialcot::solvers::internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

struct Row {
  // Linear: sum coeffs . x <= upper. Near: |P_a - P_b| <= upper.
  std::vector<std::pair<int, double>> coeffs;
  double upper = 0.0;
  bool near = false;
  int var_a = -1, var_b = -1;  // variable blocks (-1 = fixed, use fixed_a / fixed_b)
  Vector2 fixed_a = Vector2::Zero(), fixed_b = Vector2::Zero();
};

class PlacementNlp : public Ipopt::TNLP {
 public:
  PlacementNlp(std::vector<double> x0, std::vector<double> target, double w, std::vector<Row> rows)
      : x0_(std::move(x0)), target_(std::move(target)), w_(w), rows_(std::move(rows)), x_(x0_) {
    const int n = static_cast<int>(x0_.size());
    for (int i = 0; i < n; ++i) HessIndex(i, i);
    for (const Row& r : rows_) {
      if (!r.near) continue;
      for (int va : {r.var_a, r.var_b}) {
        for (int vb : {r.var_a, r.var_b}) {
          if (va < 0 || vb < 0) continue;
          for (int ca = 0; ca < 2; ++ca) {
            for (int cb = 0; cb < 2; ++cb) HessIndex(2 * va + ca, 2 * vb + cb);
          }
        }
      }
    }
  }
  const std::vector<double>& solution() const { return x_; }
  bool has_nonlinear() const {
    return std::any_of(rows_.begin(), rows_.end(), [](const Row& r) { return r.near; });
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Index>(x0_.size());
    m = static_cast<Index>(rows_.size());
    nnz_jac = 0;
    for (const Row& r : rows_) nnz_jac += static_cast<Index>(JacCols(r).size());
    nnz_h = static_cast<Index>(hess_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) {
      xl[i] = -1e19;
      xu[i] = 1e19;
    }
    for (Index k = 0; k < m; ++k) {
      gl[k] = -1e19;
      gu[k] = rows_[k].upper;
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) std::copy(x0_.begin(), x0_.begin() + n, x);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = 0.0;
    for (Index i = 0; i < n; ++i) f += w_ * (x[i] - target_[i]) * (x[i] - target_[i]);
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    for (Index i = 0; i < n; ++i) g[i] = 2 * w_ * (x[i] - target_[i]);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    for (Index k = 0; k < m; ++k) {
      const Row& r = rows_[k];
      if (r.near) {
        g[k] = (Pa(r, x) - Pb(r, x)).norm();
      } else {
        double v = 0.0;
        for (const auto& [i, c] : r.coeffs) v += c * x[i];
        g[k] = v;
      }
    }
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index m, Index, Index* irow, Index* jcol,
                  Number* values) override {
    Index e = 0;
    for (Index k = 0; k < m; ++k) {
      const Row& r = rows_[k];
      if (values == nullptr) {
        for (int c : JacCols(r)) {
          irow[e] = k;
          jcol[e] = c;
          ++e;
        }
        continue;
      }
      if (!r.near) {
        for (const auto& [i, c] : r.coeffs) values[e++] = c;
        continue;
      }
      const Vector2 d = Pa(r, x) - Pb(r, x);
      const double nrm = d.norm();
      const Vector2 u = nrm > 1e-12 ? Vector2(d / nrm) : Vector2(1, 0);
      if (r.var_a >= 0) {
        values[e++] = u.x();
        values[e++] = u.y();
      }
      if (r.var_b >= 0) {
        values[e++] = -u.x();
        values[e++] = -u.y();
      }
    }
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index, Index* irow, Index* jcol, Number* values) override {
    if (values == nullptr) {
      for (const auto& [rc, idx] : hess_) {
        irow[idx] = rc.first;
        jcol[idx] = rc.second;
      }
      return true;
    }
    std::fill(values, values + hess_.size(), 0.0);
    for (Index i = 0; i < n; ++i) values[hess_.at({i, i})] += 2 * w_ * obj_factor;
    for (Index k = 0; k < m; ++k) {
      const Row& r = rows_[k];
      if (!r.near) continue;
      const Vector2 d = Pa(r, x) - Pb(r, x);
      const double nrm = std::max(d.norm(), 1e-9);
      const Vector2 u = d / nrm;
      const Eigen::Matrix2d H = lambda[k] * (Eigen::Matrix2d::Identity() - u * u.transpose()) / nrm;
      const int vars[2] = {r.var_a, r.var_b};
      const double sign[2] = {1.0, -1.0};
      for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) {
          if (vars[a] < 0 || vars[b] < 0) continue;
          for (int ca = 0; ca < 2; ++ca) {
            for (int cb = 0; cb < 2; ++cb) {
              const int ri = 2 * vars[a] + ca, ci = 2 * vars[b] + cb;
              if (ri < ci) continue;  // lower triangle
              values[hess_.at({ri, ci})] += sign[a] * sign[b] * H(ca, cb);
            }
          }
        }
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
    status_ = status;
  }
  Ipopt::SolverReturn status() const { return status_; }

 private:
  Vector2 Pa(const Row& r, const Number* x) const {
    return r.var_a >= 0 ? Vector2(x[2 * r.var_a], x[2 * r.var_a + 1]) : r.fixed_a;
  }
  Vector2 Pb(const Row& r, const Number* x) const {
    return r.var_b >= 0 ? Vector2(x[2 * r.var_b], x[2 * r.var_b + 1]) : r.fixed_b;
  }
  std::vector<int> JacCols(const Row& r) const {
    std::vector<int> cols;
    if (!r.near) {
      for (const auto& [i, c] : r.coeffs) cols.push_back(i);
      return cols;
    }
    for (int v : {r.var_a, r.var_b}) {
      if (v >= 0) {
        cols.push_back(2 * v);
        cols.push_back(2 * v + 1);
      }
    }
    return cols;
  }
  void HessIndex(int r, int c) {
    if (r < c) std::swap(r, c);
    hess_.emplace(std::make_pair(r, c), static_cast<int>(hess_.size()));
  }

  std::vector<double> x0_, target_;
  double w_;
  std::vector<Row> rows_;
  std::map<std::pair<int, int>, int> hess_;
  std::vector<double> x_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
};

}  // namespace

std::vector<Vector2> SolveIpopt(const Model& model, const std::vector<Vector2>& p0,
                                const RefineOptions& options, SolveStats* stats) {
  const int nv = static_cast<int>(model.movable.size());
  std::vector<Vector2> p = p0;
  if (nv == 0) {
    stats->termination = "no movable objects";
    return p;
  }
  std::vector<double> target(2 * nv);
  for (int v = 0; v < nv; ++v) {
    target[2 * v] = model.objs[model.movable[v]].candidate_p.x();
    target[2 * v + 1] = model.objs[model.movable[v]].candidate_p.y();
  }
  const double margin = options.solve_margin_m;
  std::vector<Vector2> best = p;
  double best_worst = 1e300;
  for (int round = 0; round < options.max_outer_rounds; ++round) {
    std::vector<Term> terms = model.static_terms;
    for (const auto& [i, j] : model.NearbyPairs(p, 0.1)) terms.push_back(model.PairTerm(i, j));
    std::vector<Row> rows;
    for (const Term& t : terms) {
      Row r;
      if (t.type == TermType::kNearMax) {
        r.near = true;
        const int a = t.objs[0], b = t.objs[1];
        r.var_a = model.objs[a].var;
        r.var_b = model.objs[b].var;
        r.fixed_a = p[a];
        r.fixed_b = p[b];
        if (r.var_a < 0 && r.var_b < 0) continue;
        // g = |d| - max  <=  -margin   <=>   |d| <= max - margin; recover max from eval.
        const double gv = model.EvalTerm(t, p, nullptr);
        r.upper = (p[a] - p[b]).norm() - gv - margin;
        rows.push_back(r);
        continue;
      }
      std::vector<Vector2> grad;
      const double gv = model.EvalTerm(t, p, &grad);
      // g(p0) + sum grad_k . (p_k - p0_k) <= -margin over the movable objects.
      double rhs = -margin - gv;
      bool any = false;
      for (size_t k = 0; k < t.objs.size(); ++k) {
        const int v = model.objs[t.objs[k]].var;
        if (v < 0) continue;
        any = true;
        r.coeffs.emplace_back(2 * v, grad[k].x());
        r.coeffs.emplace_back(2 * v + 1, grad[k].y());
        rhs += grad[k].dot(p[t.objs[k]]);
      }
      if (!any) continue;
      // Merge duplicate variables (a term over the same object twice cannot happen, but keep the
      // Jacobian well-formed regardless).
      r.upper = rhs;
      rows.push_back(std::move(r));
    }
    std::vector<double> x0(2 * nv);
    for (int v = 0; v < nv; ++v) {
      x0[2 * v] = p[model.movable[v]].x();
      x0[2 * v + 1] = p[model.movable[v]].y();
    }
    Ipopt::SmartPtr<PlacementNlp> nlp =
        new PlacementNlp(x0, target, options.candidate_weight, rows);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetIntegerValue("max_iter", options.max_iterations);
    app->Options()->SetNumericValue("tol", 1e-9);
    app->Options()->SetNumericValue("constr_viol_tol", 1e-9);
    app->Options()->SetStringValue("linear_solver", "mumps");
    app->Options()->SetStringValue("mu_strategy", "adaptive");
    if (!nlp->has_nonlinear()) {
      app->Options()->SetStringValue("jac_c_constant", "yes");
      app->Options()->SetStringValue("jac_d_constant", "yes");
      app->Options()->SetStringValue("hessian_constant", "yes");
    }
    if (app->Initialize() != Ipopt::Solve_Succeeded) {
      stats->termination = "ipopt initialization failed";
      return p;
    }
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
    stats->iterations += IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
    switch (st) {
      case Ipopt::Solve_Succeeded:
        stats->termination = "converged";
        break;
      case Ipopt::Solved_To_Acceptable_Level:
        stats->termination = "acceptable";
        break;
      case Ipopt::Infeasible_Problem_Detected:
        stats->termination = "local infeasibility";
        break;
      case Ipopt::Maximum_Iterations_Exceeded:
        stats->termination = "iteration_limit";
        break;
      default:
        stats->termination = "ipopt status " + std::to_string(static_cast<int>(st));
    }
    p = model.Positions(nlp->solution().data());
    // Worst requirement at the new layout (all pairs).
    double worst = -1.0;
    for (const Term& t : model.static_terms) worst = std::max(worst, model.EvalTerm(t, p, nullptr));
    for (const auto& [i, j] : model.NearbyPairs(p, 0.0)) {
      worst = std::max(worst, model.EvalTerm(model.PairTerm(i, j), p, nullptr));
    }
    if (worst < best_worst) {
      best_worst = worst;
      best = p;
    }
    if (worst <= 0.0) return p;
  }
  return best;
}

}  // namespace spatialcot::solvers::internal
