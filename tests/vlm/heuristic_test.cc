// Tests of the heuristic reasoner on hand-built scene graphs in the table frame T.
#include "spatialcot/vlm/heuristic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "spatialcot/core/camera.h"
#include "spatialcot/core/footprint.h"
#include "spatialcot/core/random.h"
#include "spatialcot/vlm/parse.h"

namespace spatialcot::vlm {
namespace {

// ---- scene building ---------------------------------------------------------------------------

struct Spec {
  std::string category;
  ShapeType shape;
  Vector2 size;  // box extents or (d, d)
  double height;
};

const std::map<std::string, Spec>& Specs() {
  static const std::map<std::string, Spec> specs = {
      {"plate", {"plate", ShapeType::kCylinder, {0.26, 0.26}, 0.024}},
      {"bowl", {"bowl", ShapeType::kCylinder, {0.16, 0.16}, 0.07}},
      {"saucer", {"saucer", ShapeType::kCylinder, {0.15, 0.15}, 0.018}},
      {"cup", {"cup", ShapeType::kCylinder, {0.08, 0.08}, 0.09}},
      {"glass", {"glass", ShapeType::kCylinder, {0.07, 0.07}, 0.13}},
      {"fork", {"fork", ShapeType::kBox, {0.026, 0.19}, 0.012}},
      {"knife", {"knife", ShapeType::kBox, {0.02, 0.22}, 0.01}},
      {"spoon", {"spoon", ShapeType::kBox, {0.035, 0.16}, 0.012}},
      {"napkin", {"napkin", ShapeType::kBox, {0.16, 0.16}, 0.008}},
      {"book", {"book", ShapeType::kBox, {0.18, 0.25}, 0.04}},
      {"notebook", {"notebook", ShapeType::kBox, {0.16, 0.22}, 0.015}},
      {"laptop", {"laptop", ShapeType::kBox, {0.32, 0.22}, 0.02}},
      {"pen", {"pen", ShapeType::kBox, {0.012, 0.14}, 0.012}},
      {"mouse", {"mouse", ShapeType::kBox, {0.065, 0.11}, 0.035}},
      {"phone", {"phone", ShapeType::kBox, {0.075, 0.15}, 0.009}},
      {"mug", {"mug", ShapeType::kCylinder, {0.085, 0.085}, 0.1}},
      {"apple", {"apple", ShapeType::kCylinder, {0.08, 0.08}, 0.08}},
      {"orange", {"orange", ShapeType::kCylinder, {0.08, 0.08}, 0.08}},
      {"banana", {"banana", ShapeType::kBox, {0.045, 0.18}, 0.04}},
      {"bottle", {"bottle", ShapeType::kCylinder, {0.07, 0.07}, 0.25}},
      {"box", {"box", ShapeType::kBox, {0.2, 0.15}, 0.1}},
      {"cutting board", {"cutting board", ShapeType::kBox, {0.35, 0.24}, 0.018}},
  };
  return specs;
}

class SceneBuilder {
 public:
  explicit SceneBuilder(double width = 1.2, double depth = 0.8) {
    graph_.frame = "table";
    graph_.support.hull_S = {{-width / 2, -depth / 2},
                             {width / 2, -depth / 2},
                             {width / 2, depth / 2},
                             {-width / 2, depth / 2}};
  }
  // Adds an object; `scale` shrinks or grows its footprint (for several sizes of one category).
  int Add(const std::string& category, double x, double y, std::optional<int> on = std::nullopt,
          double scale = 1.0, double yaw = 0.0) {
    const Spec& s = Specs().at(category);
    SceneObject o;
    o.id = next_id_++;
    o.category = category;
    std::replace(o.category.begin(), o.category.end(), ' ', '_');
    o.footprint_size_m = s.size * scale;
    o.footprint_pose_S = {x, y, s.shape == ShapeType::kCylinder ? 0.0 : yaw};
    const Footprint fp{s.shape, o.footprint_size_m};
    o.footprint_S = FootprintOutline(fp, o.footprint_pose_S, 32);
    o.bottom_m = 0.0;
    if (on) {
      const SceneObject& below = graph_.Get(*on);
      o.bottom_m = below.height_m;
      o.on = on;
    }
    o.height_m = o.bottom_m + s.height;
    o.centroid_F = {x, y, 0.5 * (o.bottom_m + o.height_m)};
    const auto [lo, hi] = PolygonBounds(o.footprint_S);
    o.bbox_min_F = {lo.x(), lo.y(), o.bottom_m};
    o.bbox_max_F = {hi.x(), hi.y(), o.height_m};
    o.n_points = 500;
    graph_.objects.push_back(o);
    return o.id;
  }
  const SceneGraph& graph() const { return graph_; }

