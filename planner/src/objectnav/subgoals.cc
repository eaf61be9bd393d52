// Choosing the next subgoal: the reasoner's answer (a point in the current image or a view
// adjustment), or a baseline's (a random floor point in view, the nearest frontier, the
// geodesic oracle).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "objectnav/episode.h"
#include "reasoner_call.h"
#include "spatialcot/vlm/prompts.h"

namespace spatialcot::planner::objectnav {
namespace {

std::string Point(const Vector2& p) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

Subgoal PointSubgoal(const std::optional<Vector2>& image_norm, const std::optional<Vector2>& floor_F) {
  Subgoal s;
  s.kind = Subgoal::Kind::kPoint;
  s.image_norm = image_norm;
  s.floor_F = floor_F;
  return s;
}

Subgoal AdjustSubgoal(Subgoal::Kind kind) {
  Subgoal s;
  s.kind = kind;
  return s;
}

}  // namespace

Subgoal NavEpisode::ChooseSubgoal(NavStepRecord& step) {
  switch (options_.policy) {
    case NavPolicy::kReasoner: return AskReasoner(step);
    case NavPolicy::kRandomPoint: {
      step.parsed_action = "random point";
      return RandomPoint();
    }
    case NavPolicy::kNearestFrontier: {
      step.parsed_action = "nearest frontier";
      return NearestFrontier();
    }
    case NavPolicy::kOracle: {
      step.parsed_action = "oracle";
      return OracleSubgoal();
    }
  }
  return {};
}

Subgoal NavEpisode::AskReasoner(NavStepRecord& step) {
  const auto t0 = std::chrono::steady_clock::now();
  const vlm::NavigationView nav = BuildNavigationView();
  const ImageRgb8 image = options_.annotated_image
                              ? sim::AnnotateHouseImage(world_.scene, *observation_)
                              : observation_->rgb;
  const SceneGraph graph = map_.ToSceneGraph();
  vlm::ReasonerInput input;
  input.kind = vlm::TaskKind::kNavigation;
  input.instruction = "Find the " + TargetWords() + ".";
  input.prompt_id = options_.rationale ? vlm::kPromptNavigationCot : vlm::kPromptNavigationDirect;
  input.image = &image;
  input.scene_graph = &graph;
  input.camera = &camera_estimate_;
  input.with_rationale = options_.rationale;
  input.episode_id = episode_.episode_id;
  input.step = step.step;
  input.navigation = &nav;
  const ReasonerTurn turn =
      planner::AskReasoner(*reasoner_, input, {{"target", TargetWords()}}, history_);
  record_.time.reasoning_ms +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ++record_.reasoner_calls;
  step.prompt_id = input.prompt_id;
  step.prompt = turn.prompt;
  if (!turn.output.ok()) {
    // An observer that stopped the episode while the answer was awaited (the studio's cancel)
    // ends it here: no error, no action.
    if (options_.observer != nullptr && options_.observer->Cancelled()) {
      step.parsed_action = "cancelled";
      return Subgoal{};
    }
    ++record_.reasoner_errors;
    step.parsed_action = "error: " + turn.output.status().message();
    return AdjustSubgoal(Subgoal::Kind::kNone);
  }
  const vlm::ReasonerOutput& out = *turn.output;
  step.raw_answer = out.raw_text;
  step.thought = out.thought;
  if (out.action == vlm::ActionKind::kAdjustView && out.adjustment) {
    switch (*out.adjustment) {
      case vlm::ViewAdjustment::kTurnLeft:
        step.parsed_action = "turn left";
        return AdjustSubgoal(Subgoal::Kind::kTurnLeft);
      case vlm::ViewAdjustment::kTurnRight:
        step.parsed_action = "turn right";
        return AdjustSubgoal(Subgoal::Kind::kTurnRight);
      case vlm::ViewAdjustment::kLookAround:
        step.parsed_action = "look around";
        return AdjustSubgoal(Subgoal::Kind::kLookAround);
    }
  }
  if (out.action != vlm::ActionKind::kGoTo || out.points.empty()) {
    ++record_.reasoner_errors;
    step.parsed_action = "error: the answer is neither a go-to point nor a view adjustment";
    return AdjustSubgoal(Subgoal::Kind::kNone);
  }
  step.proposed_norm = out.points.front();
  step.parsed_action = "go to " + Point(out.points.front());
  return PointSubgoal(out.points.front(), BackProject(out.points.front()));
}

Subgoal NavEpisode::RandomPoint() {
  std::vector<std::pair<int, int>> floor_pixels;
  for (int v = 0; v < view_->height; v += 4) {
    for (int u = 0; u < view_->width; u += 4) {
      if (view_->ClassAt(u, v) == scenegraph::PixelClass::kFloor) floor_pixels.emplace_back(u, v);
    }
  }
  if (floor_pixels.empty()) return AdjustSubgoal(Subgoal::Kind::kTurnLeft);
  std::uniform_int_distribution<size_t> pick(0, floor_pixels.size() - 1);
  const auto [u, v] = floor_pixels[pick(rng_)];
  const Vector2 xy = camera_estimate_.PixelToNormalized(Vector2(u + 0.5, v + 0.5));
  return PointSubgoal(xy, BackProject(xy));
}

Subgoal NavEpisode::NearestFrontier() {
  const solvers::OccupancyGrid clear = ClearanceGrid(PlanningGrid(), estimate_.p_F, motion_);
  const solvers::GridDistanceField field(clear, {clear.CellAt(estimate_.p_F)});
  std::optional<Vector2> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const SceneFrontier& f : map_.Frontiers()) {
    const Vector2 p = f.free_point_F.head<2>();
    const solvers::GridCell c = clear.CellAt(p);
    // A frontier within a step of the robot is where it stands: nothing to gain there.
    if (!field.Reachable(c) || field.Distance(c) < 0.5) continue;
    if (field.Distance(c) < best_d) {
      best_d = field.Distance(c);
      best = p;
    }
  }
  if (!best) return AdjustSubgoal(Subgoal::Kind::kLookAround);
  return PointSubgoal(std::nullopt, best);
}

