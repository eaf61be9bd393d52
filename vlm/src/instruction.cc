// Instruction understanding: text -> words (contractions, filler, relation markers, category
// mentions) -> a family and its slots, or a refusal that says what is wrong.
#include "spatialcot/vlm/instruction.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "instruction_words.h"
#include "spatialcot/core/vocabulary.h"
#include "spatialcot/core/words.h"

namespace spatialcot::vlm {

std::string TabletopFamilyName(TabletopFamily family) {
  switch (family) {
    case TabletopFamily::kDining:
      return "dining";
    case TabletopFamily::kTidyDesk:
      return "tidy_desk";
    case TabletopFamily::kSort:
      return "sort";
    case TabletopFamily::kLineUp:
      return "line_up";
    case TabletopFamily::kStack:
      return "stack";
    case TabletopFamily::kUnstack:
      return "unstack";
    case TabletopFamily::kPutOn:
      return "put_on";
    case TabletopFamily::kMakeRoom:
      return "make_room";
    case TabletopFamily::kSingleRelation:
      return "single_relation";
  }
  return "unknown";
}

Result<TabletopFamily> ParseTabletopFamily(std::string_view name) {
  for (TabletopFamily f :
       {TabletopFamily::kDining, TabletopFamily::kTidyDesk, TabletopFamily::kSort,
        TabletopFamily::kLineUp, TabletopFamily::kStack, TabletopFamily::kUnstack,
        TabletopFamily::kPutOn, TabletopFamily::kMakeRoom, TabletopFamily::kSingleRelation}) {
    if (TabletopFamilyName(f) == name) return f;
  }
  return InvalidArgumentError("unknown instruction family '" + std::string(name) +
                              "' (known: dining, tidy_desk, sort, line_up, stack, unstack, "
                              "put_on, make_room, single_relation)");
}

namespace {

Status NotUnderstood(const std::string& why) {
  return InvalidArgumentError("instruction not understood: " + why);
}

// ---------------------------------------------------------------------------------------------
// Text -> padded word string (" put the mug #left_of the plate ").

void ReplaceAll(std::string& padded, const std::string& from, const std::string& to) {
  const std::string f = " " + from + " ";
  const std::string t = to.empty() ? " " : " " + to + " ";
  for (size_t pos = padded.find(f); pos != std::string::npos;
       pos = padded.find(f, pos + t.size() - 1)) {
    padded.replace(pos, f.size(), t);  // the replacement's last space may start the next match
  }
}

bool Has(const std::string& padded, const std::string& phrase) {
  return padded.find(" " + phrase + " ") != std::string::npos;
}

bool HasAny(const std::string& padded, const std::vector<std::string>& phrases) {
  return std::any_of(phrases.begin(), phrases.end(),
                     [&](const std::string& p) { return Has(padded, p); });
}

size_t FirstOf(const std::string& padded, const std::vector<std::string>& phrases) {
  size_t best = std::string::npos;
  for (const auto& p : phrases) best = std::min(best, padded.find(" " + p + " "));
  return best;
}

// Lower case, punctuation as " , ", hyphens as spaces, contractions expanded, filler removed.
std::string Prepare(std::string_view text) {
  std::string n = NormalizeWords(text);
  for (const char* curly : {"\xE2\x80\x99", "\xE2\x80\x98"}) {  // typographic apostrophes
    for (size_t pos = n.find(curly); pos != std::string::npos; pos = n.find(curly, pos)) {
      n.replace(pos, 3, "'");
    }
  }
  std::string s;
  for (char c : n) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x80) {
      s.push_back(' ');  // other non-ASCII bytes name nothing the tables know
    } else if (std::isalnum(u) || c == '\'') {
      s.push_back(c);
    } else if (c == '-' || c == '/' || c == ' ') {
      s.push_back(' ');
    } else {
      s += " , ";
    }
  }
  std::string padded = " " + NormalizeWords(s) + " ";
  for (const auto& r : words::Contractions()) ReplaceAll(padded, r.from, r.to);
  padded.erase(std::remove(padded.begin(), padded.end(), '\''), padded.end());
  for (const auto& r : words::Fillers()) ReplaceAll(padded, r.from, r.to);
  return " " + NormalizeWords(padded) + " ";
}