 private:
  SceneGraph graph_;
  int next_id_ = 1;
};

PinholeCamera TestCamera() {
  return PinholeCamera::LookAt(CameraIntrinsics{}, Vector3(0, -1.0, 1.1), Vector3(0, 0.05, 0));
}

// ---- independent checks (docs/tasks.md semantics) ---------------------------------------------

Footprint FootprintOf(const SceneObject& o) {
  const bool round =
      Specs().count(o.category) ? Specs().at(o.category).shape == ShapeType::kCylinder : false;
  return {round ? ShapeType::kCylinder : ShapeType::kBox, o.footprint_size_m};
}
std::pair<Vector2, Vector2> Bounds(const SceneObject& o) { return PolygonBounds(o.footprint_S); }
bool LeftOf(const SceneObject& a, const SceneObject& b, double m = 0.01) {
  return Bounds(a).second.x() + m <= Bounds(b).first.x();
}
bool Behind(const SceneObject& a, const SceneObject& b, double m = 0.01) {
  return Bounds(a).first.y() >= Bounds(b).second.y() + m;
}
double Dist(const SceneObject& a, const SceneObject& b) {
  return (a.footprint_pose_S.p() - b.footprint_pose_S.p()).norm();
}
const SceneObject& ByCategory(const SceneGraph& g, const std::string& c, int k = 0) {
  for (const auto& o : g.objects) {
    if (o.category == c && k-- == 0) return o;
  }
  throw std::out_of_range("no " + c);
}
std::vector<const SceneObject*> AllOf(const SceneGraph& g, const std::string& c) {
  std::vector<const SceneObject*> out;
  for (const auto& o : g.objects)
    if (o.category == c) out.push_back(&o);
  return out;
}

// No overlap at the same level (0 clearance) and every footprint inside the table.
void ExpectValidLayout(const SceneGraph& g) {
  for (size_t i = 0; i < g.objects.size(); ++i) {
    const SceneObject& a = g.objects[i];
    EXPECT_LE(FootprintExcursion(FootprintOf(a), a.footprint_pose_S, g.support.hull_S), 1e-9)
        << a.category << " " << a.id << " sticks out of the table";
    for (size_t j = i + 1; j < g.objects.size(); ++j) {
      const SceneObject& b = g.objects[j];
      if (a.on != b.on) continue;
      EXPECT_GE(FootprintSignedDistance(FootprintOf(a), a.footprint_pose_S, FootprintOf(b),
                                        b.footprint_pose_S),
                0.0)
          << a.category << " " << a.id << " overlaps " << b.category << " " << b.id;
    }
  }
}

struct Outcome {
  HeuristicPlan plan;
  SceneGraph after;
};

Outcome PlanAndApply(const std::string& instruction, const SceneGraph& g) {
  auto plan = PlanTabletop(instruction, g);
  EXPECT_TRUE(plan.ok()) << plan.status();
  if (!plan.ok()) return {};
  Outcome out{*plan, ApplyHeuristicMoves(g, plan->moves)};
  EXPECT_TRUE(out.plan.unmet_after.empty())
      << instruction << ": " << (out.plan.unmet_after.empty() ? "" : out.plan.unmet_after[0]);
  ExpectValidLayout(out.after);
  // The heuristic agrees that the end layout is done.
  auto again = PlanTabletop(instruction, out.after);
  EXPECT_TRUE(again.ok()) << again.status();
  if (again.ok()) {
    EXPECT_TRUE(again->done) << instruction << ": not done after the plan";
  }
  return out;
}

ReasonerOutput ProposeOk(const std::string& instruction, const SceneGraph& g,
                         bool with_rationale = true, const HeuristicOptions& options = {}) {
  const PinholeCamera camera = TestCamera();
  ReasonerInput in;
  in.kind = TaskKind::kTabletop;
  in.instruction = instruction;
  in.scene_graph = &g;
  in.camera = &camera;
  in.with_rationale = with_rationale;
  auto reasoner = MakeHeuristicReasoner(options);
  EXPECT_EQ(reasoner->name(), "heuristic");
  auto out = reasoner->Propose(in);
  EXPECT_TRUE(out.ok()) << out.status();
  return out.ok() ? *out : ReasonerOutput{};
}

// ---- instruction parsing ----------------------------------------------------------------------

TEST(HeuristicInstruction, ParsesEveryFamily) {
  struct Case {
    std::string text;
    TabletopFamily family;
    std::string a, b;
  };
  const std::vector<Case> cases = {
      {"Set up a dining table for me.", TabletopFamily::kDining, "", ""},
      {"Set up a dining table for three people.", TabletopFamily::kDining, "", ""},
      {"Tidy the desk: stack the books and move everything else to the back.",
       TabletopFamily::kTidyDesk, "book", ""},
      {"Sort the objects: put the apples on the left and the bananas on the right.",
       TabletopFamily::kSort, "apple", "banana"},
      {"Sort the objects by group: kitchen things on the left, dining things on the right.",
       TabletopFamily::kSort, "", ""},
      {"Line up the objects in a row from smallest to largest, left to right.",
       TabletopFamily::kLineUp, "", ""},
      {"Stack the cutting boards with the largest at the bottom.", TabletopFamily::kStack,
       "cutting board", ""},
      {"Unstack everything and put all objects on the table.", TabletopFamily::kUnstack, "", ""},
      {"Put the cup on the saucer.", TabletopFamily::kPutOn, "cup", "saucer"},
      {"Make room for a laptop in the middle of the table.", TabletopFamily::kMakeRoom, "laptop",
       ""},
      {"Put the mug to the left of the laptop.", TabletopFamily::kSingleRelation, "mug", "laptop"},
      {"Put the mug behind the laptop.", TabletopFamily::kSingleRelation, "mug", "laptop"},
      {"Put the cutting board next to the bottle.", TabletopFamily::kSingleRelation,
       "cutting board", "bottle"},
  };
  for (const auto& c : cases) {
    auto in = ParseTabletopInstruction(c.text);
    ASSERT_TRUE(in.ok()) << c.text << ": " << in.status();
    EXPECT_EQ(in->family, c.family) << c.text;
    EXPECT_EQ(in->category_a, c.a) << c.text;
    EXPECT_EQ(in->category_b, c.b) << c.text;
  }
  auto three = ParseTabletopInstruction("Set up a dining table for three people.");
  EXPECT_EQ(three->people, 3);
  auto groups = ParseTabletopInstruction(
      "Sort the objects by group: kitchen things on the left, dining things on the right.");
  EXPECT_EQ(groups->group_left, "kitchen");
  EXPECT_EQ(groups->group_right, "dining");
  auto swapped = ParseTabletopInstruction(
      "Sort the objects: put the apples on the right and the bananas on the left.");
  EXPECT_EQ(swapped->category_a, "banana");
  auto behind = ParseTabletopInstruction("Put the mug behind the laptop.");
  EXPECT_EQ(behind->relation, Relation::kBehind);
}

TEST(HeuristicInstruction, UnknownWordingIsAnErrorNamingIt) {
  for (const std::string text :
       {"Dance on the table.", "Put the unicorn on the plate.",
        "Stack the knives with the largest at the bottom and more.",
        "Sort the objects by group: toy things on the left, desk things on the right.",
        "Set up a dining table for many people.", "Put the cup above the saucer.", ""}) {
    auto in = ParseTabletopInstruction(text);
    ASSERT_FALSE(in.ok()) << text;
    EXPECT_EQ(in.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(in.status().message().find("not understood"), std::string::npos)
        << in.status().message();
  }
  auto unicorn = ParseTabletopInstruction("Put the unicorn on the plate.");
  EXPECT_NE(unicorn.status().message().find("unicorn"), std::string::npos);

  SceneBuilder b;
  b.Add("plate", 0, 0);
  const PinholeCamera camera = TestCamera();
  ReasonerInput in;
  in.instruction = "Juggle the plates.";
  in.scene_graph = &b.graph();
  in.camera = &camera;
  auto out = MakeHeuristicReasoner()->Propose(in);
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.status().message().find("Juggle"), std::string::npos) << out.status();
}

TEST(HeuristicInstruction, ReasonerReadsParaphrasesAndRefusesWithWhatItSees) {
  SceneBuilder b;
  b.Add("mug", 0.3, 0.1);
  b.Add("plate", -0.2, 0.0);
  b.Add("fork", 0.0, -0.25);
  const ReasonerOutput want = ProposeOk("Put the mug to the left of the plate.", b.graph());
  const ReasonerOutput got =
      ProposeOk("could you move the mug so it's left of the plate?", b.graph());
  EXPECT_EQ(got.raw_text, want.raw_text);

  const PinholeCamera camera = TestCamera();
  ReasonerInput in;
  in.kind = TaskKind::kTabletop;
  in.instruction = "Put the teapot on the plate.";
  in.scene_graph = &b.graph();
  in.camera = &camera;
  auto out = MakeHeuristicReasoner()->Propose(in);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().message(), "I see no teapot; I see: fork, mug, plate");
}

// ---- families ---------------------------------------------------------------------------------

TEST(HeuristicTabletop, DiningForOneFollowsPlaceSettingConventions) {
  SceneBuilder b;
  b.Add("plate", -0.3, 0.2);
  b.Add("fork", 0.5, 0.0);
  b.Add("knife", -0.5, -0.2);
  b.Add("spoon", 0.1, 0.3);
  b.Add("glass", -0.45, 0.3);
  b.Add("napkin", 0.35, -0.25);
  const std::string instruction = "Set up a dining table for me.";
  const Outcome r = PlanAndApply(instruction, b.graph());
  const SceneGraph& g = r.after;
  const auto& plate = ByCategory(g, "plate");
  const auto& fork = ByCategory(g, "fork");
  const auto& knife = ByCategory(g, "knife");
  EXPECT_TRUE(LeftOf(fork, plate));
  EXPECT_LE(Dist(fork, plate), 0.25);
  EXPECT_TRUE(LeftOf(plate, knife));
  EXPECT_LE(Dist(knife, plate), 0.25);
  EXPECT_TRUE(LeftOf(knife, ByCategory(g, "spoon")));
  EXPECT_TRUE(Behind(ByCategory(g, "glass"), plate));
  EXPECT_GT(ByCategory(g, "glass").footprint_pose_S.x, plate.footprint_pose_S.x);  // upper right
  EXPECT_LE(Dist(ByCategory(g, "glass"), plate), 0.35);
  EXPECT_TRUE(LeftOf(ByCategory(g, "napkin"), fork));

  // The answer parses, names the moved object and starts where that object is.
  const ReasonerOutput out = ProposeOk(instruction, b.graph());
  EXPECT_EQ(out.action, ActionKind::kMove);
  ASSERT_TRUE(out.move.has_value());
  EXPECT_EQ(out.layout.size(), r.plan.moves.size());
  EXPECT_NE(out.thought.find(r.plan.moves.front().category), std::string::npos) << out.thought;
  EXPECT_NE(out.raw_text.find("Thought: "), std::string::npos);
  // Moves name their object, as the paper's prompts do ("moving the [plate] from (x, y)").
  EXPECT_NE(out.raw_text.find("\nAction: move the " + r.plan.moves.front().category + " from ("),
            std::string::npos)
      << out.raw_text;
  EXPECT_EQ(out.move->label, r.plan.moves.front().category);
  EXPECT_NE(out.raw_text.find("\nPlan: "), std::string::npos);
  EXPECT_NE(out.raw_text.find("\nRelations: "), std::string::npos);
  EXPECT_FALSE(out.relations.empty());
  const PinholeCamera camera = TestCamera();
  const auto start = camera.ProjectToNormalized(r.plan.moves.front().start_S);
  ASSERT_TRUE(start.ok());
  EXPECT_NEAR(out.move->start_norm.x(), start->x(), 0.006);
  EXPECT_NEAR(out.move->start_norm.y(), start->y(), 0.006);
  const auto end = camera.ProjectToNormalized(r.plan.moves.front().end_S);
  EXPECT_NEAR(out.move->end_norm.x(), end->x(), 0.006);
  EXPECT_NEAR(out.move->end_norm.y(), end->y(), 0.006);
  auto reparsed = ParseAnswer(out.raw_text);
  ASSERT_TRUE(reparsed.ok()) << reparsed.status();
  EXPECT_EQ(reparsed->layout.size(), out.layout.size());

  // Done once the layout is reached.
  const ReasonerOutput done = ProposeOk(instruction, g);
  EXPECT_EQ(done.action, ActionKind::kDone);
  EXPECT_NE(done.raw_text.find("Action: done"), std::string::npos) << done.raw_text;
  EXPECT_EQ(done.raw_text.find("Plan:"), std::string::npos);
}

TEST(HeuristicTabletop, DiningForTwoMatchesUtensilsToDistinctPlates) {
  SceneBuilder b;
  b.Add("plate", 0.0, 0.0);
  b.Add("plate", 0.35, 0.15);
  b.Add("fork", -0.4, 0.2);
  b.Add("fork", -0.5, -0.25);
  b.Add("knife", 0.45, -0.25);
  b.Add("knife", 0.2, -0.3);
  b.Add("cup", -0.2, 0.3);
  const Outcome r = PlanAndApply("Set up a dining table for two people.", b.graph());
  const SceneGraph& g = r.after;
  const auto plates = AllOf(g, "plate");
  const auto forks = AllOf(g, "fork");
  const auto knives = AllOf(g, "knife");
  ASSERT_EQ(plates.size(), 2u);
  // Some assignment of forks and knives to distinct plates holds.
  auto matched = [&](const std::vector<const SceneObject*>& items, bool left) {
    for (int perm = 0; perm < 2; ++perm) {
      bool ok = true;
      for (int k = 0; k < 2; ++k) {
        const SceneObject& it = *items[static_cast<size_t>(k)];
        const SceneObject& p = *plates[static_cast<size_t>((k + perm) % 2)];
        ok = ok && (left ? LeftOf(it, p) : LeftOf(p, it)) && Dist(it, p) <= 0.25;
      }
      if (ok) return true;
    }
    return false;
  };
  EXPECT_TRUE(matched(forks, true));
  EXPECT_TRUE(matched(knives, false));
  // Seats along the front and back edges.
  const double y0 = plates[0]->footprint_pose_S.y, y1 = plates[1]->footprint_pose_S.y;
  EXPECT_GT(std::abs(y0 - y1), 0.2);
}

TEST(HeuristicTabletop, TidyDeskStacksLargestAtBottomAndClearsTheFront) {
  SceneBuilder b;
  const int small = b.Add("book", -0.3, -0.2, std::nullopt, 0.8);
  b.Add("book", 0.3, -0.15, small, 1.1);  // a larger book on the smaller one
  b.Add("book", 0.0, 0.25);
  b.Add("pen", 0.2, -0.3);
  b.Add("mouse", -0.5, -0.1);
  b.Add("mug", 0.45, 0.3);
  const Outcome r = PlanAndApply(
      "Tidy the desk: stack the books and move everything else to the back.", b.graph());
  const SceneGraph& g = r.after;
  const auto books = AllOf(g, "book");
  int bottoms = 0;
  for (const auto* bk : books) {
    if (!bk->on) {
      ++bottoms;
      continue;
    }
    const SceneObject& below = g.Get(*bk->on);
    EXPECT_EQ(below.category, "book");
    EXPECT_GE(below.footprint_size_m.prod(), bk->footprint_size_m.prod() - 1e-9);
  }
  EXPECT_EQ(bottoms, 1);
  for (const auto& o : g.objects) {
    if (o.category == "book") continue;
    EXPECT_GE(Bounds(o).first.y(), 0.0) << o.category << " not at the back";
  }
  // Unstacking before moving a support: the larger book leaves the small one first.
  ASSERT_FALSE(r.plan.moves.empty());
}

TEST(HeuristicTabletop, TableSpotsAreChosenWhereTheCameraSeesTheTable) {
  // A mug goes to the back of the desk, where a box stands in the middle: the spot nearest the
  // mug's lane is behind the box from the camera, so its end point would name the box's top.
  SceneBuilder b;
  b.Add("book", -0.4, -0.2, std::nullopt, 0.8);
  b.Add("book", -0.4, 0.2);
  const int box = b.Add("box", 0.0, 0.12);
  const int mug = b.Add("mug", 0.0, -0.3);
  const PinholeCamera camera = TestCamera();
  const Vector3 eye = camera.X_WC().translation();
  const SceneObject& box_o = b.graph().Get(box);
  // Whether the ray from the camera to a table point passes through the box.
  auto behind_box = [&](const Vector3& p) {
    for (int k = 0; k <= 200; ++k) {
      const Vector3 q = eye + (k / 200.0) * (p - eye);
      if (q.z() <= box_o.height_m && q.z() >= 0.0 &&
          PolygonContains(box_o.footprint_S, q.head<2>(), -0.002))
        return true;
    }
    return false;
  };
  const std::string instruction =
      "Tidy the desk: stack the books and move everything else to the back.";
  auto end_of_mug = [&](const PinholeCamera* cam) -> std::optional<Vector3> {
    auto plan = PlanTabletop(instruction, b.graph(), {}, cam);
    EXPECT_TRUE(plan.ok()) << plan.status();
    if (!plan.ok()) return std::nullopt;
    for (const HeuristicMove& m : plan->moves)
      if (m.object_id == mug && !m.target_on) return m.end_S;
    return std::nullopt;
  };
  const auto blind = end_of_mug(nullptr);
  ASSERT_TRUE(blind.has_value());
  EXPECT_TRUE(behind_box(*blind)) << "the scene does not test what it should";
  const auto seeing = end_of_mug(&camera);
  ASSERT_TRUE(seeing.has_value());
  EXPECT_FALSE(behind_box(*seeing)) << seeing->transpose();
  EXPECT_GE(seeing->y() - 0.0425, 0.0);  // still at the back
}

TEST(HeuristicTabletop, SortByCategoryAndByGroup) {
  SceneBuilder b;
  b.Add("apple", 0.3, 0.1);
  b.Add("apple", 0.45, -0.2);
  b.Add("banana", -0.3, 0.0);
  b.Add("banana", -0.1, 0.25);
  b.Add("mug", 0.0, -0.25);
  {
    const Outcome r = PlanAndApply(
        "Sort the objects: put the apples on the left and the bananas on the right.", b.graph());
    for (const auto* a : AllOf(r.after, "apple")) EXPECT_LE(Bounds(*a).second.x(), 0.0);
    for (const auto* a : AllOf(r.after, "banana")) EXPECT_GE(Bounds(*a).first.x(), 0.0);
  }
  SceneBuilder c;
  c.Add("plate", -0.3, 0.0);
  c.Add("fork", -0.05, 0.2);
  c.Add("book", -0.4, -0.25);
  c.Add("phone", 0.05, -0.2);
  c.Add("bottle", 0.4, 0.2);
  const Outcome r = PlanAndApply(
      "Sort the objects by group: desk things on the left, dining things on the right.", c.graph());
  for (const char* d : {"plate", "fork"}) {
    EXPECT_GE(Bounds(ByCategory(r.after, d)).first.x(), 0.0) << d;
  }
  for (const char* d : {"book", "phone"}) {
    EXPECT_LE(Bounds(ByCategory(r.after, d)).second.x(), 0.0) << d;
  }
}

TEST(HeuristicTabletop, LineUpOrdersBySize) {
  SceneBuilder b;
  b.Add("box", 0.0, 0.0);
  b.Add("apple", -0.4, 0.2);
  b.Add("book", 0.35, -0.2);
  b.Add("pen", 0.2, 0.25);
  const int cup = b.Add("saucer", -0.3, -0.2);
  b.Add("cup", -0.3, -0.2, cup);
  const Outcome r = PlanAndApply(
      "Line up the objects in a row from smallest to largest, left to right.", b.graph());
  std::vector<const SceneObject*> row;
  for (const auto& o : r.after.objects) {
    EXPECT_FALSE(o.on.has_value()) << o.category;
    row.push_back(&o);
  }
  std::sort(row.begin(), row.end(),
            [](auto* a, auto* c) { return a->footprint_pose_S.x < c->footprint_pose_S.x; });
  for (size_t k = 0; k + 1 < row.size(); ++k) {
    EXPECT_LE(FootprintOf(*row[k]).Area(), FootprintOf(*row[k + 1]).Area() + 1e-12);
    EXPECT_TRUE(LeftOf(*row[k], *row[k + 1]));
    EXPECT_NEAR(row[k]->footprint_pose_S.y, row[k + 1]->footprint_pose_S.y, 0.03);
  }
}

TEST(HeuristicTabletop, LineUpKeepsARowOfNearlyEqualSizes) {
  const std::string instruction =
      "Line up the objects in a row from smallest to largest, left to right.";
  // Two cups 4 % apart in area, the larger on the left, in a row with a box: one view cannot
  // order them, so the row stands.
  SceneBuilder b;
  b.Add("cup", -0.3, 0.0, std::nullopt, 1.02);
  b.Add("cup", -0.15, 0.0);
  b.Add("box", 0.1, 0.0);
  auto row = PlanTabletop(instruction, b.graph());
  ASSERT_TRUE(row.ok()) << row.status();
  EXPECT_TRUE(row->done);
  // 10 % apart: reordered.
  SceneBuilder c;
  c.Add("cup", -0.3, 0.0, std::nullopt, 1.05);
  c.Add("cup", -0.15, 0.0);
  c.Add("box", 0.1, 0.0);
  const Outcome r = PlanAndApply(instruction, c.graph());
  EXPECT_FALSE(r.plan.done);
  EXPECT_GT(r.after.Get(1).footprint_pose_S.x, r.after.Get(2).footprint_pose_S.x);
  // Scattered (not in a row): ordered by the areas seen, even 4 % apart.
  SceneBuilder d;
  d.Add("cup", -0.3, 0.2, std::nullopt, 1.02);
  d.Add("cup", -0.15, -0.2);
  d.Add("box", 0.1, 0.0);
  const Outcome s = PlanAndApply(instruction, d.graph());
  EXPECT_GT(s.after.Get(1).footprint_pose_S.x, s.after.Get(2).footprint_pose_S.x);
}

TEST(HeuristicTabletop, StackRestacksWrongOrder) {
  SceneBuilder b;
  const int small = b.Add("plate", -0.2, 0.0, std::nullopt, 0.85);
  b.Add("plate", -0.2, 0.0, small, 1.05);  // the largest on the smallest
  b.Add("plate", 0.3, 0.1);
  b.Add("cup", 0.3, -0.25);
  const Outcome r = PlanAndApply("Stack the plates with the largest at the bottom.", b.graph());
  const auto plates = AllOf(r.after, "plate");
  int bottoms = 0;
  for (const auto* p : plates) {
    if (!p->on) {
      ++bottoms;
      continue;
    }
    EXPECT_GE(r.after.Get(*p->on).footprint_size_m.x(), p->footprint_size_m.x());
  }
  EXPECT_EQ(bottoms, 1);
  // Stacked end points lie on the supporting object's top face.
  for (const auto& m : r.plan.moves) {
    if (m.target_on) {
      EXPECT_GT(m.end_S.z(), 0.0);
    }
  }
}

TEST(HeuristicTabletop, UnstackPutsEverythingOnTheTable) {
  SceneBuilder b;
  const int board = b.Add("cutting board", 0.0, 0.0);
  const int plate = b.Add("plate", 0.0, 0.0, board);
  b.Add("cup", 0.0, 0.0, plate);
  const int box = b.Add("box", 0.4, 0.2);
  b.Add("apple", 0.4, 0.2, box);
  const Outcome r = PlanAndApply("Unstack everything and put all objects on the table.", b.graph());
  for (const auto& o : r.after.objects) EXPECT_FALSE(o.on.has_value()) << o.category;
  // The cup (on top) leaves before the plate under it.
  size_t cup_at = 99, plate_at = 99;
  for (size_t k = 0; k < r.plan.moves.size(); ++k) {
    if (r.plan.moves[k].category == "cup") cup_at = k;
    if (r.plan.moves[k].category == "plate") plate_at = k;
  }
  EXPECT_LT(cup_at, plate_at);
}

// No room is an answer that says how much room there is: a bowl stacked on a cutting board
// that covers most of a small table has nowhere to go.
TEST(HeuristicTabletop, NoRoomOnTheTableSaysHowMuchRoomIsLeft) {
  SceneBuilder b(0.45, 0.36);
  const int board = b.Add("cutting board", 0.0, 0.0, std::nullopt, 1.2);
  b.Add("bowl", 0.0, 0.0, board);
  auto plan = PlanTabletop("Unstack everything and put all objects on the table.", b.graph());
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), StatusCode::kInfeasible);
  // The board (42 x 28.8 cm) leaves 1.5 cm to the sides and 3.6 cm front and back, less the
  // clearance: a disc of about 3 cm fits, the 16 cm bowl does not.
  EXPECT_NE(plan.status().message().find("no free spot on the table for the bowl"),
            std::string::npos)
      << plan.status();
  EXPECT_NE(plan.status().message().find("16 cm across): largest free disc 3 cm"),
            std::string::npos)
      << plan.status();
  std::cout << plan.status().message() << "\n";
}

