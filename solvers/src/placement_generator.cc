// Seeded placement problems with a known feasible layout (objects in the cells of a jittered
// grid, sized to a target coverage) or made infeasible by construction.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "spatialcot/solvers/placement.h"

namespace spatialcot::solvers {
namespace {

std::pair<double, double> ExtentOf(const Footprint& f, const Pose2& p, int k) {
  if (f.shape == ShapeType::kCylinder) return {p.p()[k] - f.radius_m(), p.p()[k] + f.radius_m()};
  double lo = 1e300, hi = -1e300;
  for (const auto& c : RectangleCorners(p, f.size_m)) {
    lo = std::min(lo, c[k]);
    hi = std::max(hi, c[k]);
  }
  return {lo, hi};
}

}  // namespace

void PlacementGeneratorOptions::Validate() const {
  if (num_objects < 1)
    throw std::invalid_argument("PlacementGeneratorOptions: num_objects must be >= 1");
  if (!(coverage > 0.0 && coverage < 0.7)) {
    throw std::invalid_argument("PlacementGeneratorOptions: coverage must be in (0, 0.7)");
  }
  if (!(candidate_offset_min_m >= 0.0) || candidate_offset_max_m < candidate_offset_min_m) {
    throw std::invalid_argument("PlacementGeneratorOptions: need 0 <= offset min <= offset max");
  }
  if (!(fixed_fraction >= 0.0 && fixed_fraction < 1.0)) {
    throw std::invalid_argument("PlacementGeneratorOptions: fixed_fraction must be in [0, 1)");
  }
  if (num_relations < 0)
    throw std::invalid_argument("PlacementGeneratorOptions: num_relations must be >= 0");
  if (!(infeasible_probability >= 0.0 && infeasible_probability <= 1.0)) {
    throw std::invalid_argument(
        "PlacementGeneratorOptions: infeasible_probability must be in [0, 1]");
  }
  if (!(clearance_m >= 0.0))
    throw std::invalid_argument("PlacementGeneratorOptions: clearance_m must be >= 0");
}

GeneratedPlacementProblem GeneratePlacementProblem(const PlacementGeneratorOptions& opt,
                                                   RandomGenerator& rng) {
  opt.Validate();
  GeneratedPlacementProblem out;
  PlacementProblem& pb = out.problem;
  const int n = opt.num_objects;
  const double W = rng.Uniform(1.0, 1.6), D = rng.Uniform(0.6, 1.0);
  pb.region = {{-W / 2, -D / 2}, {W / 2, -D / 2}, {W / 2, D / 2}, {-W / 2, D / 2}};
  pb.clearance_m = opt.clearance_m;
  int rows = std::max(1, static_cast<int>(std::lround(std::sqrt(n * D / W))));
  const int cols = (n + rows - 1) / rows;
  rows = (n + cols - 1) / cols;
  std::vector<int> cells(rows * cols);
  for (size_t i = 0; i < cells.size(); ++i) cells[i] = static_cast<int>(i);
  rng.Shuffle(cells);
  const double cw = W / cols, ch = D / rows;
  const double pad = 0.5 * opt.clearance_m + 1e-3;
  const double aw = cw - 2 * pad, ah = ch - 2 * pad;
  std::vector<double> factor(n);
  double fsum = 0.0;
  for (double& f : factor) fsum += (f = rng.Uniform(0.6, 1.4));
  const double area_total = opt.coverage * W * D;
  for (int i = 0; i < n; ++i) {
    const double a = area_total / n * factor[i] * n / fsum;
    PlacementObject o;
    o.id = "obj_" + std::to_string(i);
    Pose2 pose;
    const double dmax = std::min(aw, ah);
    if (rng.Bernoulli(0.4) && std::sqrt(4 * a / M_PI) <= dmax) {
      o.footprint = Footprint::Disc(std::sqrt(4 * a / M_PI));
    } else {
      const double rho = rng.Uniform(0.5, 2.0);
      double sx = std::sqrt(a * rho), sy = a / sx;
      double yaw = rng.Bernoulli(0.5) ? 0.0 : M_PI / 2;
      if (rng.Bernoulli(0.25)) yaw = rng.Uniform(-M_PI, M_PI);
      pose.yaw_rad = yaw;
      // Fit the rotated box's bounding box into the cell.
      const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
      const double bx = c * sx + s * sy, by = s * sx + c * sy;
      const double scale = std::min({1.0, aw / bx, ah / by});
      o.footprint = Footprint::Box(sx * scale, sy * scale);
    }
    const int cell = cells[i];
    const double x0 = -W / 2 + (cell % cols) * cw, y0 = -D / 2 + (cell / cols) * ch;
    const auto [ex0, ex1] = ExtentOf(o.footprint, Pose2{0, 0, pose.yaw_rad}, 0);
    const auto [ey0, ey1] = ExtentOf(o.footprint, Pose2{0, 0, pose.yaw_rad}, 1);
    pose.x = rng.Uniform(x0 + pad - ex0, std::max(x0 + pad - ex0, x0 + cw - pad - ex1) + 1e-12);
    pose.y = rng.Uniform(y0 + pad - ey0, std::max(y0 + pad - ey0, y0 + ch - pad - ey1) + 1e-12);
    o.movable = !rng.Bernoulli(opt.fixed_fraction);
    o.current_pose = o.candidate_pose = pose;
    if (o.movable) {
      const double r = rng.Uniform(opt.candidate_offset_min_m, opt.candidate_offset_max_m + 1e-12);
      const double t = rng.Uniform(-M_PI, M_PI);
      o.candidate_pose.x += r * std::cos(t);
      o.candidate_pose.y += r * std::sin(t);
      o.current_pose.x += rng.Uniform(-0.1, 0.1);
      o.current_pose.y += rng.Uniform(-0.1, 0.1);
    }
    out.ground_truth.push_back(pose);
    pb.objects.push_back(o);
  }
  std::vector<int> movable;
  for (int i = 0; i < n; ++i) {
    if (pb.objects[i].movable) movable.push_back(i);
  }
  if (movable.empty()) {
    pb.objects[0].movable = true;
    movable.push_back(0);
  }
  // Relations that hold in the ground truth.
  for (int r = 0; r < opt.num_relations && n >= 2; ++r) {
    const int a = movable[rng.UniformInt(0, static_cast<int64_t>(movable.size()) - 1)];
    int b = static_cast<int>(rng.UniformInt(0, n - 1));
    if (b == a) b = (a + 1) % n;
    const auto& oa = pb.objects[a];
    const auto& ob = pb.objects[b];
    const Pose2& pa = out.ground_truth[a];
    const Pose2& pbp = out.ground_truth[b];
    Predicate p;
    p.subjects = {oa.id};
    p.reference = ob.id;
    p.margin_m = 0.01;
    std::vector<Relation> holding;
    if (ExtentOf(oa.footprint, pa, 0).second + 0.01 <= ExtentOf(ob.footprint, pbp, 0).first)
      holding.push_back(Relation::kLeftOf);
    if (ExtentOf(ob.footprint, pbp, 0).second + 0.01 <= ExtentOf(oa.footprint, pa, 0).first)
      holding.push_back(Relation::kRightOf);
    if (ExtentOf(oa.footprint, pa, 1).second + 0.01 <= ExtentOf(ob.footprint, pbp, 1).first)
      holding.push_back(Relation::kInFrontOf);
    if (ExtentOf(ob.footprint, pbp, 1).second + 0.01 <= ExtentOf(oa.footprint, pa, 1).first)
      holding.push_back(Relation::kBehind);
    holding.push_back(Relation::kNear);
    p.relation = holding[rng.UniformInt(0, static_cast<int64_t>(holding.size()) - 1)];
    if (p.relation == Relation::kNear) {
      p.margin_m = 0.0;
      p.max_m = (pa.p() - pbp.p()).norm() + rng.Uniform(0.02, 0.1);
    }
    pb.constraints.push_back(p);
  }
  if (!rng.Bernoulli(opt.infeasible_probability)) return out;

  out.feasible = false;
  out.ground_truth.clear();
  const char* kinds[] = {"area", "contradiction", "too_large", "near", "wide"};
  out.infeasible_kind = kinds[rng.UniformInt(0, 4)];
  const int a = movable[rng.UniformInt(0, static_cast<int64_t>(movable.size()) - 1)];
  const int b = (a + 1) % n;
  if (out.infeasible_kind == "area") {
    double area = 0.0;
    for (const auto& o : pb.objects) area += o.footprint.Area();
    const double s = std::sqrt(1.1 * W * D / area);
    for (auto& o : pb.objects) o.footprint.size_m *= s;
  } else if (out.infeasible_kind == "contradiction" && n >= 2) {
    Predicate p1;
    p1.relation = Relation::kLeftOf;
    p1.subjects = {pb.objects[a].id};
    p1.reference = pb.objects[b].id;
    p1.margin_m = 0.01;
    Predicate p2 = p1;
    p2.subjects = {pb.objects[b].id};
    p2.reference = pb.objects[a].id;
    pb.constraints.push_back(p1);
    pb.constraints.push_back(p2);
  } else if (out.infeasible_kind == "near" && n >= 2) {
    Predicate p;
    p.relation = Relation::kNear;
    p.subjects = {pb.objects[a].id};
    p.reference = pb.objects[b].id;
    auto inner = [](const Footprint& f) {
      return f.shape == ShapeType::kCylinder ? f.radius_m() : 0.5 * f.size_m.minCoeff();
    };
    p.max_m = 0.8 * (inner(pb.objects[a].footprint) + inner(pb.objects[b].footprint));
    pb.constraints.push_back(p);
  } else if (out.infeasible_kind == "wide" && movable.size() >= 3) {
    // Three boxes wider than half the region cannot stand side by side, and their depths add up
    // to more than the region depth.
    for (int k = 0; k < 3; ++k) {
      auto& o = pb.objects[movable[k]];
      o.footprint = Footprint::Box(0.55 * W, 0.35 * D);
      o.candidate_pose.yaw_rad = 0.0;
      o.current_pose.yaw_rad = 0.0;
    }
    // Other objects shrink so that the area check alone does not decide.
    for (int k = 0; k < n; ++k) {
      if (std::find(movable.begin(), movable.begin() + 3, k) == movable.begin() + 3) {
        pb.objects[k].footprint.size_m *= 0.3;
      }
    }
  } else {
    out.infeasible_kind = "too_large";
    pb.objects[a].footprint = Footprint::Box(1.05 * W, 0.2 * D);
    pb.objects[a].candidate_pose.yaw_rad = 0.0;
  }
  return out;
}

std::string RotationProblemKindName(RotationProblemKind kind) {
  switch (kind) {
    case RotationProblemKind::kTurned:
      return "turned";
    case RotationProblemKind::kShelf:
      return "shelf";
    case RotationProblemKind::kDiagonal:
      return "diagonal";
  }
  return "?";
}

namespace {

Polygon2 CentredRectangle(double w, double d) {
  return {{-w / 2, -d / 2}, {w / 2, -d / 2}, {w / 2, d / 2}, {-w / 2, d / 2}};
}

// A candidate a few centimetres off the ground truth, at the given yaw.
Pose2 OffsetCandidate(const Pose2& truth, double yaw, double max_offset_m, RandomGenerator& rng) {
  const double r = rng.Uniform(0.0, max_offset_m), t = rng.Uniform(-M_PI, M_PI);
  return {truth.x + r * std::cos(t), truth.y + r * std::sin(t), yaw};
}

// Elongated cells (about 2:1) of a table, one object each; 1-2 movable boxes proposed a quarter
// turn off their ground-truth yaw, 40 % of the rest fixed.
void MakeTurned(int n, RandomGenerator& rng, GeneratedPlacementProblem* out) {
  PlacementProblem& pb = out->problem;
  const double W = rng.Uniform(1.0, 1.6), D = rng.Uniform(0.6, 1.0);
  pb.region = CentredRectangle(W, D);
  const int rows = std::max(1, static_cast<int>(std::lround(std::sqrt(2.0 * D * n / W))));
  const int cols = (n + rows - 1) / rows;
  const double cw = W / cols, ch = D / rows, pad = 0.5 * pb.clearance_m + 1e-3;
  std::vector<int> cells(rows * cols);
  for (size_t i = 0; i < cells.size(); ++i) cells[i] = static_cast<int>(i);
  rng.Shuffle(cells);
  const int turned = n >= 10 ? 2 : 1;
  for (int i = 0; i < n; ++i) {
    PlacementObject o;
    o.id = "obj_" + std::to_string(i);
    const bool disc = i >= turned && rng.Bernoulli(0.2);
    const double len = rng.Uniform(0.9, 0.97) * (cw - 2 * pad);
    const double wid = rng.Uniform(0.7, 0.95) * (ch - 2 * pad);
    o.footprint = disc ? Footprint::Disc(std::min(len, wid)) : Footprint::Box(len, wid);
    const Vector2 ext = disc ? Vector2::Constant(std::min(len, wid)) : Vector2(len, wid);
    const int cell = cells[i];
    const double x0 = -W / 2 + (cell % cols) * cw, y0 = -D / 2 + (cell / cols) * ch;
    Pose2 truth;
    truth.x = rng.Uniform(x0 + pad + ext.x() / 2, x0 + cw - pad - ext.x() / 2 + 1e-12);
    truth.y = rng.Uniform(y0 + pad + ext.y() / 2, y0 + ch - pad - ext.y() / 2 + 1e-12);
    o.movable = i < turned || !rng.Bernoulli(0.4);
    const double yaw = i < turned ? M_PI / 2 + rng.Uniform(-0.1, 0.1) : 0.0;
    o.current_pose = truth;
    o.candidate_pose = o.movable ? OffsetCandidate(truth, yaw, 0.02, rng) : truth;
    out->ground_truth.push_back(truth);
    pb.objects.push_back(o);
  }
}

// A narrow shelf: its long object proposed across it (it only fits along), small ones beside.
void MakeShelf(int n, RandomGenerator& rng, GeneratedPlacementProblem* out) {
  PlacementProblem& pb = out->problem;
  const double W = rng.Uniform(0.6, 1.0), D = rng.Uniform(0.15, 0.3);
  pb.region = CentredRectangle(W, D);
  const double gap = pb.clearance_m + 2e-3;
  std::vector<double> lengths;
  std::vector<Footprint> fps;
  const double L = rng.Uniform(1.3 * D, std::max(1.3 * D, 0.5 * W));
  fps.push_back(Footprint::Box(L, rng.Uniform(0.3, 0.7) * D));
  lengths.push_back(L);
  double total = L + gap;
  for (int i = 1; i < n; ++i) {
    const double s = rng.Uniform(0.4, 0.8) * D;
    if (total + s + gap > 0.95 * W) break;
    fps.push_back(rng.Bernoulli(0.5) ? Footprint::Disc(s) : Footprint::Box(s, s));
    lengths.push_back(s);
    total += s + gap;
  }
  // Left to right in a shuffled order with the slack spread at random between them.
  std::vector<int> order(fps.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  rng.Shuffle(order);
  double slack = W - total, x = -W / 2;
  std::vector<Pose2> truth(fps.size());
  for (int k : order) {
    const double take = rng.Uniform(0.0, slack / 2);
    slack -= take;
    x += take + gap / 2;
    const double half_d =
        0.5 * (fps[k].shape == ShapeType::kCylinder ? fps[k].size_m.x() : fps[k].size_m.y());
    truth[k] = {x + lengths[k] / 2, rng.Uniform(-D / 2 + half_d, D / 2 - half_d + 1e-12), 0.0};
    x += lengths[k] + gap / 2;
  }
  for (size_t k = 0; k < fps.size(); ++k) {
    PlacementObject o;
    o.id = k == 0 ? "long_0" : "obj_" + std::to_string(k);
    o.footprint = fps[k];
    o.current_pose = truth[k];
    const double yaw = k == 0 ? M_PI / 2 + rng.Uniform(-0.15, 0.15) : 0.0;
    o.candidate_pose = OffsetCandidate(truth[k], yaw, 0.02, rng);
    out->ground_truth.push_back(truth[k]);
    pb.objects.push_back(o);
  }
}

// A tray and a long thin object (a knife, a ruler) longer than both sides: it fits diagonally.
void MakeDiagonal(RandomGenerator& rng, GeneratedPlacementProblem* out) {
  PlacementProblem& pb = out->problem;
  const double W = rng.Uniform(0.3, 0.6), D = rng.Uniform(0.6, 0.9) * W;
  pb.region = CentredRectangle(W, D);
  const double S = rng.Uniform(0.015, 0.04);
  const double th = std::atan2(D, W), c = std::cos(th), s = std::sin(th);
  const double l_max = std::min((W - S * s) / c, (D - S * c) / s);
  const double L = rng.Uniform(std::min(1.02 * W, 0.97 * l_max), 0.97 * l_max);
  PlacementObject o;
  o.id = "long_0";
  o.footprint = Footprint::Box(L, S);
  const Pose2 truth{0.0, 0.0, th};
  o.current_pose = {0.0, 0.0, 0.0};
  o.candidate_pose = OffsetCandidate(truth, rng.Uniform(-0.1, 0.1), 0.02, rng);
  out->ground_truth.push_back(truth);
  pb.objects.push_back(o);
}

}  // namespace

GeneratedPlacementProblem GenerateRotationProblem(RotationProblemKind kind, int num_objects,
                                                  RandomGenerator& rng) {
  if (num_objects < 1) {
    throw std::invalid_argument("GenerateRotationProblem: num_objects must be >= 1");
  }
  GeneratedPlacementProblem out;
  out.problem.clearance_m = 0.01;
  switch (kind) {
    case RotationProblemKind::kTurned:
      MakeTurned(num_objects, rng, &out);
      break;
    case RotationProblemKind::kShelf:
      MakeShelf(num_objects, rng, &out);
      break;
    case RotationProblemKind::kDiagonal:
      MakeDiagonal(rng, &out);
      break;
  }
  return out;
}

}  // namespace spatialcot::solvers
