// The SpatialCoT loop on the table: observe (render image + cloud) -> scene graph -> reasoner
// proposal (Thought + Action, optionally a whole plan and intended relations) -> refine the target
// layout under non-collision, table bounds and the proposed relations -> sequence -> validate ->
// act, until the reasoner says done or the step limit is reached.
//
// The loop never reads the task's goal predicates or reference layout: only the world's success
// check (sim::TabletopWorld::Done) does.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spatialcot/core/image.h"
#include "spatialcot/core/io.h"
#include "spatialcot/core/tabletop.h"
#include "spatialcot/planner/observer.h"
#include "spatialcot/planner/perception.h"
#include "spatialcot/vlm/reasoner.h"

namespace spatialcot::planner {

struct LoopOptions {
  /// Refine with the geometric layer (ours); off = execute the reasoner's move as given.
  bool refine = true;
  /// Ask for "Thought: ... Action: ..." (on) or the action alone (off).
  bool rationale = true;
  Perception perception = Perception::kLabels;
  /// Clearance kept between footprints by the refiner and sequencer, metres. It absorbs the
  /// perception error of footprints estimated from points.
  double clearance_m = 0.02;
  /// Half-width, metres, allowed to a row the answer states with "aligned" relations (a stated
  /// relation is refined with room to spare, as the heuristic states its margins). 0.005: the
  /// rows the loop was measured with (the solvers read a full spread of 0.01 m before `aligned`
  /// got its one meaning, core/relations.h).
  double aligned_tolerance_m = 0.005;
  /// A multi-move plan stops, and the reasoner is asked again, when a move uncovers a support
  /// whose seen footprint area then differs from the plan's view by more than this fraction
  /// (what stood on it had hidden part of it). 0 = stop after every uncovering move.
  double replan_area_change = 0.08;
  /// Reasoner calls per episode at most = step_limit + this (answers that fail to parse count).
  int extra_reasoner_calls = 4;
  /// Before a move is executed, check its target against the view's raw cloud as well as the
  /// perceived scene: the end point's pixel must show a surface at the planned landing height,
  /// and the target footprint must hold no points standing above what it is put on. Segments
  /// from geometry can miss or cut objects (a thin knife, a plate merged with its neighbour), so
  /// this is on for Perception::kGeometric (VerifyTargets() decides); instance labels give exact
  /// segments. See docs/planner.md.
  enum class TargetCheck { kAuto, kOn, kOff };
  TargetCheck verify_targets_in_cloud = TargetCheck::kAuto;
  bool VerifyTargets() const {
    return verify_targets_in_cloud == TargetCheck::kOn ||
           (verify_targets_in_cloud == TargetCheck::kAuto && perception == Perception::kGeometric);
  }
  /// Keep the per-step images (observation with overlays) in the record.
  bool keep_images = false;
  /// Told each record as it is added, and asked before each reasoning step whether to stop
  /// (non-owning; may be null).
  EpisodeObserver* observer = nullptr;
  void Validate() const;
};

/// One move of a step's refined plan: the perceived object (scene-graph id and category), where
/// it is and where the plan puts it (T, metres), and its footprint there.
struct PlannedMoveRecord {
  std::string object_id;
  std::string category;
  Pose2 from_T;
  Pose2 to_T;
  Polygon2 outline_to_T;
};

/// One step of an episode.
struct StepRecord {
  int step = 0;
  std::string prompt_id;
  std::string prompt;
  std::string raw_answer;
  /// The answer's rationale ("Thought: ..."), empty when it gave none.
  std::string thought;
  /// "move (0.31, 0.62) to (0.55, 0.40)", "done", or "error: ...".
  std::string parsed_action;
  std::optional<vlm::ImageMove> proposed;
  std::optional<vlm::ImageMove> executed;
  /// What the geometric layer did ("refined: ...", "infeasible: ...", "kept").
  std::string refinement;
  /// The refined plan of the answer (on its first record; empty without refinement).
  std::vector<PlannedMoveRecord> plan;
  /// The world's answer ("ok", "collision: ...", "invalid start: ...", "done").
  std::string result;
  /// Observation with overlays (when LoopOptions::keep_images).
  ImageRgb8 overlay;
};

struct EpisodeRecord {
  std::string task_id;
  int level = 0;
  std::string family;
  std::string instruction;
  /// The world's goal predicates hold at the end (whatever ended the episode).
  bool success = false;
  /// The episode ended because the reasoner answered done (not the step or call limit).
  bool said_done = false;
  /// Success as the paper reads it: the goal holds and the reasoner said done.
  bool success_with_done() const { return success && said_done; }
  bool collided = false;
  int steps = 0;
  int moves = 0;
  int invalid_actions = 0;
  int reasoner_errors = 0;
  std::string message;
  /// The world's goal check at the end (which predicates hold).
  std::string goal_summary;
  /// The world's scene at the end (ground truth, for inspection).
  TabletopScene final_scene;
  std::vector<StepRecord> log;
};

Json ToJson(const StepRecord& step);
Json ToJson(const EpisodeRecord& episode, bool with_log = true);
/// Reads back what ToJson(EpisodeRecord) wrote (a record of an `eval tabletop` document): every
/// field but the step images; the log when the record has one. kInvalidArgument naming the
/// missing or mistyped field.
Result<EpisodeRecord> EpisodeRecordFromJson(const Json& json);

/// Runs one episode of `task` with `reasoner` (reasoner errors are logged and counted, never
/// thrown). Throws std::invalid_argument on invalid options.
EpisodeRecord RunTabletopEpisode(const TabletopTask& task, vlm::Reasoner& reasoner,
                                 const LoopOptions& options);

}  // namespace spatialcot::planner