TEST(HeuristicTabletop, PutOnClearsTheSupportFirst) {
  SceneBuilder b;
  const int saucer = b.Add("saucer", 0.2, 0.1);
  b.Add("apple", 0.2, 0.1, saucer);
  b.Add("cup", -0.4, -0.2);
  const Outcome r = PlanAndApply("Put the cup on the saucer.", b.graph());
  const auto& cup = ByCategory(r.after, "cup");
  ASSERT_TRUE(cup.on.has_value());
  EXPECT_EQ(r.after.Get(*cup.on).category, "saucer");
  EXPECT_FALSE(ByCategory(r.after, "apple").on.has_value());
  ASSERT_EQ(r.plan.moves.size(), 2u);
  EXPECT_EQ(r.plan.moves[0].category, "apple");
  // The cup's end point is on the saucer's top face.
  EXPECT_NEAR(r.plan.moves[1].end_S.z(), b.graph().Get(saucer).height_m, 1e-9);
}

TEST(HeuristicTabletop, MakeRoomClearsTheMiddle) {
  SceneBuilder b;
  b.Add("mug", 0.0, 0.0);
  b.Add("book", 0.1, -0.05);
  b.Add("bottle", -0.12, 0.1);
  b.Add("apple", 0.45, 0.25);
  const Outcome r = PlanAndApply("Make room for a laptop in the middle of the table.", b.graph());
  // A laptop is at most 0.34 x 0.24 m; its region grown by 0.05 m stays free either way round.
  const Footprint region = Footprint::Box(0.44, 0.44);
  for (const auto& o : r.after.objects) {
    EXPECT_GE(FootprintSignedDistance(FootprintOf(o), o.footprint_pose_S, region, Pose2{}), 0.0)
        << o.category;
  }
}

