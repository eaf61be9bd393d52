// Seeded tabletop task generator at the paper's four levels (docs/tasks.md "Levels").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spatialcot/core/status.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::sim {

struct GeneratorOptions {
  /// 1..4 (docs/tasks.md table).
  int level = 1;
  uint64_t seed = 0;
  /// Instruction family (docs/tasks.md); empty = drawn from the families possible at `level`.
  std::string family;
  /// Table size ranges (a rectangle centred at the origin of T).
  double min_table_width_m = 1.2;
  double max_table_width_m = 1.6;
  double min_table_depth_m = 0.8;
  double max_table_depth_m = 1.0;
  /// Largest object count at level 4 (at least 9).
  int max_objects_level4 = 12;
  /// Generation attempts before giving up (kInfeasible).
  int max_attempts = 400;
  /// Throws std::invalid_argument on a bad level, an unknown family or one impossible at level.
  void Validate() const;
};

/// All instruction families, in the order of docs/tasks.md.
const std::vector<std::string>& TaskFamilies();
/// The families the generator can produce at a level (1..4).
std::vector<std::string> FamiliesAtLevel(int level);

/// A task whose initial scene is collision-free, within the table and does not satisfy the goal,
/// with a reference_layout (same objects, same yaws) that passes CheckGoal. Same options => same
/// task. step_limit = 2 * objects + 6. Error kInfeasible when no task was found in max_attempts.
Result<TabletopTask> GenerateTask(const GeneratorOptions& options);

/// Checks the level rules of docs/tasks.md on a task (object count, unique/repeated categories,
/// stacking in the initial scene or the reference layout). OK or kFailedPrecondition naming the
/// rule.
Status CheckLevelRules(const TabletopTask& task);

/// Checks that a scene is a valid, physically plausible state: Validate(), every footprint within
/// the table, no overlap at the same level, supported centres on their supporter, supporters can
/// support, and no two objects at different levels whose height ranges overlap have overlapping
/// footprints (no 3D interpenetration). Generated scenes and reference layouts satisfy it.
Status CheckPhysicalScene(const TabletopScene& scene);

}  // namespace spatialcot::sim
