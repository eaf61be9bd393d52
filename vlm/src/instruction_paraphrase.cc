// The template sentence of an instruction, and seeded paraphrases of it.
#include <functional>

#include "instruction_words.h"
#include "spatialcot/core/random.h"
#include "spatialcot/vlm/instruction.h"

namespace spatialcot::vlm {

namespace {

std::string Article(const std::string& word) {
  return std::string("aeiou").find(word.empty() ? 'x' : word[0]) != std::string::npos ? "an" : "a";
}

std::string NumberName(int n) {
  static const char* k[] = {"zero", "one",   "two",   "three", "four", "five",
                            "six",  "seven", "eight", "nine",  "ten"};
  return n >= 0 && n <= 10 ? k[n] : std::to_string(n);
}

std::string TemplateRelation(Relation r) {
  switch (r) {
    case Relation::kLeftOf:
      return "to the left of";
    case Relation::kRightOf:
      return "to the right of";
    case Relation::kInFrontOf:
      return "in front of";
    case Relation::kBehind:
      return "behind";
    case Relation::kOn:
      return "on";
    default:
      return "next to";
  }
}

std::string Capitalized(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

class Chooser {
 public:
  explicit Chooser(uint64_t seed) : rng_(seed) {}
  const std::string& Pick(const std::vector<std::string>& v) {
    return v[static_cast<size_t>(rng_.UniformInt(0, static_cast<int64_t>(v.size()) - 1))];
  }

 private:
  RandomGenerator rng_;
};

std::vector<std::string> RelationPhrases(Relation r) {
  switch (r) {
    case Relation::kLeftOf:
      return {"to the left of", "left of", "on the left side of", "to the left-hand side of"};
    case Relation::kRightOf:
      return {"to the right of", "right of", "on the right side of", "on the right-hand side of"};
    case Relation::kInFrontOf:
      return {"in front of", "closer to me than", "nearer to me than"};
    case Relation::kBehind:
      return {"behind", "at the back of", "farther from me than"};
    case Relation::kOn:
      return {"on", "on top of", "onto"};
    default:
      return {"next to", "beside", "near", "close to"};
  }
}

// A name people use for a category: its own (two times in three) or a synonym.
std::string NameOf(const std::string& category, bool plural, Chooser& c) {
  std::vector<std::string> names;
  for (const auto& w : words::CategoryWords()) {
    if (w.category == category && w.plural == plural && w.words != category &&
        w.words != CategoryPlural(category)) {
      names.push_back(w.words);
    }
  }
  const std::string own = plural ? CategoryPlural(category) : category;
  if (names.empty() || c.Pick({"own", "own", "synonym"}) == "own") return own;
  return c.Pick(names);
}

// The body of a paraphrase, without politeness or final punctuation.
std::string Body(const TabletopInstruction& in, Chooser& c) {
  // Adjectives that name nothing perceived; harmless for an object the scene has once.
  const std::string adjective =
      in.family == TabletopFamily::kPutOn || in.family == TabletopFamily::kSingleRelation
          ? c.Pick({"", "", "", "red ", "white ", "small "})
          : "";
  const std::string a = in.category_a.empty() ? "" : adjective + NameOf(in.category_a, false, c);
  const std::string b = in.category_b.empty() ? "" : NameOf(in.category_b, false, c);
  const std::string as = in.category_a.empty() ? "" : NameOf(in.category_a, true, c);
  const std::string bs = in.category_b.empty() ? "" : NameOf(in.category_b, true, c);
  const std::string verb = c.Pick({"put", "place", "move", "set"});
  switch (in.family) {
    case TabletopFamily::kDining: {
      if (in.people == 0)
        return c.Pick({"set the table", "lay the table", "set up the dining table"});
      const std::string n = NumberName(in.people);
      const std::string who = in.people == 1 ? " person" : c.Pick({" people", " guests", ""});
      return c.Pick({"set the table for ", "lay the table for ", "set up the dining table for "}) +
             n + who;
    }
    case TabletopFamily::kTidyDesk:
      return c.Pick(
          {"tidy up the desk: stack the " + as + " and push everything else to the back",
           "stack the " + as + " and move the rest to the back",
           "tidy the desk by stacking the " + as + " and moving all the other things to the back"});
    case TabletopFamily::kSort:
      if (a.empty()) {
        const std::string l = in.group_left, r = in.group_right;
        return c.Pick({"sort by group: " + l + " stuff left, " + r + " stuff right",
                       "put the " + r + " items on the right and the " + l + " items on the left",
                       "group the objects: " + l + " things on the left side, " + r +
                           " things on the right side"});
      }
      return c.Pick({"put the " + as + " on the left and the " + bs + " on the right",
                     as + " left, " + bs + " right",
                     "sort: " + bs + " on the right side, " + as + " on the left side",
                     verb + " the " + as + " to the left and the " + bs + " to the right"});
    case TabletopFamily::kLineUp:
      return c.Pick({"line everything up from smallest to largest, left to right",
                     "arrange the objects in a row by size, smallest on the left",
                     "line up the objects from largest to smallest, right to left"});
    case TabletopFamily::kStack:
      return c.Pick({"stack the " + as, "stack all the " + as + " with the biggest at the bottom",
                     "pile the " + as + " up, largest at the bottom",
                     "put the " + as + " in one stack", "stack " + as});
    case TabletopFamily::kUnstack:
      return c.Pick({"unstack everything",
                     "take all the stacks apart and put every object on the table",
                     "make sure nothing is stacked: put everything on the table"});
    case TabletopFamily::kMakeRoom:
      return c.Pick({"make space for " + Article(a) + " " + a + " in the center of the table",
                     "clear the middle of the table for " + Article(a) + " " + a,
                     "make some room in the middle for " + Article(a) + " " + a});
    case TabletopFamily::kPutOn:
    case TabletopFamily::kSingleRelation: {
      const std::string rel = c.Pick(RelationPhrases(in.relation));
      return c.Pick({verb + " the " + a + " " + rel + " the " + b,
                     rel + " the " + b + ", " + verb + " the " + a, a + " " + rel + " " + b,
                     "move the " + a + " so it's " + rel + " the " + b,
                     "the " + a + " goes " + rel + " the " + b});
    }
  }
  return TabletopInstructionText(in);
}

}  // namespace

std::string TabletopInstructionText(const TabletopInstruction& in) {
  const std::string a = in.category_a, b = in.category_b;
  switch (in.family) {
    case TabletopFamily::kDining:
      if (in.people == 0) return "Set up a dining table for me.";
      return "Set up a dining table for " + NumberName(in.people) +
             (in.people == 1 ? " person." : " people.");
    case TabletopFamily::kTidyDesk:
      return "Tidy the desk: stack the " + CategoryPlural(a) +
             " and move everything else to the back.";
    case TabletopFamily::kSort:
      if (a.empty()) {
        return "Sort the objects by group: " + in.group_left + " things on the left, " +
               in.group_right + " things on the right.";
      }
      return "Sort the objects: put the " + CategoryPlural(a) + " on the left and the " +
             CategoryPlural(b) + " on the right.";
    case TabletopFamily::kLineUp:
      return "Line up the objects in a row from smallest to largest, left to right.";
    case TabletopFamily::kStack:
      return "Stack the " + CategoryPlural(a) + " with the largest at the bottom.";
    case TabletopFamily::kUnstack:
      return "Unstack everything and put all objects on the table.";
    case TabletopFamily::kPutOn:
      return "Put the " + a + " on the " + b + ".";
    case TabletopFamily::kMakeRoom:
      return "Make room for " + Article(a) + " " + a + " in the middle of the table.";
    case TabletopFamily::kSingleRelation:
      return "Put the " + a + " " + TemplateRelation(in.relation) + " the " + b + ".";
  }
  return "";
}

Result<std::string> ParaphraseInstruction(std::string_view text, uint64_t seed) {
  SPATIALCOT_ASSIGN_OR_RETURN(const TabletopInstruction in, ParseTabletopInstruction(text));
  Chooser c(seed);
  const std::string body = Body(in, c);
  const std::string style = c.Pick({"plain", "please", "could", "kindly", "like", "terse"});
  if (style == "could") return "Could you " + body + "?";
  if (style == "please") return "Please " + body + c.Pick({".", "!", ", thanks."});
  if (style == "kindly") return "Kindly " + body + ".";
  if (style == "like") return "I'd like you to " + body + ", thank you.";
  if (style == "terse") return body + " please";
  return Capitalized(body) + ".";
}

}  // namespace spatialcot::vlm
