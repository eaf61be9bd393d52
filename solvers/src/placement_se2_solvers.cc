// The SE(2) refinement's two solvers over the rows of placement_se2.h: Ceres (hinge penalties
// with analytic Jacobians, the weight raised over rounds) and Ipopt (the rows as hard
// constraints, exact Jacobian and Hessian of the Lagrangian).
#include <ceres/ceres.h>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <map>

#include "placement_se2.h"

namespace spatialcot::solvers::internal {
namespace {

// Parameter block of each variable index: its start and size (position 2, yaw 1, separator 2).
std::vector<std::pair<int, int>> BlockOf(const Se2Model& model, int n) {
  std::vector<std::pair<int, int>> block(n, {-1, 0});
  for (const Se2Object& o : model.objs) {
    if (o.ix >= 0) block[o.ix] = block[o.ix + 1] = {o.ix, 2};
    if (o.iyaw >= 0) block[o.iyaw] = {o.iyaw, 1};
  }
  for (int i = model.num_object_vars; i + 1 < n; i += 2) block[i] = block[i + 1] = {i, 2};
  return block;
}

// sqrt(w) * max(0, g(X)) of one row; the row's parameter blocks in `starts` (sizes alongside).
class RowCost : public ceres::CostFunction {
 public:
  RowCost(const Se2Model* model, Se2Row row, std::vector<std::pair<int, int>> blocks,
          std::vector<double>* scratch, double sqrt_w)
      : model_(model), row_(row), blocks_(std::move(blocks)), scratch_(scratch), s_(sqrt_w) {
    set_num_residuals(1);
    for (const auto& b : blocks_) mutable_parameter_block_sizes()->push_back(b.second);
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    for (size_t b = 0; b < blocks_.size(); ++b) {
      for (int k = 0; k < blocks_[b].second; ++k) (*scratch_)[blocks_[b].first + k] = x[b][k];
    }
    Se2Gradient g;
    const double v = model_->Eval(row_, scratch_->data(), &g, nullptr, 0.0);
    const bool active = v > 0.0;
    r[0] = active ? s_ * v : 0.0;
    if (!J) return true;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      if (J[b]) std::fill(J[b], J[b] + blocks_[b].second, 0.0);
    }
    if (!active) return true;
    for (int e = 0; e < g.n; ++e) {
      for (size_t b = 0; b < blocks_.size(); ++b) {
        const int off = g.idx[e] - blocks_[b].first;
        if (off >= 0 && off < blocks_[b].second && J[b]) J[b][off] = s_ * g.val[e];
      }
    }
    return true;
  }

