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
/// pixels (the heuristic). Filled by the navigation planner from the robot's own perception and
/// map (odometry, what it has seen so far); never the house's ground truth or the target's true
/// position. Distances are metres on the floor from the robot; bearings are radians relative to
/// the robot's heading, positive to the left (counter-clockwise seen from above), in [-pi, pi].
/// A negative distance means "not known". Room types use the training names ("Kitchen",
/// "LivingRoom"); "" means unknown.
struct NavigationView {
  /// A region of the image: the room type it belongs to (e.g. "Kitchen", "" when unknown), a
  /// representative image point and whether that point is navigable floor.
  struct Region {
    std::string room_type;
    Vector2 point_norm = Vector2::Zero();
    bool navigable = true;
    /// Floor distance from the robot to the region's point; negative when unknown.
    double distance_m = -1.0;
    /// The robot's map says this place was already visited or explored (no unknown cells left
    /// near it).
    bool explored = false;
  };
  /// A frontier in view (free map cells next to unknown ones, clustered).
  struct Frontier {
    /// An image point on navigable floor next to the frontier.
    Vector2 point_norm = Vector2::Zero();
    /// The room type of the region it is in or leads to; "" unknown.
    std::string room_type;
    /// Length of the frontier (metres).
    double size_m = 0.0;
    double distance_m = -1.0;
    double bearing_rad = 0.0;
  };
  /// A door or opening in view.
  struct Door {
    /// An image point on the navigable floor of the doorway (or just before it).
    Vector2 point_norm = Vector2::Zero();
    /// The room type on the robot's side; "" unknown.
    std::string room_type_here;
    /// The room type beyond the door when the robot has seen it; "" unknown.
    std::string room_type_beyond;
    double distance_m = -1.0;
    double bearing_rad = 0.0;
  };
  /// An object of the map (seen earlier) that is out of view.
  struct RememberedObject {
    std::string type;
    double distance_m = -1.0;
    double bearing_rad = 0.0;
  };
  /// A frontier of the map that is out of view.
  struct RememberedFrontier {
    double bearing_rad = 0.0;
    double distance_m = -1.0;
    std::string room_type;
    /// Length of the frontier (metres); 0 when unknown.
    double size_m = 0.0;
  };
  std::vector<Region> regions;
  /// Objects recognized in the image: type and image point.
  std::vector<std::pair<std::string, Vector2>> visible_objects;
  /// The object to find ("dishwasher").
  std::string target_object;
  std::vector<Frontier> frontiers;
  std::vector<Door> doors;
  std::vector<RememberedObject> remembered_objects;
  std::vector<RememberedFrontier> remembered_frontiers;
  /// Room types the robot has already explored (each once).
  std::vector<std::string> rooms_visited;
  /// The room type the robot stands in; "" unknown.
  std::string current_room_type;
  /// The robot has already looked around (turned a full circle) in the room it stands in (or,
  /// where its map names no room there, near where it stands).
  bool looked_around_here = false;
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
  /// The turn the answer asks for ("... to (x, y) rotated 90 degrees"), degrees counter-clockwise
  /// seen from above; nullopt when it names none (the object keeps its yaw).
  std::optional<double> rotation_deg = std::nullopt;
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
  kMove,        // tabletop: move(start, end)
  kDone,        // tabletop: the layout is reached
  kGoTo,        // navigation: go to a point
  kPoints,      // alignment generation: one or more points
  kAnswer,      // alignment understanding: a word or sentence (yes/no, a category, a relation)
  kAdjustView,  // navigation: turn or look around instead of going to a point
};

/// How a navigation answer adjusts the view instead of giving a subgoal point.
enum class ViewAdjustment {
  kTurnLeft,    // turn in place to the left (counter-clockwise)
  kTurnRight,   // turn in place to the right (clockwise)
  kLookAround,  // turn in place through a full circle to see everything around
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
  /// kAdjustView: how to change the view.
  std::optional<ViewAdjustment> adjustment;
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
