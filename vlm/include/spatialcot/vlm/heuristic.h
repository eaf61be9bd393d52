// The `heuristic` reasoner: the embedded default backend (no network). It reads only what a VLM
// could see or be told — the instruction text, the scene graph (in the table frame) and the
// camera — never goal predicates, reference layouts or world ids, and reasons with commonsense
// priors:
//  - tabletop: place-setting conventions (plate in front of each seat, fork left, knife right,
//    spoon right of the knife, glass or cup behind-right, napkin left of the fork), category and
//    group zones, stacks with the largest at the bottom, rows by size, making room;
//  - navigation: how often each object type occurs in each room type (heuristic_room_priors.h),
//    read against the frontiers, doors and regions in view and what the robot's map remembers
//    (PlanNavigation).
// It answers in the fixed text grammar of parse.h and parses its own answer with ParseAnswer, so
// it goes through the same path as a real model. docs/vlm-heuristic.md describes its rules.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/footprint.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/status.h"
#include "spatialcot/core/tabletop.h"
#include "spatialcot/vlm/instruction.h"
#include "spatialcot/vlm/reasoner.h"

namespace spatialcot::vlm {

class RoomPriors;

/// The navigation scoring (docs/vlm-heuristic.md, "Navigation"). A place in view (frontier, door,
/// region) scores
///   prior(room it leads to) x explored factors x kind factor x distance factor x size factor,
/// with prior = RoomPriors::Probability(target, room type), a room type unknown counting as the
/// mean prior over the room types not yet explored.
struct NavigationHeuristicOptions {
  /// Factor on the prior when the place is in, or leads to, a room type already explored
  /// (NavigationView::rooms_visited): the target was not found there, so it is less likely
  /// there, but rooms of one type may be several. 1 = no penalty.
  double explored_room_factor = 0.2;
  /// Factor on a region the map marks as visited or explored: its surroundings are known.
  double explored_place_factor = 0.3;
  /// Kind factors: a frontier or a door leads to space not seen yet; a region is floor already
  /// in view (seeing it adds little), so it counts for less.
  double frontier_factor = 1.0;
  double door_factor = 1.0;
  double region_factor = 0.5;
  /// Nearer is preferred: factor 1 / (1 + distance_m / distance_scale_m). An unknown distance
  /// counts as distance_scale_m.
  double distance_scale_m = 4.0;
  /// Larger frontiers are preferred (more unknown space behind them): factor size_m / (size_m +
  /// frontier_size_scale_m). An unknown size (<= 0) counts as frontier_size_scale_m.
  double frontier_size_scale_m = 1.0;
  /// A place in view is promising when its prior after the explored factors is at least this:
  /// below it (an explored room, a room type that rarely holds the target) the heuristic turns
  /// towards the best remembered frontier, or looks around, rather than walk there.
  double min_promising_prior = 0.05;
  /// A frontier's unseen side may be more of the room it is in or another room (a door not yet
  /// seen as one, the rest of an open-plan floor): this share of its prior is an unexplored
  /// room's, the rest its room's. 0 = the room's alone (a bedroom frontier is as unlikely to
  /// lead to the sofa as the bedroom is to hold it).
  double frontier_beyond_share = 0.5;
  /// A remembered frontier out of view is turned to, even when a promising place is in view,
  /// when its score times this beats the best in view (the turn costs actions and shows it
  /// only then).
  double remembered_turn_factor = 0.5;
  /// Look around once in every room (NavigationView::looked_around_here false) before going
  /// on: a full circle shows what one view misses, and turning costs no path length.
  bool look_around_new_rooms = true;
  /// A remembered target or frontier within this bearing of the heading is in front of the robot
  /// but hidden (behind furniture, around a corner): turning would not show it, so it is not
  /// turned to. At least half the 90-degree turn of a turn answer (pi / 4): a place turned to
  /// from a bearing b ends at b - pi / 2, and from b below pi / 4 that would be beyond this on
  /// the other side, turned back to, and so on (0.6 looped so).
  double min_turn_bearing_rad = 0.8;
  /// Throws std::invalid_argument naming the field for a factor outside [0, 1] (kind factors:
  /// (0, 1]), a scale <= 0, a promising prior outside [0, 1] or a turn bearing outside [0, pi].
  void Validate() const;
};

struct HeuristicOptions {
  /// Gap kept between placed footprints (metres) when there is room for it.
  double clearance_m = 0.03;
  /// Gap kept between footprints and the table edge (metres).
  double edge_margin_m = 0.02;
  /// Resolution of the placement search grid (metres).
  double grid_step_m = 0.01;
  /// Write the Plan and Relations lines (every remaining move, intended relations).
  bool emit_plan = true;
  /// Seeds the tie-breaking among equally good placements.
  uint64_t seed = 0;
  /// Room-type priors for navigation; nullptr = RoomPriors::Embedded().
  const RoomPriors* room_priors = nullptr;
  /// How navigation places are scored.
  NavigationHeuristicOptions navigation;
  /// Throws std::invalid_argument for a negative clearance or margin or a step outside
  /// [0.001, 0.1] m, and for invalid navigation options.
  void Validate() const;
};

/// The heuristic reasoner; name() is "heuristic". Handles kTabletop and kNavigation inputs
/// (kNavigation needs ReasonerInput::navigation); other kinds are an error Status.
std::unique_ptr<Reasoner> MakeHeuristicReasoner(const HeuristicOptions& options = {});

/// One planned move, in the support frame S of the scene graph (metres).
struct HeuristicMove {
  int object_id = 0;
  std::string category;
  /// Centre of the object's top face where it is when the move starts.
  Vector3 start_S = Vector3::Zero();
  /// The target footprint centre on the surface it will stand on (z = 0 for the table, the top
  /// of the supporting object otherwise).
  Vector3 end_S = Vector3::Zero();
  Pose2 target_pose_S;
  /// The object it will stand on; nullopt for the table.
  std::optional<int> target_on;
  /// Why, in plain language ("The fork belongs to the left of the plate ...").
  std::string reason;
};

/// A relation the plan intends to hold at the end, between scene-graph object ids.
struct HeuristicRelation {
  Relation relation = Relation::kLeftOf;
  int subject = 0;
  int reference = 0;
  double margin_m = 0.0;
  double max_m = 0.0;
};

/// The heuristic's whole answer in metres, before it is written as text.
struct HeuristicPlan {
  TabletopInstruction instruction;
  /// The scene already satisfies the instruction (by the heuristic's own check).
  bool done = false;
  /// What the instruction asks for, in one sentence.
  std::string intent;
  /// Every move still needed, in execution order.
  std::vector<HeuristicMove> moves;
  std::vector<HeuristicRelation> relations;
  /// Unmet parts of the instruction in the current scene (empty when done).
  std::vector<std::string> unmet;
  /// Parts that are still unmet after all `moves` by the heuristic's own check (empty when the
  /// plan reaches the instruction; otherwise a limit of the heuristic on this scene).
  std::vector<std::string> unmet_after;
};

/// What a navigation place in the heuristic's choice is.
enum class NavigationPlaceKind {
  kVisibleTarget,       // the target in view
  kRememberedTarget,    // the target seen earlier, out of view
  kFrontier,            // NavigationView::frontiers
  kDoor,                // NavigationView::doors
  kRegion,              // NavigationView::regions (navigable ones)
  kRememberedFrontier,  // NavigationView::remembered_frontiers
};

/// One place the heuristic scored.
struct NavigationCandidate {
  NavigationPlaceKind kind = NavigationPlaceKind::kRegion;
  /// Index into the view's vector of that kind.
  int index = 0;
  /// The room type it is in or leads to ("" unknown).
  std::string leads_to;
  /// P(target in a room of that type) (the unknown-room mean when unknown), before factors.
  double prior = 0.0;
  /// The prior after the explored factors (compared with min_promising_prior).
  double effective_prior = 0.0;
  /// The whole score (NavigationHeuristicOptions).
  double score = 0.0;
};

/// The heuristic's navigation decision, before it is written as text.
struct HeuristicNavigationChoice {
  /// kGoTo (goal_norm) or kAdjustView (adjustment).
  ActionKind action = ActionKind::kGoTo;
  Vector2 goal_norm = Vector2::Zero();
  std::optional<ViewAdjustment> adjustment;
  /// What was chosen: the place gone to, or the remembered frontier / target turned to; nullopt
  /// for a look around, or a turn with nothing to turn to.
  std::optional<NavigationCandidate> chosen;
  /// The rationale, from the view's facts.
  std::string thought;
  /// The places in view that were scored, best first.
  std::vector<NavigationCandidate> in_view;
};

/// Chooses where to go (or how to turn) for a navigation view: the visible target; else the
/// remembered target (turn to it); else the best promising frontier, door or navigable region
/// in view; else turn towards the best remembered frontier; else look around (once: when the
/// previous answer in `history` looked around, the best place in view, or a left turn when
/// there is none). Deterministic. Errors: kInvalidArgument for an empty target or a non-finite
/// number in the view (naming it).
Result<HeuristicNavigationChoice> PlanNavigation(const NavigationView& view,
                                                 const HeuristicOptions& options = {},
                                                 const std::vector<std::string>& history = {});

/// Plans the rearrangement for an instruction on a scene graph whose support is the table top.
/// Errors: kInvalidArgument (instruction not understood), kFailedPrecondition (no table outline,
/// named objects missing), kInfeasible (no collision-free layout found). With `camera` (the
/// observation's, in the graph's frame), table spots are chosen where the camera sees the table
/// at their centre when there is such a spot, so that an end point names the table, not an
/// object in front of the spot.
Result<HeuristicPlan> PlanTabletop(std::string_view instruction, const SceneGraph& graph,
                                   const HeuristicOptions& options = {},
                                   const PinholeCamera* camera = nullptr);

/// The heuristic's own check of an instruction on a scene graph: the unmet parts (empty = met).
Result<std::vector<std::string>> CheckTabletop(std::string_view instruction,
                                               const SceneGraph& graph,
                                               const HeuristicOptions& options = {});

/// The scene graph after executing `moves` in order (footprints, bounds, heights and `on`
/// updated; relations cleared). For tests and dry runs.
SceneGraph ApplyHeuristicMoves(const SceneGraph& graph, const std::vector<HeuristicMove>& moves);

}  // namespace spatialcot::vlm