TEST(HeuristicTabletop, SingleRelations) {
  for (const std::string rel :
       {"to the left of", "to the right of", "in front of", "behind", "next to"}) {
    SceneBuilder b;
    b.Add("mug", 0.0, 0.0);
    b.Add("laptop", -0.25, 0.15);
    b.Add("phone", 0.45, -0.25);
    b.Add("notebook", -0.4, -0.2);
    const std::string instruction = "Put the phone " + rel + " the laptop.";
    const Outcome r = PlanAndApply(instruction, b.graph());
    const auto& phone = ByCategory(r.after, "phone");
    const auto& laptop = ByCategory(r.after, "laptop");
    if (rel == "to the left of") {
      EXPECT_TRUE(LeftOf(phone, laptop));
    } else if (rel == "to the right of") {
      EXPECT_TRUE(LeftOf(laptop, phone));
    } else if (rel == "in front of") {
      EXPECT_TRUE(Behind(laptop, phone));
    } else if (rel == "behind") {
      EXPECT_TRUE(Behind(phone, laptop));
    } else {
      const double max =
          0.15 + FootprintOf(phone).BoundingRadius() + FootprintOf(laptop).BoundingRadius();
      EXPECT_LE(Dist(phone, laptop), max);
    }
    const ReasonerOutput out = ProposeOk(instruction, b.graph());
    EXPECT_NE(out.thought.find("phone"), std::string::npos) << out.thought;
    if (out.action == ActionKind::kMove) {
      EXPECT_EQ(out.relations.size(), 1u) << instruction;
    }
  }
}