// ---------------------------------------------------------------------------------------------
// Words -> tokens.

struct Mention {
  std::string category;
  bool plural = false;
  int quantity = 0;  // from a number word, "both" (2) or "all" (-1); 0 when not said
  std::vector<std::string> modifiers;
};

enum class TokenKind { kWord, kUnknown, kMention, kGroup, kMarker, kComma };

/// What a relation or zone phrase of words::Relations() says.
enum class Marker {
  kNone,
  kLeftOf,
  kRightOf,
  kInFrontOf,
  kBehind,
  kNear,
  kOn,
  kBy,  // "by" + an object is kNear; "by size", "by group" are not relations
  kZoneLeft,
  kZoneRight,
  kMiddle,
};

enum class Side { kLeft, kRight };

std::string SideName(Side s) { return s == Side::kLeft ? "left" : "right"; }

Marker MarkerOf(const std::string& text) {
  static const std::map<std::string, Marker> k = {
      {"#left_of", Marker::kLeftOf},
      {"#right_of", Marker::kRightOf},
      {"#in_front_of", Marker::kInFrontOf},
      {"#behind", Marker::kBehind},
      {"#near", Marker::kNear},
      {"#on", Marker::kOn},
      {"#by", Marker::kBy},
      {"#zone_left", Marker::kZoneLeft},
      {"#zone_right", Marker::kZoneRight},
      {"#middle", Marker::kMiddle},
  };
  const auto it = k.find(text);
  if (it == k.end()) throw std::logic_error("instruction_words: unknown marker " + text);
  return it->second;
}

struct Token {
  TokenKind kind = TokenKind::kWord;
  std::string text;  // the word or the group ("dining")
  Marker marker = Marker::kNone;
  Mention mention;
};

struct Words {
  std::string original;  // the text as written, for messages
  std::string padded;    // after filler, before relation markers (for family phrases)
  std::vector<Token> tokens;
  std::vector<std::string> unknown_objects;  // unknown nouns after a determiner
  std::vector<std::string> unknown_groups;   // "toy" in "toy things"
  std::vector<std::string> unknown_words;    // every other unknown word
  std::vector<std::string> unsupported;      // relation words no family expresses
};

std::vector<std::string> Split(const std::string& padded) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < padded.size()) {
    const size_t j = padded.find(' ', i);
    const size_t end = j == std::string::npos ? padded.size() : j;
    if (end > i) out.push_back(padded.substr(i, end - i));
    i = end + 1;
  }
  return out;
}

// The longest category name starting at w[i]; its word count (0 = none).
size_t MatchCategory(const std::vector<std::string>& w, size_t i, words::CategoryWord* out) {
  for (const auto& c : words::CategoryWords()) {
    const std::vector<std::string> cw = Split(c.words);
    if (i + cw.size() > w.size()) continue;
    if (std::equal(cw.begin(), cw.end(), w.begin() + static_cast<long>(i))) {
      *out = c;
      return cw.size();
    }
  }
  return 0;
}

bool IsGroupName(const std::string& w) { return IsCategoryGroup(w); }

bool IsModifierCandidate(const Token& t) {
  static const std::set<std::string> sizes = {"small",   "smaller", "smallest", "big",
                                              "bigger",  "biggest", "large",    "larger",
                                              "largest", "little"};
  return t.kind == TokenKind::kUnknown || (t.kind == TokenKind::kWord && sizes.count(t.text));
}

