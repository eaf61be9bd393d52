// Phrase tables of instruction understanding and the heuristic's category knowledge (the core
// vocabulary with its own size priors and synonyms).
#include "instruction_words.h"

#include <algorithm>

#include "spatialcot/core/vocabulary.h"
#include "spatialcot/core/words.h"
#include "spatialcot/vlm/instruction.h"

namespace spatialcot::vlm {

namespace {

// The reasoner's own rough priors of the longest side of everyday objects, rounded up to 5 cm
// (a dinner plate is under 30 cm, a laptop under 35, a can under 10): commonsense, not the
// world's size table (sim categories), for regions sized for an object it cannot see.
struct SizePrior {
  const char* name;
  double longest_side_m;
};
constexpr SizePrior kSizePriors[] = {
    {"plate", 0.30},  {"bowl", 0.20},  {"cup", 0.10},      {"saucer", 0.20},
    {"glass", 0.10},  {"fork", 0.20},  {"knife", 0.25},    {"spoon", 0.20},
    {"napkin", 0.20}, {"book", 0.30},  {"notebook", 0.30}, {"laptop", 0.35},
    {"pen", 0.15},    {"mouse", 0.15}, {"phone", 0.20},    {"stapler", 0.20},
    {"mug", 0.10},    {"apple", 0.10}, {"orange", 0.10},   {"banana", 0.20},
    {"bottle", 0.10}, {"can", 0.10},   {"jar", 0.10},      {"cutting board", 0.40},
    {"box", 0.25},
};
// A category without a prior of its own: about the largest thing on a table that is not a tray.
constexpr double kUnknownLongestSideM = 0.3;

std::vector<HeuristicCategory> MakeCategories() {
  std::vector<HeuristicCategory> out;
  for (const TabletopCategory& t : TabletopCategories()) {
    double side = kUnknownLongestSideM;
    for (const SizePrior& p : kSizePriors)
      if (t.name == p.name) side = p.longest_side_m;
    out.push_back({t.name, t.plural, t.group, t.shape, side, t.stackable});
  }
  return out;
}

}  // namespace

const std::vector<HeuristicCategory>& HeuristicCategories() {
  static const std::vector<HeuristicCategory> categories = MakeCategories();
  return categories;
}

const HeuristicCategory* FindHeuristicCategory(std::string_view name) {
  const std::string n = NormalizeWords(name);
  for (const auto& c : HeuristicCategories()) {
    if (c.name == n || c.plural == n) return &c;
  }
  return nullptr;
}

namespace words {
namespace {

size_t WordCount(const std::string& s) { return std::count(s.begin(), s.end(), ' ') + 1; }

std::vector<Rewrite> LongestFirst(std::vector<Rewrite> v) {
  std::stable_sort(v.begin(), v.end(), [](const Rewrite& a, const Rewrite& b) {
    return WordCount(a.from) > WordCount(b.from);
  });
  return v;
}

std::string PluralOf(const std::string& s) {
  auto ends = [&](const std::string& e) {
    return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
  };
  if (ends("knife")) return s.substr(0, s.size() - 2) + "ves";
  if (ends("mouse")) return s.substr(0, s.size() - 4) + "ice";
  if (ends("glass") || ends("box")) return s + "es";
  return s + "s";
}

}  // namespace

const std::vector<Rewrite>& Contractions() {
  static const std::vector<Rewrite> v = {
      {"it's", "it is"},       {"that's", "that is"}, {"i'd", "i would"},   {"let's", "let us"},
      {"i'm", "i am"},         {"don't", "do not"},   {"we'd", "we would"}, {"you'd", "you would"},
      {"they're", "they are"}, {"centre", "center"},  {"favour", "favor"},  {"colour", "color"},
  };
  return v;
}

const std::vector<Rewrite>& Fillers() {
  static const std::vector<Rewrite> v = LongestFirst({
      {"please", ""},
      {"pls", ""},
      {"kindly", ""},
      {"could you", ""},
      {"can you", ""},
      {"would you", ""},
      {"will you", ""},
      {"would you mind", ""},
      {"do you mind", ""},
      {"would it be possible to", ""},
      {"is it possible to", ""},
      {"could i ask you to", ""},
      {"would you be so kind as to", ""},
      {"be so kind as to", ""},
      {"i would like you to", ""},
      {"i want you to", ""},
      {"i need you to", ""},
      {"i would like", ""},
      {"i want", ""},
      {"i need", ""},
      {"we need", ""},
      {"thanks", ""},
      {"thank you", ""},
      {"thx", ""},
      {"thank you very much", ""},
      {"thanks a lot", ""},
      {"thanks in advance", ""},
      {"cheers", ""},
      {"hey", ""},
      {"hi", ""},
      {"hello", ""},
      {"okay", ""},
      {"ok", ""},
      {"now", ""},
      {"just", ""},
      {"go ahead and", ""},
      {"do me a favor and", ""},
      {"if you can", ""},
      {"if you could", ""},
      {"if possible", ""},
      {"when you get a chance", ""},
      {"when you can", ""},
      {"robot", ""},
      {"let us", ""},
      {"for me", ""},
      {"so that it is", ""},
      {"so it is", ""},
      {"so that it", ""},
      {"so it", ""},
      {"so that they are", ""},
      {"so they are", ""},
      {"so that", ""},
      {"so", ""},
      {"then", ""},
      {"also", ""},
      {"very much", ""},
      {"quickly", ""},
      {"carefully", ""},
      {"gently", ""},
      {"directly", ""},
      {"immediately", ""},
      {"exactly", ""},
      {"right away", ""},
      {"over", ""},
      {"down", ""},
      {"a bit", ""},
      // "can" after a pronoun is the verb, not the category.
      {"i can", ""},
      {"we can", ""},
      {"you can", ""},
      {"they can", ""},
      {"it can", ""},
  });
  return v;
}

const std::vector<Rewrite>& Relations() {
  std::vector<Rewrite> v;
  for (const char* side : {"left", "right"}) {
    const std::string s = side;
    const std::string rel = "#" + s + "_of", zone = "#zone_" + s;
    for (const char* pre : {"to the ", "on the ", "at the ", "towards the ", "the ", ""}) {
      for (const char* mid : {"", " hand side", " side", " hand"}) {
        v.push_back({pre + s + mid + " of", rel});
        if (std::string(pre).empty() && std::string(mid).empty()) continue;
        v.push_back({pre + s + mid, zone});
      }
    }
    v.push_back({s, zone});
  }
  const std::vector<Rewrite> fixed = {
      {"in front of", "#in_front_of"},
      {"right in front of", "#in_front_of"},
      {"before", "#in_front_of"},
      {"closer to me than", "#in_front_of"},
      {"nearer to me than", "#in_front_of"},
      {"closer to you than", "#in_front_of"},
      {"nearer to you than", "#in_front_of"},
      {"at the back of", "#behind"},
      {"in back of", "#behind"},
      {"behind", "#behind"},
      {"right behind", "#behind"},
      {"farther from me than", "#behind"},
      {"further from me than", "#behind"},
      {"farther away from me than", "#behind"},
      {"further away from me than", "#behind"},
      {"farther away than", "#behind"},
      {"further away than", "#behind"},
      {"next to", "#near"},
      {"right next to", "#near"},
      {"beside", "#near"},
      {"right beside", "#near"},
      {"besides", "#near"},
      {"near to", "#near"},
      {"near", "#near"},
      {"close to", "#near"},
      {"alongside", "#near"},
      {"adjacent to", "#near"},
      {"by", "#by"},
      {"right by", "#by"},
      {"on top of", "#on"},
      {"right on top of", "#on"},
      {"onto", "#on"},
      {"on to", "#on"},
      {"atop", "#on"},
      {"upon", "#on"},
      {"on", "#on"},
      {"into", "#on"},
      {"inside", "#on"},
      {"in", "#on"},
      {"in the middle of the table", "#middle"},
      {"in the middle of the desk", "#middle"},
      {"in the center of the table", "#middle"},
      {"in the middle", "#middle"},
      {"in the center", "#middle"},
      {"the middle of the table", "#middle"},
      {"the center of the table", "#middle"},
      {"the middle", "#middle"},
      {"the center", "#middle"},
      {"middle", "#middle"},
      {"center", "#middle"},
      {"above", "#unsupported above"},
      {"under", "#unsupported under"},
      {"underneath", "#unsupported underneath"},
      {"below", "#unsupported below"},
      {"beneath", "#unsupported beneath"},
      {"between", "#unsupported between"},
      {"opposite", "#unsupported opposite"},
      {"across from", "#unsupported across from"},
      {"off", "#unsupported off"},
      {"around", "#unsupported around"},
  };
  v.insert(v.end(), fixed.begin(), fixed.end());
  static const std::vector<Rewrite> sorted = LongestFirst(std::move(v));
  return sorted;
}

const std::vector<CategoryWord>& CategoryWords() {
  static const std::vector<CategoryWord> v = [] {
    // Synonyms: words people use for a category of the world. Not here: "cup"/"mug" and
    // "book"/"notebook" (both are categories of the world), "dish" (a plate or a bowl).
    const std::vector<std::pair<std::string, std::string>> synonyms = {
        {"teacup", "cup"},
        {"tea cup", "cup"},
        {"espresso cup", "cup"},
        {"coffee mug", "mug"},
        {"tea mug", "mug"},
        {"tumbler", "glass"},
        {"wine glass", "glass"},
        {"drinking glass", "glass"},
        {"water glass", "glass"},
        {"dinner plate", "plate"},
        {"side plate", "plate"},
        {"soup bowl", "bowl"},
        {"cereal bowl", "bowl"},
        {"dinner fork", "fork"},
        {"table knife", "knife"},
        {"butter knife", "knife"},
        {"dinner knife", "knife"},
        {"teaspoon", "spoon"},
        {"tablespoon", "spoon"},
        {"soup spoon", "spoon"},
        {"serviette", "napkin"},
        {"textbook", "book"},
        {"paperback", "book"},
        {"hardback", "book"},
        {"novel", "book"},
        {"notepad", "notebook"},
        {"exercise book", "notebook"},
        {"jotter", "notebook"},
        {"laptop computer", "laptop"},
        {"notebook computer", "laptop"},
        {"computer", "laptop"},
        {"ballpoint pen", "pen"},
        {"ballpoint", "pen"},
        {"biro", "pen"},
        {"computer mouse", "mouse"},
        {"smartphone", "phone"},
        {"cell phone", "phone"},
        {"cellphone", "phone"},
        {"mobile phone", "phone"},
        {"mobile", "phone"},
        {"telephone", "phone"},
        {"water bottle", "bottle"},
        {"tin can", "can"},
        {"soda can", "can"},
        {"drink can", "can"},
        {"tin", "can"},
        {"jam jar", "jar"},
        {"mason jar", "jar"},
        {"chopping board", "cutting board"},
        {"carving board", "cutting board"},
        {"carton", "box"},
        {"cardboard box", "box"},
    };
    std::vector<CategoryWord> out;
    for (const auto& c : HeuristicCategories()) {
      out.push_back({c.name, c.name, false});
      out.push_back({c.plural, c.name, true});
    }
    for (const auto& [w, c] : synonyms) {
      out.push_back({w, c, false});
      out.push_back({PluralOf(w), c, true});
    }
    std::stable_sort(out.begin(), out.end(), [](const CategoryWord& a, const CategoryWord& b) {
      return WordCount(a.words) > WordCount(b.words);
    });
    return out;
  }();
  return v;
}

const std::set<std::string>& Verbs() {
  static const std::set<std::string> v = {
      "put",       "puts",     "putting",    "place",     "places",   "placing",   "set",
      "sets",      "setting",  "move",       "moves",     "moving",   "bring",     "bringing",
      "shift",     "shifting", "push",       "pushing",   "shove",    "position",  "arrange",
      "arranging", "organize", "organise",   "stack",     "stacking", "stacked",   "pile",
      "piling",    "piled",    "sort",       "sorting",   "sorted",   "group",     "grouping",
      "line",      "lined",    "lining",     "tidy",      "tidying",  "tidied",    "clean",
      "cleaning",  "unstack",  "unstacking", "unstacked", "make",     "making",    "clear",
      "clearing",  "free",     "lay",        "laying",    "prepare",  "get",       "leave",
      "keep",      "rest",     "take",       "break",     "order",    "declutter", "go",
      "goes",      "want",     "like",       "need",
  };
  return v;
}

const std::set<std::string>& KnownWords() {
  static const std::set<std::string> v = [] {
    std::set<std::string> s = {
        "the",       "a",        "an",      "to",       "of",         "and",       "or",
        "with",      "for",      "from",    "at",       "as",         "is",        "are",
        "be",        "should",   "will",    "would",    "can",        "could",     "me",
        "my",        "you",      "your",    "i",        "we",         "us",        "our",
        "this",      "that",     "these",   "those",    "they",       "there",     "here",
        "all",       "both",     "every",   "each",     "everything", "something", "objects",
        "object",    "things",   "thing",   "items",    "item",       "stuff",     "table",
        "desk",      "top",      "surface", "side",     "edge",       "one",       "ones",
        "else",      "other",    "others",  "another",  "back",       "rear",      "front",
        "row",       "size",     "ordered", "smallest", "small",      "smaller",   "largest",
        "large",     "larger",   "biggest", "big",      "bigger",     "first",     "last",
        "bottom",    "dinner",   "meal",    "people",   "persons",    "person",    "guests",
        "settings",  "ready",    "room",    "space",    "spot",       "sure",      "nothing",
        "apart",     "up",       "out",     "group",    "going",      "it",        "them",
        "dining",    "kitchen",  "stacks",  "pile",     "single",     "some",      "far",
        "away",      "where",    "is",      "by",       "order",      "ones",      "least",
        "most",      "into",     "its",     "their",    "own",        "place",     "places",
        "table top", "tabletop", "each",    "other",    "then",       "left",      "right",
        "line",      "way",      "what",    "am",       "do",         "not",       "again",
        "too",       "more",     "much",    "many",     "done",       "finally",   "first",
        "next",      "please",
    };
    for (const auto& w : Verbs()) s.insert(w);
    for (int n = 1; n <= 10; ++n) s.insert(std::to_string(n));
    for (const char* n : {"two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"})
      s.insert(n);
    return s;
  }();
  return v;
}

const std::set<std::string>& Determiners() {
  static const std::set<std::string> v = {"the",   "a",     "an",    "both",  "all",  "every",
                                          "each",  "my",    "your",  "this",  "that", "these",
                                          "those", "some",  "two",   "three", "four", "five",
                                          "six",   "seven", "eight", "nine",  "ten"};
  return v;
}

const std::set<std::string>& GroupNouns() {
  static const std::set<std::string> v = {"things",   "thing",    "stuff",  "items",
                                          "item",     "objects",  "object", "ones",
                                          "utensils", "supplies", "ware"};
  return v;
}

const std::set<std::string>& Pronouns() {
  static const std::set<std::string> v = {"it", "them", "this", "that", "these", "those", "one"};
  return v;
}

int NumberWord(const std::string& w) {
  static const std::vector<std::string> k = {"zero", "one",   "two",   "three", "four", "five",
                                             "six",  "seven", "eight", "nine",  "ten"};
  for (size_t i = 1; i < k.size(); ++i)
    if (w == k[i] || w == std::to_string(i)) return static_cast<int>(i);
  return 0;
}

const std::vector<std::string>& DiningPhrases() {
  static const std::vector<std::string> v = {
      "dining table",        "dining setting", "table setting",     "place setting",
      "place settings",      "set the table",  "set table",         "set a table",
      "lay the table",       "lay table",      "set up the table",  "set up a table",
      "set up the dining",   "set places",     "setting the table", "setting up the table",
      "laying the table",    "table ready",    "lay out a dining",  "dinner table",
      "set the dinner table"};
  return v;
}
const std::vector<std::string>& UnstackPhrases() {
  static const std::vector<std::string> v = {"unstack",
                                             "unstacking",
                                             "destack",
                                             "take all the stacks apart",
                                             "break up every stack",
                                             "break up the stacks",
                                             "break up all the stacks",
                                             "nothing is stacked",
                                             "nothing stacked",
                                             "take everything off",
                                             "off the stacks",
                                             "nothing on top of anything"};
  return v;
}
const std::vector<std::string>& TidyPhrases() {
  static const std::vector<std::string> v = {"tidy",     "tidy up",        "tidied",   "tidying",
                                             "clean up", "clean the desk", "declutter"};
  return v;
}
const std::vector<std::string>& RestPhrases() {
  static const std::vector<std::string> v = {
      "everything else", "the rest",      "all other", "all the other", "the other things",
      "other things",    "other objects", "all else",  "anything else"};
  return v;
}
const std::vector<std::string>& BackPhrases() {
  static const std::vector<std::string> v = {"back", "rear", "far side", "far edge"};
  return v;
}
const std::vector<std::string>& LineUpPhrases() {
  static const std::vector<std::string> v = {"line up",
                                             "lined up",
                                             "line them up",
                                             "line the objects up",
                                             "line things up",
                                             "line everything up",
                                             "in a row",
                                             "in a line",
                                             "by size",
                                             "smallest to largest",
                                             "largest to smallest",
                                             "small to large",
                                             "smallest to biggest"};
  return v;
}
const std::vector<std::string>& MakeRoomPhrases() {
  static const std::vector<std::string> v = {
      "make room",        "make some room", "make space",    "make some space",
      "clear some space", "clear a spot",   "clear a space", "clear the middle",
      "clear the center", "free up",        "room for",      "space for"};
  return v;
}
const std::vector<std::string>& StackPhrases() {
  static const std::vector<std::string> v = {"stack",
                                             "stacking",
                                             "stacked",
                                             "pile",
                                             "pile up",
                                             "piled",
                                             "in a stack",
                                             "in one stack",
                                             "one stack",
                                             "a stack of",
                                             "in a pile",
                                             "in one pile",
                                             "on top of each other",
                                             "stack up"};
  return v;
}
const std::vector<std::string>& SortPhrases() {
  static const std::vector<std::string> v = {"sort", "sorting", "sorted", "by group", "group the"};
  return v;
}
const std::vector<std::string>& SmallWords() {
  static const std::vector<std::string> v = {"smallest", "small", "littlest", "tiniest"};
  return v;
}
const std::vector<std::string>& LargeWords() {
  static const std::vector<std::string> v = {"largest", "biggest", "large", "big", "tallest"};
  return v;
}

}  // namespace words

std::string CategoryPlural(std::string_view category) {
  const HeuristicCategory* c = FindHeuristicCategory(category);
  return c ? c->plural : words::PluralOf(std::string(category));
}

}  // namespace spatialcot::vlm
