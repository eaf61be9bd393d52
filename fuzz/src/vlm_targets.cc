// Fuzz targets of vlm's parsers: model answers, replay files, room priors.
#include <string>

#include "check.h"
#include "spatialcot/core/io.h"
#include "spatialcot/vlm/heuristic_room_priors.h"
#include "spatialcot/vlm/parse.h"
#include "spatialcot/vlm/replay.h"
#include "targets.h"

namespace spatialcot::fuzz {

namespace {

void CheckOutputInRange(const vlm::ReasonerOutput& out) {
  for (const Vector2& p : out.points) Check(InUnitSquare(p), "answer point outside [0, 1]");
  auto check_move = [](const vlm::ImageMove& m) {
    Check(InUnitSquare(m.start_norm) && InUnitSquare(m.end_norm), "move point outside [0, 1]");
  };
  if (out.move) check_move(*out.move);
  for (const vlm::ImageMove& m : out.layout) check_move(m);
  for (const vlm::IntendedRelation& r : out.relations) {
    Check(InUnitSquare(r.subject_norm) && InUnitSquare(r.reference_norm),
          "relation point outside [0, 1]");
  }
  Check(out.action != vlm::ActionKind::kMove || out.move.has_value(), "kMove without a move");
  Check((out.action == vlm::ActionKind::kAdjustView) == out.adjustment.has_value(),
        "a view adjustment without kAdjustView, or kAdjustView without one");
}

// FormatViewAdjustmentAnswer "round-trips through ParseAnswer with kNavigation" (vlm/parse.h).
void CheckAdjustmentRoundTrip(const vlm::ReasonerOutput& out) {
  if (!out.adjustment) return;
  const std::string text = vlm::FormatViewAdjustmentAnswer("", *out.adjustment, "target");
  vlm::ParseOptions options;
  options.kind = vlm::TaskKind::kNavigation;
  const Result<vlm::ReasonerOutput> again = vlm::ParseAnswer(text, options);
  Check(again.ok() && again->adjustment == out.adjustment,
        "formatted view adjustment does not parse back: " + text);
}

// FormatManipulationAnswer "round-trips through ParseAnswer (to two decimals)" (vlm/parse.h).
void CheckManipulationRoundTrip(const vlm::ReasonerOutput& out) {
  if (out.action != vlm::ActionKind::kMove && out.action != vlm::ActionKind::kDone) return;
  vlm::ReasonerOutput bare = out;
  bare.thought.clear();
  const std::string text = vlm::FormatManipulationAnswer(bare, /*with_rationale=*/false);
  const Result<vlm::ReasonerOutput> again = vlm::ParseAnswer(text);
  Check(again.ok(), "formatted answer does not parse: " + text + " (" +
                        again.status().message() + ")");
  Check(again->action == out.action, "round trip changed the action: " + text);
  if (out.move) {
    Check(again->move.has_value(), "round trip lost the move: " + text);
    Check((again->move->start_norm - out.move->start_norm).cwiseAbs().maxCoeff() <= 0.0051 &&
              (again->move->end_norm - out.move->end_norm).cwiseAbs().maxCoeff() <= 0.0051,
          "round trip moved the move's points: " + text);
  }
}

constexpr vlm::CoordFormat kFormats[] = {vlm::CoordFormat::kNormalized,
                                         vlm::CoordFormat::kQwen1000, vlm::CoordFormat::kPixels,
                                         vlm::CoordFormat::kMolmo, vlm::CoordFormat::kAuto};
constexpr vlm::TaskKind kKinds[] = {vlm::TaskKind::kTabletop, vlm::TaskKind::kNavigation,
                                    vlm::TaskKind::kAlignment};
struct ImageSize {
  int width, height;
};
constexpr ImageSize kImageSizes[] = {{0, 0}, {640, 480}, {1280, 720}, {1, 1}};

}  // namespace

// Byte 0: bits 0-2 the format (mod 5), bits 3-4 the kind (3: any kind), bits 5-6 the image size.
int FuzzVlmAnswer(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  vlm::ParseOptions options;
  options.format = kFormats[(data[0] & 7) % 5];
  const int kind = (data[0] >> 3) & 3;
  const ImageSize image = kImageSizes[(data[0] >> 5) & 3];
  options.image_width_px = image.width;
  options.image_height_px = image.height;
  const std::string text = Text(data + 1, size - 1);
  if (kind == 3) {
    const Result<vlm::KindedOutput> any = vlm::ParseAnswerOfAnyKind(text, options);
    if (any.ok()) {
      Check(any->output.raw_text == text, "raw_text differs from the answer");
      CheckOutputInRange(any->output);
      if (any->kind == vlm::TaskKind::kTabletop) CheckManipulationRoundTrip(any->output);
      CheckAdjustmentRoundTrip(any->output);
      (void)vlm::OutputToJson(any->output);
    }
    return 0;
  }
  options.kind = kKinds[kind];
  const Result<vlm::ReasonerOutput> out = vlm::ParseAnswer(text, options);
  if (out.ok()) {
    Check(out->raw_text == text, "raw_text differs from the answer");
    CheckOutputInRange(*out);
    if (options.kind == vlm::TaskKind::kTabletop) CheckManipulationRoundTrip(*out);
    CheckAdjustmentRoundTrip(*out);
    (void)vlm::OutputToJson(*out);
  }
  return 0;
}

int FuzzReplayFile(const uint8_t* data, size_t size) {
  const std::string path = WriteScratchFile(data, size, ".jsonl");
  vlm::ReplayOptions options;
  const Result<vlm::ReplayParseReport> report = vlm::ParseReplayFile(path, options);
  if (report.ok()) {
    Check(report->parsed + report->recorded_errors + int(report->failures.size()) ==
              report->records,
          "replay report counts do not add up: " + report->BriefReport());
  }
  return 0;
}

int FuzzRoomPriors(const uint8_t* data, size_t size) {
  const Result<Json> json = ParseJson(Text(data, size), "room priors");
  if (!json.ok()) return 0;
  const Result<vlm::RoomPriors> priors = vlm::RoomPriors::FromJson(*json);
  if (priors.ok()) {
    const Result<vlm::RoomPriors> again = vlm::RoomPriors::FromJson(priors->ToJson());
    Check(again.ok(), "room priors do not round-trip: " + again.status().message());
  }
  return 0;
}
}  // namespace spatialcot::fuzz