// Adds a mention, taking the adjectives and the quantity word just before it.
void AddMention(std::vector<Token>& tokens, const words::CategoryWord& c) {
  Token t;
  t.kind = TokenKind::kMention;
  t.mention.category = c.category;
  t.mention.plural = c.plural;
  size_t k = tokens.size();
  while (k > 0 && IsModifierCandidate(tokens[k - 1])) --k;
  for (size_t j = k; j < tokens.size(); ++j) t.mention.modifiers.push_back(tokens[j].text);
  tokens.resize(k);
  if (!tokens.empty() && tokens.back().kind == TokenKind::kWord) {
    const std::string& q = tokens.back().text;
    if (q == "both") t.mention.quantity = 2;
    if (q == "all" || q == "every" || q == "each") t.mention.quantity = -1;
    if (const int n = words::NumberWord(q); n > 0) t.mention.quantity = n;
    if (tokens.size() >= 2 && tokens[tokens.size() - 2].text == "all") t.mention.quantity = -1;
  }
  if (t.mention.quantity >= 2 || t.mention.quantity < 0) t.mention.plural = true;
  tokens.push_back(std::move(t));
}

// Sorts what is left unknown: a noun after a determiner names an object; else a word.
void ClassifyUnknown(Words& out) {
  for (size_t i = 0; i < out.tokens.size(); ++i) {
    if (out.tokens[i].kind != TokenKind::kUnknown) continue;
    size_t k = i;
    while (k > 0 && out.tokens[k - 1].kind == TokenKind::kUnknown) --k;
    const bool after_determiner = k > 0 && out.tokens[k - 1].kind == TokenKind::kWord &&
                                  words::Determiners().count(out.tokens[k - 1].text);
    const bool last = i + 1 == out.tokens.size() || out.tokens[i + 1].kind != TokenKind::kUnknown;
    if (after_determiner && last) {
      out.unknown_objects.push_back(out.tokens[i].text);
    } else {
      out.unknown_words.push_back(out.tokens[i].text);
    }
  }
}

Words Tokenize(std::string_view text) {
  Words out;
  out.original = std::string(text);
  out.padded = Prepare(text);
  std::string marked = out.padded;
  for (const auto& r : words::Relations()) ReplaceAll(marked, r.from, r.to);
  const std::vector<std::string> w = Split(marked);
  for (size_t i = 0; i < w.size(); ++i) {
    Token t;
    t.text = w[i];
    words::CategoryWord c;
    if (w[i] == ",") {
      t.kind = TokenKind::kComma;
    } else if (w[i] == "#unsupported") {
      if (i + 1 < w.size()) out.unsupported.push_back(w[++i]);
      continue;
    } else if (w[i][0] == '#') {
      t.kind = TokenKind::kMarker;
      t.marker = MarkerOf(w[i]);
    } else if (const size_t n = MatchCategory(w, i, &c); n > 0) {
      AddMention(out.tokens, c);
      i += n - 1;
      continue;
    } else if (IsGroupName(w[i])) {
      t.kind = TokenKind::kGroup;
      if (i + 1 < w.size() && words::GroupNouns().count(w[i + 1])) ++i;
    } else if (!words::KnownWords().count(w[i])) {
      if (i + 1 < w.size() && words::GroupNouns().count(w[i + 1]) && w[i + 1] != "objects") {
        out.unknown_groups.push_back(w[i]);
        ++i;
        continue;
      }
      t.kind = TokenKind::kUnknown;
    }
    out.tokens.push_back(std::move(t));
  }
  ClassifyUnknown(out);
  return out;
}

std::vector<const Mention*> Mentions(const Words& w) {
  std::vector<const Mention*> out;
  for (const auto& t : w.tokens)
    if (t.kind == TokenKind::kMention) out.push_back(&t.mention);
  return out;
}

std::string Quoted(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "'" : ", '") + x + "'";
  return s;
}

