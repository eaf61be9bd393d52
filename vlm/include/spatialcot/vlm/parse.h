// Parsing model answers into ReasonerOutput, and formatting answers in the fixed grammar.
//
// Manipulation grammar (what the heuristic backend writes and real VLMs are asked for):
//   Thought: <free text, may span lines>
//   Action: move (0.31, 0.62) to (0.55, 0.40)        (or "Action: done")
//   Plan: move (0.31, 0.62) to (0.55, 0.40); move (0.20, 0.30) to (0.25, 0.70)     (optional)
//   Relations: (0.55, 0.40) left_of (0.60, 0.45); (0.70, 0.52) near (0.50, 0.55)  (optional)
// Objects may be named before their points ("move the fork from (0.31, 0.62) to ...", "the fork
// (0.55, 0.40) left_of the plate (0.60, 0.45)"): ImageMove::label, IntendedRelation labels.
// Without rationale only the Action line (the "Action:" label itself may be omitted).
// Navigation: "Thought: ... Action: I should go to (x, y) to find the dishwasher." or the bare
// sentence; or, instead of a point, a view adjustment (the project's grammar, docs/vlm.md):
// "Action: I should turn left to find the dishwasher." ("turn right", "look around"; also bare
// "turn left", "turn to the left"). Alignment: "yes"/"no", a category, a relation sentence,
// "Detected couch(s): [...]", or a point.
//
// Coordinates are returned normalized ([0, 1], origin top-left, x right, y down) whatever the
// model's format. See docs/vlm.md for the auto-detection rules and every accepted variant.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "spatialcot/core/io.h"
#include "spatialcot/core/status.h"
#include "spatialcot/vlm/reasoner.h"

namespace spatialcot::vlm {

/// How a model writes coordinates.
enum class CoordFormat {
  kNormalized,  // (0.31, 0.62): [0, 1], core coord_text rules
  kQwen1000,    // (310, 620): integers in [0, 1000] (Qwen2-VL, Qwen3-VL)
  kPixels,      // (198, 397): pixels of the input image (Qwen2.5-VL); needs the image size
  kMolmo,       // <point x="31.0" y="62.0" alt="...">: percentages in [0, 100]
  kAuto,        // detected per answer (docs/vlm.md); ambiguous answers are an error
};

/// "normalized", "qwen1000", "pixels", "molmo", "auto".
std::string CoordFormatName(CoordFormat format);
/// Inverse of CoordFormatName; kInvalidArgument naming the known formats.
Result<CoordFormat> ParseCoordFormat(std::string_view name);

struct ParseOptions {
  CoordFormat format = CoordFormat::kNormalized;
  /// The size of the image the model saw (kPixels; kAuto uses it to recognize pixels).
  int image_width_px = 0, image_height_px = 0;
  /// Which grammar to expect for the action.
  TaskKind kind = TaskKind::kTabletop;
};

/// Parses a model answer. Never guesses: out-of-range or non-finite values, a missing action,
/// two conflicting actions, a move with one point, an ambiguous format are errors
/// (kInvalidArgument for syntax, kOutOfRange for values) whose message says what was expected.
/// `raw_text` of the result is `text` unchanged.
Result<ReasonerOutput> ParseAnswer(const std::string& text, const ParseOptions& options = {});

/// An answer parsed in the grammar it fits, when the task kind is not known: a move or done
/// (tabletop), else a go-to or a view adjustment (navigation), else an alignment answer (yes/no,
/// a category, points), tried in that order with `options` otherwise as given.
struct KindedOutput {
  TaskKind kind = TaskKind::kTabletop;
  ReasonerOutput output;
};
/// ParseAnswer under each kind in turn; the first that parses wins. When none does, the error
/// (kInvalidArgument, or kOutOfRange when every kind failed on values) gives each kind's reason.
Result<KindedOutput> ParseAnswerOfAnyKind(const std::string& text, ParseOptions options = {});

/// "tabletop", "navigation", "alignment".
std::string TaskKindName(TaskKind kind);

/// "move", "done", "goto", "points", "answer", "adjust_view".
std::string ActionKindName(ActionKind kind);

/// "turn_left", "turn_right", "look_around" (the CLI's JSON "adjustment").
std::string ViewAdjustmentName(ViewAdjustment adjustment);
/// "turn left", "turn right", "look around" (the answer grammar's words).
std::string ViewAdjustmentWords(ViewAdjustment adjustment);

/// The CLI's JSON of a parsed answer: {"thought", "action", "points": [[x, y], ...]} plus
/// "move": [[x, y], [x, y]], "plan": [[[x, y], [x, y]], ...], "relations": [{"relation",
/// "subject", "reference"}, ...], "answer" and "adjustment" ("turn_left", "turn_right",
/// "look_around") when present. Points normalized.
Json OutputToJson(const ReasonerOutput& output);

/// "move (0.31, 0.62) to (0.55, 0.40)". Throws std::invalid_argument for coordinates outside
/// [0, 1] or not finite.
std::string FormatMoveAction(const ImageMove& move);
/// "(0.55, 0.40) left_of (0.60, 0.45)".
std::string FormatIntendedRelation(const IntendedRelation& relation);
/// The manipulation grammar above for a kMove or kDone output: the Thought line when
/// `with_rationale` and the thought is not empty, the Action line, then the Plan line when
/// `output.layout` is not empty and the Relations line when `output.relations` is not empty.
/// Round-trips through ParseAnswer (to two decimals). Throws std::invalid_argument for another
/// action kind or a kMove without a move.
std::string FormatManipulationAnswer(const ReasonerOutput& output, bool with_rationale);
/// "Thought: <thought>\nAction: I should go to (x, y) to find the <target>." (the Thought line
/// only when `thought` is not empty). Throws std::invalid_argument for a point outside [0, 1].
std::string FormatNavigationAnswer(const std::string& thought, const Vector2& point_norm,
                                   const std::string& target);

/// "Thought: <thought>\nAction: I should turn left to find the <target>." ("turn right", "look
/// around"; the Thought line only when `thought` is not empty). Round-trips through ParseAnswer
/// with kNavigation.
std::string FormatViewAdjustmentAnswer(const std::string& thought, ViewAdjustment adjustment,
                                       const std::string& target);

}  // namespace spatialcot::vlm
