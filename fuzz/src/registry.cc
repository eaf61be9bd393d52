#include "targets.h"

namespace spatialcot::fuzz {

const std::vector<FuzzTarget>& AllFuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"coord_text", FuzzCoordText},
      {"vlm_answer", FuzzVlmAnswer},
      {"task_json", FuzzTaskJson},
      {"scene_json", FuzzSceneJson},
      {"placement_json", FuzzPlacementJson},
      {"cloud_pcd", FuzzCloudPcd},
      {"cloud_ply", FuzzCloudPly},
      {"house_json", FuzzHouseJson},
      {"asset_database", FuzzAssetDatabase},
      {"movingai_map", FuzzMovingAiMap},
      {"movingai_scenario", FuzzMovingAiScenario},
      {"replay_file", FuzzReplayFile},
      {"room_priors", FuzzRoomPriors},
      {"studio_request", FuzzStudioRequest},
  };
  return targets;
}

}  // namespace spatialcot::fuzz