std::string KnownCategoryList() {
  std::string s;
  for (const auto& c : HeuristicCategories()) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

// ---------------------------------------------------------------------------------------------
// Families.

// "for two people", "for 3", "for one person", "for three guests".
Result<int> People(const Words& w) {
  static const std::set<std::string> nouns = {"people", "persons", "person", "guests"};
  const std::vector<std::string> t = Split(w.padded);
  for (size_t i = 0; i < t.size(); ++i) {
    const bool before_noun = i + 1 < t.size() && nouns.count(t[i + 1]);
    const bool after_for = i > 0 && t[i - 1] == "for";
    const int n = words::NumberWord(t[i]);
    if (n > 0 && (before_noun || after_for)) return n;
    if (before_noun && t[i] != "the" && t[i] != "of") {
      return NotUnderstood("'" + t[i] + "' is not a number of people (one..ten)");
    }
  }
  return 0;
}

Result<TabletopInstruction> ReadDining(const Words& w) {
  TabletopInstruction in;
  in.family = TabletopFamily::kDining;
  SPATIALCOT_ASSIGN_OR_RETURN(in.people, People(w));
  return in;
}

// "the smallest at the bottom", "smallest one on the bottom": a small word at most
// kBottomWindow words before "bottom" ("stack the small bowls with the largest at the bottom"
// names the largest).
bool SmallestAtBottom(const std::string& padded) {
  constexpr size_t kBottomWindow = 3;
  const std::vector<std::string> t = Split(padded);
  for (size_t i = 0; i < t.size(); ++i) {
    const auto& small = words::SmallWords();
    if (std::find(small.begin(), small.end(), t[i]) == small.end()) continue;
    for (size_t j = i + 1; j < t.size() && j <= i + kBottomWindow; ++j) {
      const auto& large = words::LargeWords();
      if (std::find(large.begin(), large.end(), t[j]) != large.end()) break;
      if (t[j] == "bottom") return true;
    }
  }
  return false;
}

// The one category a stack or a tidy-desk names; stackable, several.
Result<std::string> StackedCategory(const Words& w, const std::string& what) {
  std::set<std::string> cats;
  for (const Mention* m : Mentions(w)) cats.insert(m->category);
  if (cats.empty()) {
    return NotUnderstood(
        what + " needs the things to stack (\"stack the plates\")" +
        (w.unknown_objects.empty() ? "" : "; I do not know " + Quoted(w.unknown_objects)));
  }
  if (cats.size() > 1) {
    return NotUnderstood(what + " stacks one category; the instruction names " +
                         std::to_string(cats.size()));
  }
  const HeuristicCategory* c = FindHeuristicCategory(*cats.begin());
  if (!c->stackable) {
    std::string list;
    for (const auto& k : HeuristicCategories())
      if (k.stackable) list += (list.empty() ? "" : ", ") + k.plural;
    return NotUnderstood(c->plural + " do not stack on one another (the stackable things: " + list +
                         ")");
  }
  if (SmallestAtBottom(w.padded)) {
    return NotUnderstood("a stack always has the largest at the bottom (the smallest on top)");
  }
  return c->name;
}

Result<TabletopInstruction> ReadStack(const Words& w, TabletopFamily family) {
  TabletopInstruction in;
  in.family = family;
  SPATIALCOT_ASSIGN_OR_RETURN(
      in.category_a,
      StackedCategory(w, family == TabletopFamily::kStack ? "a stack" : "tidying the desk"));
  return in;
}

Result<TabletopInstruction> ReadLineUp(const Words& w) {
  // The family puts the smallest on the left. Orders are read from "smallest ... largest" (or
  // the reverse) and "left to right" / "right to left", or "smallest on the left|right".
  const std::string& p = w.padded;
  bool smallest_left = true;
  const size_t small = FirstOf(p, words::SmallWords()), large = FirstOf(p, words::LargeWords());
  if (small != std::string::npos && large != std::string::npos) {
    smallest_left = (small < large) != Has(p, "right to left");
  }
  for (const char* s : {"smallest on the right", "smallest at the right", "smallest right",
                        "largest on the left", "largest at the left", "biggest on the left"}) {
    if (Has(p, s)) smallest_left = false;
  }
  if (!smallest_left) {
    return NotUnderstood(
        "a line-up always runs from the smallest on the left to the largest on the right");
  }
  TabletopInstruction in;
  in.family = TabletopFamily::kLineUp;
  return in;
}

Result<TabletopInstruction> ReadMakeRoom(const Words& w) {
  const auto mentions = Mentions(w);
  std::set<std::string> cats;
  for (const Mention* m : mentions) cats.insert(m->category);
  if (cats.size() != 1) {
    return NotUnderstood(cats.empty() ? "make room for what? (\"make room for a laptop\")"
                                      : "make room names one object to make room for");
  }
  for (const auto& t : w.tokens) {
    if (t.kind == TokenKind::kMarker && t.marker != Marker::kMiddle && t.marker != Marker::kOn &&
        t.marker != Marker::kBy) {
      return NotUnderstood("I can make room only in the middle of the table");
    }
  }
  TabletopInstruction in;
  in.family = TabletopFamily::kMakeRoom;
  in.category_a = mentions.front()->category;
  in.modifiers_a = mentions.front()->modifiers;
  return in;
}

// The mention a relation or zone marker at tokens[i] points to (skipping determiners), or -1.
int NextMention(const std::vector<Token>& tokens, size_t i) {
  for (size_t j = i + 1; j < tokens.size(); ++j) {
    if (tokens[j].kind == TokenKind::kMention) return static_cast<int>(j);
    if (tokens[j].kind != TokenKind::kWord || !words::Determiners().count(tokens[j].text)) break;
  }
  return -1;
}

bool IsRelationMarker(Marker m) {
  return m == Marker::kLeftOf || m == Marker::kRightOf || m == Marker::kInFrontOf ||
         m == Marker::kBehind || m == Marker::kNear || m == Marker::kOn || m == Marker::kBy;
}

// The side a marker names as a zone of the table (nullopt when it is not a zone).
std::optional<Side> ZoneSide(const std::vector<Token>& tokens, size_t i) {
  const Marker m = tokens[i].marker;
  const bool no_object = NextMention(tokens, i) < 0;  // "left of the table"
  if (m == Marker::kZoneLeft || (m == Marker::kLeftOf && no_object)) return Side::kLeft;
  if (m == Marker::kZoneRight || (m == Marker::kRightOf && no_object)) return Side::kRight;
  return std::nullopt;
}

struct ZonePair {
  std::string thing;  // category or group
  bool group = false;
  std::optional<Side> side;
};

// Pairs each side with the thing said next to it, in reading order ("apples left", "on the
// left, the pens").
std::vector<ZonePair> ZonePairs(const Words& w) {
  std::vector<ZonePair> pairs;
  ZonePair pending;
  for (size_t i = 0; i < w.tokens.size(); ++i) {
    const Token& t = w.tokens[i];
    if (t.kind == TokenKind::kMention || t.kind == TokenKind::kGroup) {
      pending.thing = t.kind == TokenKind::kMention ? t.mention.category : t.text;
      pending.group = t.kind == TokenKind::kGroup;
    } else if (t.kind == TokenKind::kMarker) {
      if (const auto side = ZoneSide(w.tokens, i)) pending.side = side;
    }
    if (!pending.thing.empty() && pending.side) {
      pairs.push_back(pending);
      pending = {};
    }
  }
  return pairs;
}

Result<TabletopInstruction> ReadSort(const Words& w) {
  const std::vector<ZonePair> pairs = ZonePairs(w);
  if (pairs.size() == 1) {
    const HeuristicCategory* c = FindHeuristicCategory(pairs[0].thing);
    const std::string thing = pairs[0].group ? pairs[0].thing + " things" : c->plural;
    const std::string what = c ? "every " + c->name : "the " + thing;
    const Side side = *pairs[0].side;
    return NotUnderstood("I read: " + what + " in the " + SideName(side) +
                         " half of the table; no task puts one kind of thing on one side "
                         "alone; a sort names two, one for each side (\"put the " +
                         thing + " on the " + SideName(side) + " and the ... on the " +
                         SideName(side == Side::kLeft ? Side::kRight : Side::kLeft) + "\")");
  }
  if (pairs.size() != 2) {
    return NotUnderstood(
        "a sort needs two kinds of things, one for the left and one for the "
        "right (\"put the apples on the left and the bananas on the right\")");
  }
  if (pairs[0].side == pairs[1].side || pairs[0].thing == pairs[1].thing) {
    return NotUnderstood("a sort needs two things that differ, on sides that differ");
  }
  if (pairs[0].group != pairs[1].group) {
    return NotUnderstood("a sort is by two categories or by two groups, not one of each");
  }
  TabletopInstruction in;
  in.family = TabletopFamily::kSort;
  const bool first_left = *pairs[0].side == Side::kLeft;
  const ZonePair& left = first_left ? pairs[0] : pairs[1];
  const ZonePair& right = first_left ? pairs[1] : pairs[0];
  (left.group ? in.group_left : in.category_a) = left.thing;
  (right.group ? in.group_right : in.category_b) = right.thing;
  return in;
}

Relation MarkerRelation(Marker m) {
  switch (m) {
    case Marker::kLeftOf:
      return Relation::kLeftOf;
    case Marker::kRightOf:
      return Relation::kRightOf;
    case Marker::kInFrontOf:
      return Relation::kInFrontOf;
    case Marker::kBehind:
      return Relation::kBehind;
    case Marker::kOn:
      return Relation::kOn;
    default:
      return Relation::kNear;  // kNear, kBy
  }
}

constexpr const char* kRelationsKnown =
    "I can place an object to the left of, to the right of, in front of, behind, next to or on "
    "another";

// The relation markers that point to a named object: (token of the marker, token of the
// reference).
std::vector<std::pair<size_t, size_t>> RelationsWithReference(const Words& w) {
  std::vector<std::pair<size_t, size_t>> out;
  for (size_t i = 0; i < w.tokens.size(); ++i) {
    if (w.tokens[i].kind != TokenKind::kMarker || !IsRelationMarker(w.tokens[i].marker)) continue;
    const int ref = NextMention(w.tokens, i);
    if (ref >= 0) out.emplace_back(i, static_cast<size_t>(ref));
  }
  return out;
}

Status CheckSingleObject(const Mention& m, const std::string& role) {
  if (!m.plural) return Status::Ok();
  return NotUnderstood("a placement moves one object onto or beside one other, and the " + role +
                       " names several " + FindHeuristicCategory(m.category)->plural +
                       "; name one object");
}

Result<TabletopInstruction> ReadRelation(const Words& w) {
  if (!w.unsupported.empty()) {
    return NotUnderstood("'" + w.unsupported.front() + "' is not a relation I can plan; " +
                         kRelationsKnown);
  }
  const auto rels = RelationsWithReference(w);
  const auto mentions = Mentions(w);
  if (rels.size() > 1) {
    return NotUnderstood("I can follow one placement at a time; the instruction asks for " +
                         std::to_string(rels.size()));
  }
  if (rels.empty()) {
    if (!ZonePairs(w).empty()) return ReadSort(w);
    if (mentions.size() == 1) {
      return NotUnderstood("where should the " + mentions.front()->category + " go? " +
                           kRelationsKnown);
    }
    return NotUnderstood("\"" + w.original +
                         "\" fits no task (dining, tidy desk, sort, line up, stack, unstack, "
                         "put on, make room, single relation; docs/tasks.md)" +
                         (w.unknown_words.empty()
                              ? std::string()
                              : "; words I do not know: " + Quoted(w.unknown_words)));
  }
  const auto [marker, ref] = rels.front();
  std::vector<const Mention*> subjects;
  for (size_t i = 0; i < w.tokens.size(); ++i)
    if (w.tokens[i].kind == TokenKind::kMention && i != ref)
      subjects.push_back(&w.tokens[i].mention);
  if (subjects.empty()) {
    for (const auto& t : w.tokens) {
      if (t.kind == TokenKind::kWord && words::Pronouns().count(t.text)) {
        return NotUnderstood("I cannot tell what '" + t.text +
                             "' is; name the object (\"put the mug on the plate\")");
      }
    }
    return NotUnderstood("what should go there? name the object to move");
  }
  if (subjects.size() > 1) {
    return NotUnderstood("I can follow one placement at a time; the instruction names " +
                         std::to_string(subjects.size() + 1) + " objects");
  }
  const Mention& a = *subjects.front();
  const Mention& b = w.tokens[ref].mention;
  SPATIALCOT_RETURN_IF_ERROR(CheckSingleObject(a, "instruction"));
  SPATIALCOT_RETURN_IF_ERROR(CheckSingleObject(b, "reference"));
  if (a.category == b.category) {
    return NotUnderstood("the object and the reference are the same category (" + a.category + ")");
  }
  TabletopInstruction in;
  in.relation = MarkerRelation(w.tokens[marker].marker);
  in.family =
      in.relation == Relation::kOn ? TabletopFamily::kPutOn : TabletopFamily::kSingleRelation;
  in.category_a = a.category;
  in.category_b = b.category;
  in.modifiers_a = a.modifiers;
  in.modifiers_b = b.modifiers;
  return in;
}

// The family's phrases, in the order that settles overlaps ("unstack" before "stack").
std::optional<TabletopFamily> FamilyByPhrase(const Words& w) {
  const std::string& p = w.padded;
  if (HasAny(p, words::DiningPhrases())) return TabletopFamily::kDining;
  if (HasAny(p, words::UnstackPhrases())) return TabletopFamily::kUnstack;
  const bool stack = HasAny(p, words::StackPhrases());
  if (HasAny(p, words::TidyPhrases()) ||
      (stack && HasAny(p, words::RestPhrases()) && HasAny(p, words::BackPhrases()))) {
    return TabletopFamily::kTidyDesk;
  }
  if (HasAny(p, words::LineUpPhrases())) return TabletopFamily::kLineUp;
  if (HasAny(p, words::MakeRoomPhrases())) return TabletopFamily::kMakeRoom;
  if (HasAny(p, words::SortPhrases()) || ZonePairs(w).size() >= 2) return TabletopFamily::kSort;
  if (stack) {
    // "Stack the book on the laptop" puts one object on another.
    const auto rels = RelationsWithReference(w);
    const bool one_on_one = rels.size() == 1 && !w.tokens[rels[0].second].mention.plural;
    if (!one_on_one) return TabletopFamily::kStack;
  }
  return std::nullopt;
}

Result<TabletopInstruction> Read(const Words& w) {
  if (w.tokens.empty()) return NotUnderstood("the instruction is empty");
  if (!w.unknown_groups.empty()) {
    return NotUnderstood("unknown group " + Quoted(w.unknown_groups) +
                         " (known: dining, desk, kitchen)");
  }
  const Token& first = w.tokens.front();
  if (first.kind == TokenKind::kUnknown) {
    return NotUnderstood("'" + first.text + "' in \"" + w.original +
                         "\" is no task or object I know; I can set a dining table, tidy the "
                         "desk, sort, line up, stack, unstack, put on, make room, and put one "
                         "object left of, right of, in front of, behind or next to another");
  }
  const std::optional<TabletopFamily> family = FamilyByPhrase(w);
  if (family != TabletopFamily::kDining && !w.unknown_objects.empty()) {
    return NotUnderstood("I do not know what " + Quoted(w.unknown_objects) +
                         " is (I know: " + KnownCategoryList() + ")");
  }
  if (!family) return ReadRelation(w);
  switch (*family) {
    case TabletopFamily::kDining:
      return ReadDining(w);
    case TabletopFamily::kUnstack:
    case TabletopFamily::kLineUp: {
      if (*family == TabletopFamily::kLineUp) return ReadLineUp(w);
      TabletopInstruction in;
      in.family = TabletopFamily::kUnstack;
      return in;
    }
    case TabletopFamily::kTidyDesk:
    case TabletopFamily::kStack:
      return ReadStack(w, *family);
    case TabletopFamily::kMakeRoom:
      return ReadMakeRoom(w);
    case TabletopFamily::kSort:
      return ReadSort(w);
    default:
      return ReadRelation(w);
  }
}

std::string SeenList(const std::map<std::string, int>& counts, int unnamed) {
  std::string s;
  for (const auto& [c, n] : counts) s += (s.empty() ? "" : ", ") + c;
  if (s.empty()) s = "nothing I can name";
  if (unnamed > 0) s += " (and " + std::to_string(unnamed) + " objects I cannot name)";
  return s;
}

// A named single object: in view, and once.
Status CheckNamedOnce(const std::string& category, const std::vector<std::string>& modifiers,
                      const std::map<std::string, int>& counts, int unnamed) {
  const auto it = counts.find(category);
  const int n = it == counts.end() ? 0 : it->second;
  if (n == 0 && unnamed == 0) {
    return FailedPreconditionError("I see no " + category + "; I see: " + SeenList(counts, 0));
  }
  if (n > 1) {
    const std::string plural = FindHeuristicCategory(category)->plural;
    std::string msg = "I see " + std::to_string(n) + " " + plural;
    if (!modifiers.empty()) {
      msg += " and cannot tell from the words which is the " + Quoted(modifiers) + " one";
    } else {
      msg += " and cannot tell which " + category + " is meant";
    }
    return FailedPreconditionError(msg + "; I see: " + SeenList(counts, unnamed));
  }
  return Status::Ok();
}

}  // namespace

