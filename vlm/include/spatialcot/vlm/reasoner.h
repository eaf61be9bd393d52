// The reasoner interface: what every VLM backend (heuristic, openai, replay, noise wrapper) takes
// and gives. Coordinates are normalized image coordinates of the current observation
// (x right, y down, in [0, 1], origin top-left).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/image.h"
#include "spatialcot/core/scene_graph.h"
#include "spatialcot/core/status.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::vlm {

/// What the model is asked to do.
enum class TaskKind {
  kTabletop,    // rearrangement: next move(s) or done
  kNavigation,  // object-goal navigation: a subgoal point
  kAlignment,   // a stage-1 alignment query (object, affordance, relation, compatibility)
};

/// What a navigation observation shows, for backends that reason from structure rather than
/// pixels (the heuristic). Filled by the navigation planner from its perception; never the
/// target's true position.
struct NavigationView {
  /// A region of the image: the room type it belongs to (e.g. "Kitchen", "" when unknown), a
  /// representative image point and whether that point is navigable floor.
  struct Region {
    std::string room_type;
    Vector2 point_norm = Vector2::Zero();
    bool navigable = true;
  };
  std::vector<Region> regions;
  /// Objects recognized in the image: type and image point.
  std::vector<std::pair<std::string, Vector2>> visible_objects;
  /// The object to find ("dishwasher").
  std::string target_object;
};

/// Everything a backend may see. Pointers are non-owning and may be null where a backend does not
/// need them (an HTTP model needs only the image and the prompt). Never ground truth: no goal
/// predicates, no world object ids, no reference layout.
struct ReasonerInput {
  TaskKind kind = TaskKind::kTabletop;
  std::string instruction;
  /// The fully rendered prompt text (from the prompt catalogue).
  std::string prompt;
  /// The prompt's catalogue id and version, for logs and replay keys.
  std::string prompt_id;
  const ImageRgb8* image = nullptr;
  const SceneGraph* scene_graph = nullptr;
  /// The camera of the observation (maps the scene graph's frame to image coordinates).
  const PinholeCamera* camera = nullptr;
  /// Ask for "Thought: ... Action: ..." (true) or the action alone (false).
  bool with_rationale = true;
  /// Previous steps' raw answers in this episode, oldest first.
  std::vector<std::string> history;
  /// Episode and step, for replay lookups and seeding.
  std::string episode_id;
  int step = 0;
  /// kNavigation: the structured view of the observation (optional; non-owning).
  const NavigationView* navigation = nullptr;
};

/// A move in image coordinates: pick the top object at `start`, place it at `end`.
struct ImageMove {
  Vector2 start_norm = Vector2::Zero();
  Vector2 end_norm = Vector2::Zero();
  /// What the answer calls the moved object ("fork", "cutting board"), lower case; empty when it
  /// names none. The planner grounds the start with it (the nearest object of that category).
  std::string label = {};
};

/// A layout relation the model intends, naming objects by the image coordinate of where they are
/// now (as a VLM refers to objects). The planner resolves them to scene-graph objects.
struct IntendedRelation {
  Relation relation = Relation::kLeftOf;
  Vector2 subject_norm = Vector2::Zero();
  Vector2 reference_norm = Vector2::Zero();
  /// What the answer calls the two objects, lower case; empty when unnamed.
  std::string subject_label = {}, reference_label = {};
  double margin_m = 0.0;
  /// For kNear.
  double max_m = 0.0;
};

enum class ActionKind {
  kMove,    // tabletop: move(start, end)
  kDone,    // tabletop: the layout is reached
  kGoTo,    // navigation: go to a point
  kPoints,  // alignment generation: one or more points
  kAnswer,  // alignment understanding: a word or sentence (yes/no, a category, a relation)
};

/// A parsed model answer.
struct ReasonerOutput {
  std::string raw_text;
  std::string thought;  // empty when the model gave no rationale
  ActionKind action = ActionKind::kDone;
  /// kMove: the next move.
  std::optional<ImageMove> move;
  /// Optionally, the whole intended layout: every move the model plans from now (the first equals
  /// `move`). Empty when the model only gave the next move.
  std::vector<ImageMove> layout;
  /// The relations the model intends to hold at the end (stated, or implied by its layout).
  std::vector<IntendedRelation> relations;
  /// kGoTo / kPoints.
  std::vector<Vector2> points;
  /// kAnswer.
  std::string answer;
};

/// A VLM backend. Propose returns an error Status for expected failures (timeout, refused
/// connection, unparsable answer, no replay record) with a message the user can act on.
class Reasoner {
 public:
  virtual ~Reasoner() = default;
  virtual Result<ReasonerOutput> Propose(const ReasonerInput& input) = 0;
  /// "heuristic", "openai:<model>", "replay:<file>", "noisy(<inner>)".
  virtual std::string name() const = 0;
};

}  // namespace spatialcot::vlm