 private:
  const Se2Model* model_;
  Se2Row row_;
  std::vector<std::pair<int, int>> blocks_;
  std::vector<double>* scratch_;
  double s_;
};

// sqrt(w) * (x - target) over a block of 1 or 2 values.
class AnchorCost : public ceres::CostFunction {
 public:
  AnchorCost(std::vector<double> target, double sqrt_w) : t_(std::move(target)), s_(sqrt_w) {
    set_num_residuals(static_cast<int>(t_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(t_.size()));
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const int n = static_cast<int>(t_.size());
    for (int i = 0; i < n; ++i) r[i] = s_ * (x[0][i] - t_[i]);
    if (J && J[0]) {
      for (int i = 0; i < n * n; ++i) J[0][i] = (i % (n + 1) == 0) ? s_ : 0.0;
    }
    return true;
  }

 private:
  std::vector<double> t_;
  double s_;
};

// Adds separators (initialized at X) for nearby pairs not yet in `pairs`; true when any was new.
bool AddNewPairs(const Se2Model& model, std::vector<double>* X,
                 std::vector<std::pair<int, int>>* pairs, double slack_m) {
  bool added = false;
  for (const auto& pr : model.NearbyPairs(X->data(), slack_m)) {
    if (std::find(pairs->begin(), pairs->end(), pr) != pairs->end()) continue;
    const auto [phi, b] = model.InitialSeparator(pr.first, pr.second, X->data());
    pairs->push_back(pr);
    X->push_back(phi);
    X->push_back(b);
    added = true;
  }
  return added;
}

}  // namespace

std::vector<double> SolveSe2Ceres(const Se2Model& model, std::vector<double> X,
                                  std::vector<std::pair<int, int>>* pairs,
                                  const RefineOptions& options, Se2Stats* stats) {
  AddNewPairs(model, &X, pairs, 0.05);
  const double weights[] = {1e3, 1e6};
  int rounds = 0;
  for (double w_rel : weights) {
    for (int rep = 0; rep < 2 && rounds < options.max_outer_rounds; ++rep, ++rounds) {
      std::vector<double> scratch = X;
      const std::vector<std::pair<int, int>> block = BlockOf(model, static_cast<int>(X.size()));
      ceres::Problem::Options po;
      po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
      ceres::Problem problem(po);
      const double sw = std::sqrt(model.candidate_weight), st = std::sqrt(model.turn_weight);
      for (const Se2Object& o : model.objs) {
        if (o.ix < 0) continue;
        problem.AddResidualBlock(new AnchorCost({o.candidate_p.x(), o.candidate_p.y()}, sw),
                                 nullptr, &X[o.ix]);
        if (o.iyaw >= 0) {
          problem.AddResidualBlock(new AnchorCost({o.candidate_yaw_rad}, st), nullptr, &X[o.iyaw]);
        }
      }
      const double sh = std::sqrt(w_rel * model.candidate_weight);
      for (const Se2Row& row : Se2Rows(model, *pairs)) {
        Se2Gradient g;
        model.Eval(row, X.data(), &g, nullptr, 0.0);
        std::vector<std::pair<int, int>> blocks;
        for (int e = 0; e < g.n; ++e) {
          const auto b = block[g.idx[e]];
          if (std::find(blocks.begin(), blocks.end(), b) == blocks.end()) blocks.push_back(b);
        }
        if (blocks.empty()) continue;
        std::vector<double*> ptrs;
        for (const auto& b : blocks) ptrs.push_back(&X[b.first]);
        problem.AddResidualBlock(new RowCost(&model, row, blocks, &scratch, sh), nullptr, ptrs);
      }
      ceres::Solver::Options so;
      so.max_num_iterations = std::min(options.max_iterations, 50);
      // Dense below ~20 objects with their pairs, sparse above (a dense factorization of a few
      // hundred variables dominates then).
      so.linear_solver_type =
          X.size() <= 80 ? ceres::DENSE_NORMAL_CHOLESKY : ceres::SPARSE_NORMAL_CHOLESKY;
      so.function_tolerance = 1e-12;
      so.gradient_tolerance = 1e-14;
      so.parameter_tolerance = 1e-12;
      so.logging_type = ceres::SILENT;
      so.num_threads = 1;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      stats->iterations += static_cast<int>(summary.iterations.size());
      stats->termination = ceres::TerminationTypeToString(summary.termination_type);
      const bool new_pairs = AddNewPairs(model, &X, pairs, 0.02);
      if (!new_pairs && Se2WorstRow(model, X, *pairs) <= 0.0) return X;
      if (!new_pairs) break;  // same pairs: raise the weight
    }
  }
  return X;
}

namespace {

using Ipopt::Index;
using Ipopt::Number;

class Se2Nlp : public Ipopt::TNLP {
 public:
  Se2Nlp(const Se2Model* model, std::vector<double> x0, std::vector<Se2Row> rows)
      : model_(model), x0_(std::move(x0)), rows_(std::move(rows)), x_(x0_) {
    for (const Se2Object& o : model_->objs) {
      if (o.ix >= 0) Entry(o.ix, o.ix), Entry(o.ix + 1, o.ix + 1);
      if (o.iyaw >= 0) Entry(o.iyaw, o.iyaw);
    }
    const Se2HessianSink sink = [this](int i, int j, double) { Entry(i, j); };
    for (const Se2Row& r : rows_) {
      Se2Gradient g;
      model_->Eval(r, x0_.data(), &g, &sink, 1.0);
      jac_.emplace_back(g.idx, g.idx + g.n);
      nnz_jac_ += g.n;
    }
  }
  const std::vector<double>& solution() const { return x_; }
  Ipopt::SolverReturn status() const { return status_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Index>(x0_.size());
    m = static_cast<Index>(rows_.size());
    nnz_jac = static_cast<Index>(nnz_jac_);
    nnz_h = static_cast<Index>(hess_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) xl[i] = -1e19, xu[i] = 1e19;
    for (const Se2Object& o : model_->objs) {
      if (o.iyaw < 0) continue;  // a yaw within half a turn of the proposal (a box is symmetric)
      xl[o.iyaw] = o.candidate_yaw_rad - M_PI;
      xu[o.iyaw] = o.candidate_yaw_rad + M_PI;
    }
    for (Index k = 0; k < m; ++k) gl[k] = -1e19, gu[k] = 0.0;
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) std::copy(x0_.begin(), x0_.begin() + n, x);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = model_->Objective(x, nullptr);
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    std::fill(g, g + n, 0.0);
    model_->Objective(x, g);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    for (Index k = 0; k < m; ++k) g[k] = model_->Eval(rows_[k], x, nullptr, nullptr, 0.0);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index m, Index, Index* irow, Index* jcol,
                  Number* values) override {
    Index e = 0;
    for (Index k = 0; k < m; ++k) {
      if (values == nullptr) {
        for (int c : jac_[k]) irow[e] = k, jcol[e] = c, ++e;
        continue;
      }
      Se2Gradient g;
      model_->Eval(rows_[k], x, &g, nullptr, 0.0);
      for (int c : jac_[k]) {
        double v = 0.0;
        for (int t = 0; t < g.n; ++t) {
          if (g.idx[t] == c) v = g.val[t];
        }
        values[e++] = v;
      }
    }
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index m, const Number* lambda, bool,
              Index, Index* irow, Index* jcol, Number* values) override {
    if (values == nullptr) {
      for (const auto& [rc, idx] : hess_) irow[idx] = rc.first, jcol[idx] = rc.second;
      return true;
    }
    std::fill(values, values + hess_.size(), 0.0);
    for (const Se2Object& o : model_->objs) {
      if (o.ix < 0) continue;
      values[hess_.at({o.ix, o.ix})] += 2 * model_->candidate_weight * obj_factor;
      values[hess_.at({o.ix + 1, o.ix + 1})] += 2 * model_->candidate_weight * obj_factor;
      if (o.iyaw >= 0) values[hess_.at({o.iyaw, o.iyaw})] += 2 * model_->turn_weight * obj_factor;
    }
    const Se2HessianSink sink = [&](int i, int j, double v) { values[hess_.at({i, j})] += v; };
    for (Index k = 0; k < m; ++k) {
      if (lambda[k] != 0.0) model_->Eval(rows_[k], x, nullptr, &sink, lambda[k]);
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
    status_ = status;
  }

 private:
  void Entry(int i, int j) {
    if (i < j) std::swap(i, j);
    hess_.emplace(std::make_pair(i, j), static_cast<int>(hess_.size()));
  }

  const Se2Model* model_;
  std::vector<double> x0_;
  std::vector<Se2Row> rows_;
  std::vector<std::vector<int>> jac_;
  size_t nnz_jac_ = 0;
  std::map<std::pair<int, int>, int> hess_;
  std::vector<double> x_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
};

}  // namespace

std::vector<double> SolveSe2Ipopt(const Se2Model& model, std::vector<double> X,
                                  std::vector<std::pair<int, int>>* pairs,
                                  const RefineOptions& options, Se2Stats* stats) {
  AddNewPairs(model, &X, pairs, 0.1);
  const int rounds = std::min(options.max_outer_rounds, 4);
  for (int round = 0; round < rounds; ++round) {
    Ipopt::SmartPtr<Se2Nlp> nlp = new Se2Nlp(&model, X, Se2Rows(model, *pairs));
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetIntegerValue("max_iter", std::min(options.max_iterations, 100));
    app->Options()->SetNumericValue("tol", 1e-8);
    app->Options()->SetNumericValue("constr_viol_tol", 1e-9);
    app->Options()->SetStringValue("linear_solver", "mumps");
    app->Options()->SetStringValue("mu_strategy", "adaptive");
    if (app->Initialize() != Ipopt::Solve_Succeeded) {
      stats->termination = "ipopt initialization failed";
      return X;
    }
    const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
    stats->iterations += IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
    stats->termination = st == Ipopt::Solve_Succeeded               ? "converged"
                         : st == Ipopt::Solved_To_Acceptable_Level  ? "acceptable"
                         : st == Ipopt::Infeasible_Problem_Detected ? "local infeasibility"
                         : st == Ipopt::Maximum_Iterations_Exceeded
                             ? "iteration_limit"
                             : "ipopt status " + std::to_string(static_cast<int>(st));
    X = nlp->solution();
    const bool new_pairs = AddNewPairs(model, &X, pairs, 0.02);
    if (!new_pairs) break;
  }
  return X;
}

}  // namespace spatialcot::solvers::internal
