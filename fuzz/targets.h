// The fuzz targets' bodies: one function per parser of outside data, called by the libFuzzer
// executables (fuzz/<target>_fuzzer.cc) and by the corpus replay test (tests/fuzz_replay_test.cc).
//
// Each function feeds `data` to a parser and checks the parser's documented contract on what it
// accepts (values in range, round trips). An expected failure is a Status, never an exception: an
// exception escaping a target is a finding, and so is a broken contract, which aborts with a
// message naming it (so that libFuzzer and the sanitizers report it as a crash).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace spatialcot::fuzz {

using FuzzFunction = int (*)(const uint8_t* data, size_t size);

/// core/coord_text.h: ParsePoint, ParsePointList (byte 0 picks the options).
int FuzzCoordText(const uint8_t* data, size_t size);
/// vlm/parse.h: ParseAnswer with each CoordFormat and TaskKind, or ParseAnswerOfAnyKind (byte 0
/// picks the format, the kind and the image size).
int FuzzVlmAnswer(const uint8_t* data, size_t size);
/// core/tabletop.h TaskFromJson and sim/task_io.h DecodeTask.
int FuzzTaskJson(const uint8_t* data, size_t size);
/// core/tabletop.h SceneFromJson.
int FuzzSceneJson(const uint8_t* data, size_t size);
/// solvers/placement.h PlacementProblemFromJson (what `spatialcot refine` reads).
int FuzzPlacementJson(const uint8_t* data, size_t size);
/// scenegraph/cloud_io.h LoadPointCloud on a .pcd file holding `data`.
int FuzzCloudPcd(const uint8_t* data, size_t size);
/// scenegraph/cloud_io.h LoadPointCloud on a .ply file holding `data`.
int FuzzCloudPly(const uint8_t* data, size_t size);
/// sim/house.h ParseHouse (one ProcTHOR house) with a small fixed asset database.
int FuzzHouseJson(const uint8_t* data, size_t size);
/// sim/house.h AssetDatabase::Parse.
int FuzzAssetDatabase(const uint8_t* data, size_t size);
/// solvers/navigation.h ParseMovingAiMap.
int FuzzMovingAiMap(const uint8_t* data, size_t size);
/// solvers/navigation.h ParseMovingAiScenario.
int FuzzMovingAiScenario(const uint8_t* data, size_t size);
/// vlm/replay.h ParseReplayFile on a .jsonl file holding `data`.
int FuzzReplayFile(const uint8_t* data, size_t size);
/// vlm/heuristic_room_priors.h RoomPriors::FromJson.
int FuzzRoomPriors(const uint8_t* data, size_t size);
/// The studio's request bodies (apps/studio): byte 0 picks the route (table task, solvers example
/// and refine, house list and episodes, job control), the rest is the body.
int FuzzStudioRequest(const uint8_t* data, size_t size);

struct FuzzTarget {
  /// The target's name: fuzz/corpus/<name>/ holds its seeds, spatialcot_fuzz_<name> runs it.
  std::string name;
  FuzzFunction function;
};
/// Every target above, in that order.
const std::vector<FuzzTarget>& AllFuzzTargets();

}  // namespace spatialcot::fuzz