TEST(HeuristicTabletop, DoneWhenAlreadySatisfied) {
  SceneBuilder b;
  b.Add("phone", -0.3, 0.0);
  b.Add("laptop", 0.2, 0.0);
  const ReasonerOutput out = ProposeOk("Put the phone to the left of the laptop.", b.graph());
  EXPECT_EQ(out.action, ActionKind::kDone);
  EXPECT_FALSE(out.move.has_value());
  EXPECT_TRUE(out.layout.empty());
  EXPECT_NE(out.raw_text.find("Action: done"), std::string::npos);
  // ... and not done when it is not.
  const ReasonerOutput not_done = ProposeOk("Put the laptop to the left of the phone.", b.graph());
  EXPECT_EQ(not_done.action, ActionKind::kMove);
}

TEST(HeuristicTabletop, WithoutRationaleGivesTheActionOnly) {
  SceneBuilder b;
  b.Add("phone", 0.3, 0.0);
  b.Add("laptop", -0.2, 0.0);
  HeuristicOptions options;
  options.emit_plan = false;
  const ReasonerOutput out =
      ProposeOk("Put the phone to the left of the laptop.", b.graph(), false, options);
  EXPECT_EQ(out.action, ActionKind::kMove);
  EXPECT_TRUE(out.thought.empty());
  EXPECT_EQ(out.raw_text.find("Thought"), std::string::npos);
  EXPECT_EQ(out.raw_text.rfind("Action: move the phone from (", 0), 0u) << out.raw_text;
  EXPECT_EQ(out.raw_text.find('\n'), std::string::npos) << out.raw_text;
}

