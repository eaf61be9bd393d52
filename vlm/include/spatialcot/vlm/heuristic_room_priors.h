// Room-type priors for object search: how often each object type occurs in each room type,
// learned from ProcTHOR houses (one house JSON per line, .jsonl or .jsonl.gz, read by `sim` and
// converted to the House below by `spatialcot learn-priors`: vlm reads no house file). The
// heuristic reasoner uses them to guess where an unseen object is ("an alarm clock is usually in
// a bedroom"). The committed table is vlm/data/room_priors.json, embedded in the library;
// regenerate it with `spatialcot learn-priors --houses <train.jsonl.gz> --assets
// <asset-database.json> --out vlm/data/room_priors.json --out-cc
// vlm/src/heuristic_room_priors_data.cc` (docs/vlm-heuristic.md).
//
// Model: for an object type o and a room type r, with n_r rooms of type r in the training houses
// of which k_or contain at least one object of type o (children of other objects count, e.g. an
// apple in a fridge), P(o occurs in a room of type r) = (k_or + alpha) / (n_r + 2 alpha)
// (Laplace smoothing of a Bernoulli rate, alpha = 1 by default). Unknown object types get
// alpha / (n_r + 2 alpha). Names are matched ignoring case, spaces and underscores
// ("alarm clock" = "AlarmClock", "living room" = "LivingRoom").
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "spatialcot/core/geometry.h"
#include "spatialcot/core/io.h"
#include "spatialcot/core/status.h"

namespace spatialcot::vlm {

/// One room of a house: its type and floor outline on (x, z), metres.
struct HouseRoom {
  std::string room_type;
  Polygon2 floor_xz;
};

/// One object of a house (children flattened): its type and position on (x, z). Types are
/// ProcTHOR's object types ("AlarmClock"); an Objaverse type ("ObjaBathtub") should be given
/// as the plain type.
struct HouseObject {
  std::string object_type;
  Vector2 p_xz = Vector2::Zero();
};

struct House {
  std::vector<HouseRoom> rooms;
  std::vector<HouseObject> objects;
  /// Index into `rooms` of the room containing each object (point in polygon), -1 when none.
  std::vector<int> RoomOfObjects() const;
};

/// Object-type occurrence counts per room type, and the smoothed probabilities.
class RoomPriors {
 public:
  RoomPriors() = default;

  /// Counts over houses. Throws std::invalid_argument for alpha <= 0.
  static RoomPriors Learn(const std::vector<House>& houses, double alpha = 1.0);
  /// From the JSON written by ToJson (kInvalidArgument naming the field).
  static Result<RoomPriors> FromJson(const Json& json);
  /// From a file holding that JSON.
  static Result<RoomPriors> Load(const std::filesystem::path& path);
  /// The table committed in vlm/data/room_priors.json (compiled in).
  static const RoomPriors& Embedded();

  /// {"format": "spatialcot-room-priors", "version": 1, "alpha", "houses", "room_types":
  /// {type: rooms}, "objects": {type: {room type: rooms containing it}}}.
  Json ToJson() const;

  /// P(object type occurs in a room of this type), Laplace-smoothed. A room type never seen in
  /// training gives 0.5 (no information); matching ignores case, spaces and underscores.
  double Probability(const std::string& object_type, const std::string& room_type) const;
  /// All known room types, the most likely first (ties by name).
  std::vector<std::pair<std::string, double>> RankRooms(const std::string& object_type) const;
  /// Whether the object type was seen in training.
  bool HasObjectType(const std::string& object_type) const;
  /// Known room types (training names, e.g. "LivingRoom").
  std::vector<std::string> RoomTypes() const;
  int houses() const { return houses_; }
  double alpha() const { return alpha_; }
  /// Number of object types.
  size_t size() const { return counts_.size(); }

 private:
  double alpha_ = 1.0;
  int houses_ = 0;
  // Keys are canonical (lower case, no spaces or underscores); names_ keeps the training names.
  std::map<std::string, int> rooms_;
  std::map<std::string, std::map<std::string, int>> counts_;
  std::map<std::string, std::string> names_;
};

/// A held-out check of priors: over every (house, object type) of houses with at least two room
/// types and the type known to the priors, how often the house's top-ranked room type holds an
/// object of that type, against picking one of the house's room types at random.
struct PriorsValidation {
  int queries = 0;
  double hit_rate = 0.0;
  double chance_rate = 0.0;
  /// {"queries", "hit_rate", "chance_rate"}.
  Json ToJson() const;
};
PriorsValidation ValidateRoomPriors(const RoomPriors& priors, const std::vector<House>& houses);

/// Canonical key: lower case without spaces, underscores or hyphens.
std::string CanonicalTypeName(const std::string& name);

}  // namespace spatialcot::vlm