Result<TabletopInstruction> ParseTabletopInstruction(std::string_view text) {
  return Read(Tokenize(text));
}

Result<TabletopInstruction> UnderstandTabletopInstruction(
    std::string_view text, const std::vector<std::string>& seen_categories) {
  const Words w = Tokenize(text);
  std::map<std::string, int> counts;
  int unnamed = 0;
  for (const auto& s : seen_categories) {
    const HeuristicCategory* c = FindHeuristicCategory(s);
    if (c) {
      ++counts[c->name];
    } else if (NormalizeWords(s).empty()) {
      ++unnamed;
    } else {
      ++counts[NormalizeWords(s)];
    }
  }
  if (!w.unknown_objects.empty() && FamilyByPhrase(w) != TabletopFamily::kDining) {
    if (counts.count(w.unknown_objects.front())) {
      return NotUnderstood("I see a " + w.unknown_objects.front() +
                           " but know nothing about it (I know: " + KnownCategoryList() + ")");
    }
    return FailedPreconditionError("I see no " + w.unknown_objects.front() +
                                   "; I see: " + SeenList(counts, unnamed));
  }
  SPATIALCOT_ASSIGN_OR_RETURN(TabletopInstruction in, Read(w));
  auto seen = [&](const std::string& c) { return counts.count(c) > 0; };
  switch (in.family) {
    case TabletopFamily::kPutOn:
    case TabletopFamily::kSingleRelation:
      SPATIALCOT_RETURN_IF_ERROR(CheckNamedOnce(in.category_a, in.modifiers_a, counts, unnamed));
      SPATIALCOT_RETURN_IF_ERROR(CheckNamedOnce(in.category_b, in.modifiers_b, counts, unnamed));
      break;
    case TabletopFamily::kStack:
    case TabletopFamily::kTidyDesk:
      if (!seen(in.category_a) && unnamed == 0) {
        return FailedPreconditionError("I see no " + FindHeuristicCategory(in.category_a)->plural +
                                       " to stack; I see: " + SeenList(counts, 0));
      }
      break;
    case TabletopFamily::kSort:
      // One side may be hidden under another object for now; both missing is a wrong word.
      if (!in.category_a.empty() && !seen(in.category_a) && !seen(in.category_b) && unnamed == 0) {
        return FailedPreconditionError("I see no " + FindHeuristicCategory(in.category_a)->plural +
                                       " and no " + FindHeuristicCategory(in.category_b)->plural +
                                       "; I see: " + SeenList(counts, 0));
      }
      break;
    default:
      break;
  }
  return in;
}

}  // namespace spatialcot::vlm