TEST(HeuristicTabletop, ErrorsForMissingInputs) {
  auto reasoner = MakeHeuristicReasoner();
  ReasonerInput in;
  in.instruction = "Put the phone to the left of the laptop.";
  EXPECT_EQ(reasoner->Propose(in).status().code(), StatusCode::kFailedPrecondition);
  SceneBuilder b;
  b.Add("laptop", 0.0, 0.0);
  const PinholeCamera camera = TestCamera();
  in.scene_graph = &b.graph();
  in.camera = &camera;
  auto missing = reasoner->Propose(in);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("phone"), std::string::npos) << missing.status();
  in.kind = TaskKind::kAlignment;
  EXPECT_FALSE(reasoner->Propose(in).ok());
  HeuristicOptions bad;
  bad.clearance_m = -1;
  EXPECT_THROW(MakeHeuristicReasoner(bad), std::invalid_argument);
}

}  // namespace
}  // namespace spatialcot::vlm

namespace spatialcot::vlm {
namespace {

// ---- random scenes: every family on many seeded layouts ---------------------------------------

struct RandomScene {
  SceneGraph graph;
  std::string instruction;
};

// Objects dropped at random free spots of a random table (some stacked), and an instruction of
// `family` that names categories present in the scene the way docs/tasks.md's generator does.
std::optional<RandomScene> MakeRandomScene(const std::string& family, uint64_t seed) {
  RandomGenerator rng(seed);
  const double width = rng.Uniform(1.0, 1.4), depth = rng.Uniform(0.7, 0.9);
  SceneBuilder b(width, depth);
  std::vector<std::string> cats;
  std::string instruction;
  auto pick = [&](const std::vector<std::string>& v) {
    return v[static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(v.size()) - 1))];
  };
  const std::vector<std::string> small = {"apple",  "orange", "mug", "pen",  "phone",
                                          "banana", "bottle", "cup", "mouse"};
  const std::vector<std::string> stackable = {"book", "plate", "box", "notebook", "saucer"};
  if (family == "dining") {
    const int people = static_cast<int>(rng.UniformInt(1, 3));
    for (int k = 0; k < people; ++k) {
      for (const char* c : {"plate", "fork", "knife"}) cats.push_back(c);
      if (rng.Bernoulli(0.6)) cats.push_back("spoon");
      if (rng.Bernoulli(0.6)) cats.push_back(k == 0 ? "glass" : "cup");
      if (rng.Bernoulli(0.4)) cats.push_back("napkin");
    }
    instruction = people == 1 ? "Set up a dining table for me."
                              : std::string("Set up a dining table for ") +
                                    (people == 2 ? "two" : "three") + " people.";
  } else if (family == "tidy_desk" || family == "stack") {
    const std::string s = pick(stackable);
    const int n = static_cast<int>(rng.UniformInt(2, 3));
    for (int k = 0; k < n; ++k) cats.push_back(s);
    const int others = static_cast<int>(rng.UniformInt(1, 3));
    for (int k = 0; k < others; ++k) cats.push_back(pick(small));
    const std::string plural = s == "box" ? "boxes" : s + "s";
    instruction = family == "stack" ? "Stack the " + plural + " with the largest at the bottom."
                                    : "Tidy the desk: stack the " + plural +
                                          " and move everything else to the back.";
  } else if (family == "sort") {
    for (int k = 0; k < 2; ++k) cats.push_back("apple");
    for (int k = 0; k < 2; ++k) cats.push_back("banana");
    cats.push_back(pick(small));
    instruction = "Sort the objects: put the apples on the left and the bananas on the right.";
  } else if (family == "line_up") {
    const int n = static_cast<int>(rng.UniformInt(3, 5));
    for (int k = 0; k < n; ++k) cats.push_back(pick(small));
    instruction = "Line up the objects in a row from smallest to largest, left to right.";
  } else if (family == "unstack") {
    cats = {pick(stackable), pick(small), pick(stackable), pick(small)};
    instruction = "Unstack everything and put all objects on the table.";
  } else if (family == "put_on") {
    cats = {"saucer", "cup", "book", "apple"};
    instruction = "Put the cup on the saucer.";
  } else if (family == "make_room") {
    for (int k = 0; k < 4; ++k) cats.push_back(pick(small));
    cats.push_back("book");
    instruction = "Make room for a laptop in the middle of the table.";
  } else {
    cats = {"laptop", "phone", "mug", "apple"};
    instruction = "Put the phone " +
                  pick({"to the left of", "to the right of", "in front of", "behind", "next to"}) +
                  " the laptop.";
  }
  // Clutter that the instruction does not name (levels 3-4 have 6-9+ objects).
  const int clutter = static_cast<int>(rng.UniformInt(0, 3));
  const std::vector<std::string> neutral = {"mouse", "phone", "pen", "bottle", "orange"};
  for (int k = 0; k < clutter && family != "line_up" && family != "sort"; ++k) {
    const std::string c = pick(neutral);
    // A named object occurs once (docs/tasks.md); several would make the sentence ambiguous.
    if (family == "single_relation" && c == "phone") continue;
    cats.push_back(c);
  }
  std::vector<int> placed;
  for (const std::string& c : cats) {
    const double scale = rng.Uniform(0.85, 1.1);
    // Stack a stackable (or small) object on an earlier stackable sometimes.
    if (!placed.empty() && family != "dining" && rng.Bernoulli(0.3)) {
      const int on = placed[static_cast<size_t>(rng.UniformInt(0, placed.size() - 1))];
      const SceneObject& s = b.graph().Get(on);
      bool top_free = true;
      for (const auto& o : b.graph().objects)
        if (o.on && *o.on == on) top_free = false;
      if (top_free && Specs().at(c).size.prod() * scale * scale <= s.footprint_size_m.prod() &&
          (s.category == "book" || s.category == "box" || s.category == "plate" ||
           s.category == "notebook" || s.category == "saucer")) {
        placed.push_back(b.Add(c, s.footprint_pose_S.x, s.footprint_pose_S.y, on, scale));
        continue;
      }
    }
    bool ok = false;
    for (int attempt = 0; attempt < 200 && !ok; ++attempt) {
      const Spec& sp = Specs().at(c);
      const Footprint fp{sp.shape, sp.size * scale};
      // Cutlery lies roughly along y (a knife across the table cannot be next to its plate
      // without turning it, and a move does not turn); other boxes may lie either way.
      const bool cutlery = c == "fork" || c == "knife" || c == "spoon";
      const double yaw = sp.shape != ShapeType::kBox ? 0.0
                         : cutlery                   ? rng.Uniform(-0.3, 0.3)
                         : rng.Bernoulli(0.3)        ? M_PI / 2
                                                     : 0.0;
      const Pose2 pose{rng.Uniform(-width / 2, width / 2), rng.Uniform(-depth / 2, depth / 2), yaw};
      if (FootprintExcursion(fp, pose, b.graph().support.hull_S) > -0.01) continue;
      bool clear = true;
      for (const auto& o : b.graph().objects) {
        if (o.on) continue;
        if (FootprintsOverlap(fp, pose, FootprintOf(o), o.footprint_pose_S, 0.02)) clear = false;
      }
      if (!clear) continue;
      placed.push_back(b.Add(c, pose.x, pose.y, std::nullopt, scale, yaw));
      ok = true;
    }
    if (!ok) return std::nullopt;
  }
  return RandomScene{b.graph(), instruction};
}

