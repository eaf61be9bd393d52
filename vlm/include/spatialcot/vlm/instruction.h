// Instruction understanding for tabletop tasks: the heuristic's category vocabulary, the
// instruction families of docs/tasks.md, and a reader of instructions as people write them
// (synonyms, word order, politeness and filler, plurals and number words, adjectives), with
// scene-aware refusals ("I see no teapot; I see: fork, mug, plate"). docs/vlm.md, "Instruction
// understanding", lists what is accepted. Reads only text and category names, never the world.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "spatialcot/core/footprint.h"
#include "spatialcot/core/geometry.h"
#include "spatialcot/core/status.h"
#include "spatialcot/core/tabletop.h"

namespace spatialcot::vlm {

/// The instruction families of docs/tasks.md.
enum class TabletopFamily {
  kDining,
  kTidyDesk,
  kSort,
  kLineUp,
  kStack,
  kUnstack,
  kPutOn,
  kMakeRoom,
  kSingleRelation,
};

/// "dining", "tidy_desk", "sort", "line_up", "stack", "unstack", "put_on", "make_room",
/// "single_relation".
std::string TabletopFamilyName(TabletopFamily family);
/// The inverse of TabletopFamilyName; kInvalidArgument for other names.
Result<TabletopFamily> ParseTabletopFamily(std::string_view name);

/// What an instruction asks for. Category names are singular with spaces ("cutting board").
struct TabletopInstruction {
  TabletopFamily family = TabletopFamily::kDining;
  /// kDining: the number of people, 0 when not said ("for me").
  int people = 0;
  /// kTidyDesk/kStack: the stacked category; kSort: the left category (or empty for groups);
  /// kPutOn/kSingleRelation: the moved object; kMakeRoom: the object to make room for.
  std::string category_a;
  /// kSort: the right category; kPutOn/kSingleRelation: the reference object.
  std::string category_b;
  /// kSort by group: "dining", "desk" or "kitchen" for each side.
  std::string group_left, group_right;
  /// kSingleRelation: kLeftOf, kRightOf, kInFrontOf, kBehind or kNear; kPutOn: kOn.
  Relation relation = Relation::kLeftOf;
  /// Words the text put before category_a / category_b that name nothing the heuristic perceives
  /// ("red" in "the red mug"). They do not change the plan when the scene has one such object;
  /// UnderstandTabletopInstruction refuses when it has several.
  std::vector<std::string> modifiers_a, modifiers_b;
};

/// Reads an instruction from its text alone: the templates of docs/tasks.md word for word and
/// paraphrases of them. Not understood (no family fits, an unknown object, a relation the
/// families cannot express, several tasks at once) is kInvalidArgument whose message starts
/// "instruction not understood:" and says what is wrong.
Result<TabletopInstruction> ParseTabletopInstruction(std::string_view text);

/// Reads an instruction against what the scene shows. `seen_categories` has one entry per
/// object in view (repeats for several objects of a category, "" for an object without a
/// category). Besides ParseTabletopInstruction's refusals: a named object the scene does not
/// show is kFailedPrecondition "I see no teapot; I see: fork, mug, plate" (not checked while
/// unnamed objects are in view, which may be it; make_room's object is meant to be absent; a
/// sort needs one of its two categories in view), and one object named among several of its
/// category is kFailedPrecondition saying so (with the adjective that cannot be resolved).
Result<TabletopInstruction> UnderstandTabletopInstruction(
    std::string_view text, const std::vector<std::string>& seen_categories);

/// The docs/tasks.md template sentence of an instruction ("Put the mug to the left of the
/// plate."); ParseTabletopInstruction reads it back to the same instruction (modifiers aside).
std::string TabletopInstructionText(const TabletopInstruction& instruction);

/// Rewrites an instruction (a template or anything ParseTabletopInstruction reads) into a
/// paraphrase with the same meaning, chosen by `seed` (synonyms, politeness, word order, terse
/// and verbose forms). For evaluating understanding in closed loop.
Result<std::string> ParaphraseInstruction(std::string_view text, uint64_t seed);

/// Commonsense knowledge of a tabletop category: the words, group, shape and stackability of
/// the core vocabulary (core/vocabulary.h), and the reasoner's own size prior.
struct HeuristicCategory {
  std::string name;    // "cutting board"
  std::string plural;  // "cutting boards"
  std::string group;   // "dining", "desk", "kitchen"
  ShapeType shape = ShapeType::kBox;
  /// The reasoner's own rough prior of the longest side of such an object in everyday life,
  /// rounded up to 5 cm (metres), for regions sized for an absent object it cannot see. Not
  /// the world's size table: what a person would guess ("a dinner plate is under 30 cm").
  double longest_side_prior_m = 0.3;
  /// Several of them stack on one another (flat tops: plates, books, boxes, ...).
  bool stackable = false;
};
/// nullptr when unknown; accepts spaces or underscores and the plural.
const HeuristicCategory* FindHeuristicCategory(std::string_view name);
/// The plural of a category ("box" -> "boxes", "knife" -> "knives"): the known category's own,
/// else by the English rules.
std::string CategoryPlural(std::string_view category);
/// Every category the heuristic knows, in a fixed order.
const std::vector<HeuristicCategory>& HeuristicCategories();

}  // namespace spatialcot::vlm