solvers::GridDistanceField DeepGoalField(const sim::HouseMap& map, const std::string& type,
                                         double depth_m) {
  const std::vector<solvers::GridCell> goal = map.GoalCells(type);
  const int W = map.width();
  std::vector<int> index(static_cast<size_t>(W) * map.height(), -1);
  for (size_t k = 0; k < goal.size(); ++k) {
    index[static_cast<size_t>(goal[k].row) * W + goal[k].col] = static_cast<int>(k);
  }
  const double res = map.grid().resolution_m;
  const int r = static_cast<int>(std::ceil(depth_m / res));
  // Each goal cell's depth: its distance to the nearest cell that is not a goal cell, capped
  // at depth_m.
  std::vector<double> depth(goal.size(), depth_m);
  for (size_t k = 0; k < goal.size(); ++k) {
    for (int dr = -r; dr <= r; ++dr) {
      for (int dc = -r; dc <= r; ++dc) {
        const double d = std::hypot(dc, dr) * res;
        if (d >= depth[k]) continue;
        const solvers::GridCell n{goal[k].col + dc, goal[k].row + dr};
        if (!map.grid().InBounds(n) || index[static_cast<size_t>(n.row) * W + n.col] < 0) {
          depth[k] = d;
        }
      }
    }
  }
  // Per connected part of the goal region (one instance's surroundings, mostly), its deepest
  // cells up to depth_m: a part narrower than twice depth_m keeps its middle.
  std::vector<int> part(goal.size(), -1);
  std::vector<double> part_depth;
  for (size_t seed = 0; seed < goal.size(); ++seed) {
    if (part[seed] >= 0) continue;
    const int id = static_cast<int>(part_depth.size());
    part_depth.push_back(0.0);
    std::vector<size_t> stack{seed};
    part[seed] = id;
    while (!stack.empty()) {
      const size_t k = stack.back();
      stack.pop_back();
      part_depth[id] = std::max(part_depth[id], depth[k]);
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const solvers::GridCell n{goal[k].col + dc, goal[k].row + dr};
          if (!map.grid().InBounds(n)) continue;
          const int m = index[static_cast<size_t>(n.row) * W + n.col];
          if (m < 0 || part[m] >= 0) continue;
          part[m] = id;
          stack.push_back(static_cast<size_t>(m));
        }
      }
    }
  }
  std::vector<solvers::GridCell> deep;
  for (size_t k = 0; k < goal.size(); ++k) {
    if (depth[k] >= part_depth[part[k]] - 1e-9) deep.push_back(goal[k]);
  }
  return map.DistanceFrom(deep);
}

Subgoal NavEpisode::OracleSubgoal() {
  // Ground truth: the exact shortest path from the true pose; the subgoal is the point on it
  // oracle_lookahead_m ahead (or the goal).
  const solvers::GridCell at = world_.map.CellAt(agent_.pose().p_F);
  const std::vector<solvers::GridCell> cells = oracle_field_.PathToSource(at);
  if (cells.empty()) return AdjustSubgoal(Subgoal::Kind::kLookAround);
  Vector2 p = world_.map.CellCentre(cells.back());
  double along = 0.0;
  for (size_t i = 1; i < cells.size(); ++i) {
    along += (world_.map.CellCentre(cells[i]) - world_.map.CellCentre(cells[i - 1])).norm();
    if (along >= options_.oracle_lookahead_m) {
      p = world_.map.CellCentre(cells[i]);
      break;
    }
  }
  // The oracle's subgoal is in the true frame; the robot acts in its odometry frame.
  const Vector2 offset = estimate_.p_F - agent_.pose().p_F;
  return PointSubgoal(std::nullopt, p + offset);
}

}  // namespace spatialcot::planner::objectnav
