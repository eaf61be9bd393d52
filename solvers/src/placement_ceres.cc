// Soft-penalty refinement with Ceres: hinge residuals on every requirement (penetration depth
// incl. clearance, region, relations) plus a term keeping each object near its candidate, with
// the penalty weight raised over a few rounds (a penalty continuation).
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

#include "placement_internal.h"

namespace spatialcot::solvers::internal {
namespace {

class CandidateCost : public ceres::SizedCostFunction<2, 2> {
 public:
  CandidateCost(const Vector2& c, double sqrt_w) : c_(c), s_(sqrt_w) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    r[0] = s_ * (x[0][0] - c_.x());
    r[1] = s_ * (x[0][1] - c_.y());
    if (J && J[0]) {
      J[0][0] = s_;
      J[0][1] = 0;
      J[0][2] = 0;
      J[0][3] = s_;
    }
    return true;
  }

 private:
  Vector2 c_;
  double s_;
};

// sqrt(w) * max(0, g + margin) for a term over 1 or 2 objects; fixed objects are constants.
class HingeCost : public ceres::CostFunction {
 public:
  HingeCost(const Term* term, const std::vector<Vector2>* fixed_p, std::vector<bool> is_var,
            double sqrt_w, double margin)
      : term_(term), fixed_p_(fixed_p), is_var_(std::move(is_var)), s_(sqrt_w), m_(margin) {
    set_num_residuals(1);
    for (bool v : is_var_) {
      if (v) mutable_parameter_block_sizes()->push_back(2);
    }
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    Vector2 p[2], g[2];
    int block = 0;
    for (size_t k = 0; k < term_->objs.size(); ++k) {
      if (is_var_[k]) {
        p[k] = Vector2(x[block][0], x[block][1]);
        ++block;
      } else {
        p[k] = (*fixed_p_)[term_->objs[k]];
      }
    }
    const double v = term_->eval(p, g) + m_;
    const bool active = v > 0.0;
    r[0] = active ? s_ * v : 0.0;
    if (J) {
      block = 0;
      for (size_t k = 0; k < term_->objs.size(); ++k) {
        if (!is_var_[k]) continue;
        if (J[block]) {
          J[block][0] = active ? s_ * g[k].x() : 0.0;
          J[block][1] = active ? s_ * g[k].y() : 0.0;
        }
        ++block;
      }
    }
    return true;
  }

 private:
  const Term* term_;
  const std::vector<Vector2>* fixed_p_;
  std::vector<bool> is_var_;
  double s_, m_;
};

}  // namespace

std::vector<Vector2> SolveCeres(const Model& model, const std::vector<Vector2>& p0,
                                const RefineOptions& options, SolveStats* stats) {
  std::vector<Vector2> p = p0;
  const int nv = static_cast<int>(model.movable.size());
  if (nv == 0) {
    stats->termination = "no movable objects";
    return p;
  }
  std::vector<double> x(2 * nv);
  for (int v = 0; v < nv; ++v) {
    x[2 * v] = p[model.movable[v]].x();
    x[2 * v + 1] = p[model.movable[v]].y();
  }
  const double margin = options.solve_margin_m;
  const double weights[] = {1e3, 1e6};
  int rounds = 0;
  for (double w_rel : weights) {
    for (int rep = 0; rep < 2 && rounds < options.max_outer_rounds; ++rep, ++rounds) {
      const std::vector<Vector2> cur = model.Positions(x.data());
      std::vector<Term> terms = model.static_terms;
      for (const auto& [i, j] : model.NearbyPairs(cur, 0.05)) terms.push_back(model.PairTerm(i, j));
      ceres::Problem::Options po;
      po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
      ceres::Problem problem(po);
      const double sw_c = std::sqrt(options.candidate_weight);
      for (int v = 0; v < nv; ++v) {
        problem.AddResidualBlock(new CandidateCost(model.objs[model.movable[v]].candidate_p, sw_c),
                                 nullptr, &x[2 * v]);
      }
      const double sw = std::sqrt(w_rel * options.candidate_weight);
      for (const Term& t : terms) {
        std::vector<bool> is_var;
        std::vector<double*> blocks;
        for (int o : t.objs) {
          is_var.push_back(model.objs[o].movable);
          if (model.objs[o].movable) blocks.push_back(&x[2 * model.objs[o].var]);
        }
        if (blocks.empty()) continue;
        problem.AddResidualBlock(new HingeCost(&t, &cur, is_var, sw, margin), nullptr, blocks);
      }
      ceres::Solver::Options so;
      so.max_num_iterations = std::min(options.max_iterations, 50);
      so.linear_solver_type =
          nv <= 100 ? ceres::DENSE_NORMAL_CHOLESKY : ceres::SPARSE_NORMAL_CHOLESKY;
      so.function_tolerance = 1e-12;
      so.gradient_tolerance = 1e-14;
      so.parameter_tolerance = 1e-12;
      so.logging_type = ceres::SILENT;
      so.num_threads = 1;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      stats->iterations += static_cast<int>(summary.iterations.size());
      stats->termination = ceres::TerminationTypeToString(summary.termination_type);
      // Stop raising the weight once every term (all pairs re-collected) holds with the margin.
      const std::vector<Vector2> now = model.Positions(x.data());
      double worst = -1.0;
      for (const Term& t : model.static_terms)
        worst = std::max(worst, model.EvalTerm(t, now, nullptr));
      bool new_pairs = false;
      for (const auto& [i, j] : model.NearbyPairs(now, 0.0)) {
        const double v = model.EvalTerm(model.PairTerm(i, j), now, nullptr);
        worst = std::max(worst, v);
        if (v > 0.0) new_pairs = true;
      }
      if (worst <= 0.0) return now;
      if (!new_pairs) break;  // same pairs: raise the weight
    }
  }
  return model.Positions(x.data());
}

}  // namespace spatialcot::solvers::internal