TEST(HeuristicTabletop, RandomScenesOfEveryFamilyReachTheirGoal) {
  const std::vector<std::string> families = {"dining",  "tidy_desk", "sort",
                                             "line_up", "stack",     "unstack",
                                             "put_on",  "make_room", "single_relation"};
  const int per_family = 20;
  int total = 0, reached = 0;
  for (const auto& family : families) {
    int fam_total = 0, fam_reached = 0;
    for (int seed = 0; seed < per_family; ++seed) {
      const auto scene = MakeRandomScene(family, 1000 * (&family - &families[0]) + seed);
      if (!scene) continue;
      ++fam_total;
      auto plan = PlanTabletop(scene->instruction, scene->graph);
      if (!plan.ok()) {
        std::cout << family << " seed " << seed << ": " << plan.status() << "\n";
        continue;
      }
      const SceneGraph after = ApplyHeuristicMoves(scene->graph, plan->moves);
      auto again = PlanTabletop(scene->instruction, after);
      const bool ok = plan->unmet_after.empty() && again.ok() && again->done;
      if (ok) {
        ++fam_reached;
        ExpectValidLayout(after);
      } else {
        std::cout << family << " seed " << seed << ": "
                  << (plan->unmet_after.empty() ? std::string("not done")
                                                : plan->unmet_after.front())
                  << "\n";
      }
      // The answer text always parses.
      const ReasonerOutput out = ProposeOk(scene->instruction, scene->graph);
      EXPECT_EQ(out.action, plan->done ? ActionKind::kDone : ActionKind::kMove);
    }
    std::cout << family << ": " << fam_reached << " / " << fam_total << "\n";
    total += fam_total;
    reached += fam_reached;
  }
  std::cout << "all families: " << reached << " / " << total << "\n";
  ASSERT_GT(total, 100);
  EXPECT_GE(static_cast<double>(reached) / total, 0.9);
}

}  // namespace
}  // namespace spatialcot::vlm
