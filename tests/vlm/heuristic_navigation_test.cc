// The heuristic's navigation reasoning (PlanNavigation, heuristic_navigation.cc) on constructed
// views: what it chooses and what its rationale says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "spatialcot/core/random.h"
#include "spatialcot/vlm/heuristic.h"
#include "spatialcot/vlm/parse.h"

namespace spatialcot::vlm {
namespace {

Result<ReasonerOutput> Ask(const NavigationView& view, bool with_rationale = true,
                           std::vector<std::string> history = {},
                           const HeuristicOptions& options = {}) {
  ReasonerInput in;
  in.kind = TaskKind::kNavigation;
  in.instruction = "Find the " + view.target_object + ".";
  in.navigation = &view;
  in.with_rationale = with_rationale;
  in.history = std::move(history);
  return MakeHeuristicReasoner(options)->Propose(in);
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The robot stands in the kitchen, which it has explored, looking for an alarm clock (a bedroom
// object): a near frontier inside the kitchen, a farther one towards a bedroom.
NavigationView KitchenView() {
  NavigationView v;
  v.target_object = "alarm clock";
  v.current_room_type = "Kitchen";
  v.rooms_visited = {"Kitchen"};
  v.regions = {{"Kitchen", {0.5, 0.9}, true, 0.8, true}};
  NavigationView::Frontier near_kitchen;
  near_kitchen.point_norm = {0.30, 0.72};
  near_kitchen.room_type = "Kitchen";
  near_kitchen.size_m = 2.0;
  near_kitchen.distance_m = 1.2;
  near_kitchen.bearing_rad = 0.4;
  NavigationView::Frontier far_bedroom;
  far_bedroom.point_norm = {0.74, 0.55};
  far_bedroom.room_type = "Bedroom";
  far_bedroom.size_m = 1.5;
  far_bedroom.distance_m = 5.0;
  far_bedroom.bearing_rad = -0.3;
  v.frontiers = {near_kitchen, far_bedroom};
  v.visible_objects = {{"Fridge", {0.1, 0.4}}};
  v.looked_around_here = true;
  return v;
}

TEST(HeuristicNavigationPlan, GoesToAVisibleTargetFirst) {
  NavigationView v = KitchenView();
  v.visible_objects.push_back({"AlarmClock", {0.42, 0.51}});
  auto out = Ask(v);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->action, ActionKind::kGoTo);
  ASSERT_EQ(out->points.size(), 1u);
  EXPECT_NEAR(out->points[0].x(), 0.42, 1e-9);
  EXPECT_NEAR(out->points[0].y(), 0.51, 1e-9);
  EXPECT_TRUE(Has(out->thought, "I can see the alarm clock at (0.42, 0.51)")) << out->thought;
}

TEST(HeuristicNavigationPlan, FrontierTowardsTheLikelyRoomBeatsANearerOneInAnExploredKitchen) {
  const NavigationView v = KitchenView();
  auto plan = PlanNavigation(v);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_EQ(plan->action, ActionKind::kGoTo);
  ASSERT_TRUE(plan->chosen.has_value());
  EXPECT_EQ(plan->chosen->kind, NavigationPlaceKind::kFrontier);
  EXPECT_EQ(plan->chosen->index, 1);
  ASSERT_GE(plan->in_view.size(), 3u);  // two frontiers and the kitchen floor
  EXPECT_GT(plan->in_view[0].score, plan->in_view[1].score);
  auto out = Ask(v);
  ASSERT_TRUE(out.ok()) << out.status();
  std::cout << out->raw_text << "\n";  // the example of docs/vlm-heuristic.md
  ASSERT_EQ(out->points.size(), 1u);
  EXPECT_NEAR(out->points[0].x(), 0.74, 1e-9);
  EXPECT_NEAR(out->points[0].y(), 0.55, 1e-9);
  // The rationale: the target's likely room, where the robot is, the chosen place, the loser.
  EXPECT_TRUE(Has(out->thought, "The alarm clock is usually in a bedroom")) << out->thought;
  EXPECT_TRUE(Has(out->thought, "I am in the kitchen, which I have explored")) << out->thought;
  EXPECT_TRUE(Has(out->thought,
                  "the frontier on the right (1.5 m wide, 5.0 m away) leads into "
                  "the bedroom"))
      << out->thought;
  EXPECT_TRUE(Has(out->thought, "so I go to (0.74, 0.55) to find the alarm clock."))
      << out->thought;
  EXPECT_TRUE(
      Has(out->thought,
          "The frontier on the left is nearer (1.2 m), but I have already explored the kitchen."))
      << out->thought;
  EXPECT_TRUE(Has(out->raw_text, "Action: I should go to (0.74, 0.55) to find the alarm clock."));

  // Without the kitchen explored, the near kitchen frontier is still worse: alarm clocks are
  // rarely in kitchens.
  NavigationView fresh = v;
  fresh.rooms_visited.clear();
  auto unexplored = PlanNavigation(fresh);
  ASSERT_TRUE(unexplored.ok() && unexplored->chosen.has_value());
  EXPECT_EQ(unexplored->chosen->index, 1);
}

TEST(HeuristicNavigationPlan, ADoorToAnUnexploredRoomIsPreferredOverTheExploredKitchen) {
  NavigationView v = KitchenView();
  v.frontiers.resize(1);  // only the kitchen frontier
  NavigationView::Door door;
  door.point_norm = {0.21, 0.64};
  door.room_type_here = "Kitchen";
  door.distance_m = 3.0;
  door.bearing_rad = 0.5;
  v.doors = {door};
  auto out = Ask(v);
  ASSERT_TRUE(out.ok()) << out.status();
  std::cout << out->raw_text << "\n";  // the example of docs/vlm-heuristic.md
  EXPECT_EQ(out->action, ActionKind::kGoTo);
  EXPECT_NEAR(out->points[0].x(), 0.21, 1e-9);
  EXPECT_TRUE(Has(out->thought,
                  "the door on the left leads away from the kitchen to an "
                  "unexplored room, so I go to (0.21, 0.64) to find the alarm "
                  "clock."))
      << out->thought;
}

TEST(HeuristicNavigationPlan, NoCandidateTurnsTowardsTheRememberedFrontier) {
  NavigationView v;
  v.target_object = "bed";
  v.current_room_type = "Bathroom";
  v.rooms_visited = {"Bathroom"};
  v.regions = {{"Bathroom", {0.5, 0.5}, false}};  // a wall: nothing navigable
  v.looked_around_here = true;
  NavigationView::RememberedFrontier left, right_kitchen;
  left.bearing_rad = 2.0;
  left.distance_m = 3.0;
  left.size_m = 1.0;
  right_kitchen.bearing_rad = -1.0;
  right_kitchen.distance_m = 2.0;
  right_kitchen.room_type = "Bathroom";  // explored: less promising
  v.remembered_frontiers = {right_kitchen, left};
  auto out = Ask(v);
  ASSERT_TRUE(out.ok()) << out.status();
  std::cout << out->raw_text << "\n";  // the example of docs/vlm-heuristic.md
  EXPECT_EQ(out->action, ActionKind::kAdjustView);
  EXPECT_EQ(out->adjustment, ViewAdjustment::kTurnLeft);
  EXPECT_TRUE(out->points.empty());
  EXPECT_TRUE(Has(out->thought, "nothing navigable is in view")) << out->thought;
  EXPECT_TRUE(Has(out->thought, "3.0 m away on my left")) << out->thought;
  EXPECT_TRUE(Has(out->raw_text, "Action: I should turn left to find the bed.")) << out->raw_text;
  // Mirrored: to the right.
  v.remembered_frontiers[1].bearing_rad = -2.0;
  auto mirrored = Ask(v);
  ASSERT_TRUE(mirrored.ok());
  EXPECT_EQ(mirrored->adjustment, ViewAdjustment::kTurnRight);
}

TEST(HeuristicNavigationPlan, LooksAroundOnceWhenNothingIsKnownThenTries) {
  NavigationView v;
  v.target_object = "bed";
  v.regions = {{"Bathroom", {0.5, 0.5}, false}};
  auto first = Ask(v);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(first->adjustment, ViewAdjustment::kLookAround);
  auto first_plan = PlanNavigation(v);
  ASSERT_TRUE(first_plan.ok());
  EXPECT_FALSE(first_plan->chosen.has_value());
  // Right after a look around it does not look around again.
  auto second = Ask(v, true, {first->raw_text});
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_EQ(second->adjustment, ViewAdjustment::kTurnLeft);
  // An unpromising place in view after a look around: it goes there rather than spin.
  v.regions = {{"Bathroom", {0.4, 0.8}, true}};
  v.rooms_visited = {"Bathroom"};
  auto before = Ask(v);
  ASSERT_TRUE(before.ok());
  EXPECT_EQ(before->adjustment, ViewAdjustment::kLookAround) << before->raw_text;
  auto after = Ask(v, true, {before->raw_text});
  ASSERT_TRUE(after.ok());
  EXPECT_EQ(after->action, ActionKind::kGoTo);
  EXPECT_NEAR(after->points[0].x(), 0.4, 1e-9);
}

TEST(HeuristicNavigationPlan, TurnsTowardsARememberedTarget) {
  NavigationView v = KitchenView();
  v.remembered_objects = {{"Fridge", 2.0, 1.0}, {"AlarmClock", 4.0, -2.8}};
  auto out = Ask(v);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->adjustment, ViewAdjustment::kTurnRight);
  EXPECT_TRUE(Has(out->thought, "I saw the alarm clock earlier, 4.0 m away behind me on the right"))
      << out->thought;
  // Hidden ahead (a small bearing): turning would not show it; it goes on by the view.
  v.remembered_objects[1].bearing_rad = 0.2;
  auto ahead = Ask(v);
  ASSERT_TRUE(ahead.ok());
  EXPECT_EQ(ahead->action, ActionKind::kGoTo) << ahead->raw_text;
}

TEST(HeuristicNavigationPlan, DirectModeGivesTheSameChoiceWithoutAThought) {
  for (const NavigationView& v : {KitchenView(), [] {
                                    NavigationView w;
                                    w.target_object = "bed";
                                    w.remembered_frontiers = {{1.5, 2.0, "", 1.0}};
                                    return w;
                                  }()}) {
    auto cot = Ask(v, true);
    auto direct = Ask(v, false);
    ASSERT_TRUE(cot.ok() && direct.ok());
    EXPECT_EQ(direct->action, cot->action);
    EXPECT_EQ(direct->points, cot->points);
    EXPECT_EQ(direct->adjustment, cot->adjustment);
    EXPECT_TRUE(direct->thought.empty());
    EXPECT_FALSE(Has(direct->raw_text, "Thought"));
    EXPECT_FALSE(cot->thought.empty());
    // Deterministic: the same view gives the same text.
    auto again = Ask(v, true);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->raw_text, cot->raw_text);
  }
}

TEST(HeuristicNavigationPlan, LooksAroundOnceInARoomNotLookedAroundYet) {
  NavigationView v = KitchenView();
  v.looked_around_here = false;
  auto first = Ask(v);
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(first->adjustment, ViewAdjustment::kLookAround) << first->raw_text;
  EXPECT_TRUE(Has(first->thought, "I have not looked around the kitchen yet")) << first->thought;
  // Right after it (the planner may not know the room yet), and once it is known: go on.
  auto after = Ask(v, true, {first->raw_text});
  ASSERT_TRUE(after.ok());
  EXPECT_EQ(after->action, ActionKind::kGoTo) << after->raw_text;
  v.looked_around_here = true;
  auto known = PlanNavigation(v);
  ASSERT_TRUE(known.ok() && known->chosen.has_value());
  EXPECT_EQ(known->chosen->kind, NavigationPlaceKind::kFrontier);
  // Off by option.
  HeuristicOptions off;
  off.navigation.look_around_new_rooms = false;
  v.looked_around_here = false;
  auto no_look = Ask(v, true, {}, off);
  ASSERT_TRUE(no_look.ok());
  EXPECT_EQ(no_look->action, ActionKind::kGoTo);
}

// A sofa is rarely in a bedroom, but the bedroom's frontier may open onto another room: it is
// still worth going to, where the room's floor is not.
TEST(HeuristicNavigationPlan, AFrontierInAnUnlikelyRoomStillLeadsOn) {
  NavigationView v;
  v.target_object = "sofa";
  v.current_room_type = "Bedroom";
  v.looked_around_here = true;
  v.regions = {{"Bedroom", {0.5, 0.9}, true, 1.0, false}};
  NavigationView::Frontier f;
  f.point_norm = {0.7, 0.5};
  f.room_type = "Bedroom";
  f.size_m = 1.2;
  f.distance_m = 2.5;
  f.bearing_rad = -0.3;
  v.frontiers = {f};
  auto plan = PlanNavigation(v);
  ASSERT_TRUE(plan.ok()) << plan.status();
  ASSERT_TRUE(plan->chosen.has_value()) << plan->thought;
  EXPECT_EQ(plan->chosen->kind, NavigationPlaceKind::kFrontier) << plan->thought;
  // The room's own prior alone (share 0): nothing is promising, so it looks around.
  HeuristicOptions only_room;
  only_room.navigation.frontier_beyond_share = 0.0;
  auto alone = Ask(v, true, {}, only_room);
  ASSERT_TRUE(alone.ok());
  EXPECT_EQ(alone->adjustment, ViewAdjustment::kLookAround) << alone->raw_text;
}

// A much better frontier behind the robot is turned to even with a place in view.
TEST(HeuristicNavigationPlan, AMuchBetterRememberedFrontierIsTurnedTo) {
  NavigationView v = KitchenView();
  v.frontiers.resize(1);  // the near kitchen frontier only
  NavigationView::RememberedFrontier behind;
  behind.bearing_rad = 2.8;
  behind.distance_m = 2.0;
  behind.size_m = 2.0;
  behind.room_type = "Bedroom";
  v.remembered_frontiers = {behind};
  auto out = Ask(v);
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_EQ(out->adjustment, ViewAdjustment::kTurnLeft) << out->raw_text;
  EXPECT_TRUE(Has(out->thought,
                  "the frontier I remember 2.0 m away behind me on the left leads "
                  "to the bedroom"))
      << out->thought;
  // Never turned to: one hidden ahead.
  v.remembered_frontiers[0].bearing_rad = 0.3;
  auto ahead = Ask(v);
  ASSERT_TRUE(ahead.ok());
  EXPECT_EQ(ahead->action, ActionKind::kGoTo);
}

TEST(HeuristicNavigationPlan, ATargetWithoutPriorExploresByDistanceAndSize) {
  NavigationView v = KitchenView();
  v.target_object = "dishwasher";  // not in the ProcTHOR training houses
  v.rooms_visited.clear();
  v.frontiers[0].room_type = "";
  v.frontiers[1].room_type = "";
  auto plan = PlanNavigation(v);
  ASSERT_TRUE(plan.ok()) << plan.status();
  ASSERT_TRUE(plan->chosen.has_value());
  EXPECT_EQ(plan->chosen->kind, NavigationPlaceKind::kFrontier);
  EXPECT_EQ(plan->chosen->index, 0);  // nearer and larger
  EXPECT_TRUE(Has(plan->thought, "I have no prior for where a dishwasher usually is"))
      << plan->thought;
}

NavigationView RandomView(RandomGenerator& rng) {
  static const char* kRooms[] = {"", "Kitchen", "Bedroom", "Bathroom", "LivingRoom", "Garage"};
  static const char* kTargets[] = {"bed", "fridge", "alarm clock", "toilet", "sofa", "dishwasher"};
  auto room = [&] { return std::string(kRooms[rng.UniformInt(0, 5)]); };
  auto point = [&] { return Vector2(rng.Uniform(), rng.Uniform(0.3, 1.0)); };
  auto distance = [&] { return rng.Bernoulli(0.2) ? -1.0 : rng.Uniform(0.2, 9.0); };
  auto bearing = [&] { return rng.Uniform(-3.14, 3.14); };
  NavigationView v;
  v.target_object = kTargets[rng.UniformInt(0, 5)];
  v.current_room_type = room();
  for (int i = 0, n = static_cast<int>(rng.UniformInt(0, 3)); i < n; ++i)
    v.rooms_visited.push_back(room());
  for (int i = 0, n = static_cast<int>(rng.UniformInt(0, 4)); i < n; ++i)
    v.regions.push_back({room(), point(), rng.Bernoulli(0.7), distance(), rng.Bernoulli(0.3)});
  for (int i = 0, n = static_cast<int>(rng.UniformInt(0, 3)); i < n; ++i)
    v.frontiers.push_back({point(), room(), rng.Uniform(0.0, 4.0), distance(), bearing()});
  for (int i = 0, n = static_cast<int>(rng.UniformInt(0, 2)); i < n; ++i)
    v.doors.push_back({point(), room(), room(), distance(), bearing()});
  for (int i = 0, n = static_cast<int>(rng.UniformInt(0, 3)); i < n; ++i)
    v.remembered_frontiers.push_back({bearing(), distance(), room(), rng.Uniform(0.0, 3.0)});
  if (rng.Bernoulli(0.15)) v.remembered_objects.push_back({v.target_object, distance(), bearing()});
  if (rng.Bernoulli(0.15)) v.visible_objects.push_back({v.target_object, point()});
  v.looked_around_here = rng.Bernoulli(0.7);
  return v;
}

// Seeded random views: every answer parses, goes to a place of the view or turns, and the direct
// mode makes the same choice.
TEST(HeuristicNavigationPlan, RandomViewsGiveAnswersOfTheirOwnView) {
  RandomGenerator rng(20261218);
  int go = 0, turn = 0;
  for (int k = 0; k < 400; ++k) {
    const NavigationView v = RandomView(rng);
    auto cot = Ask(v, true);
    auto direct = Ask(v, false);
    ASSERT_TRUE(cot.ok() && direct.ok()) << k << ": " << cot.status() << direct.status();
    EXPECT_EQ(direct->action, cot->action) << k;
    EXPECT_EQ(direct->points, cot->points) << k;
    EXPECT_EQ(direct->adjustment, cot->adjustment) << k;
    if (cot->action == ActionKind::kAdjustView) {
      ++turn;
      ASSERT_TRUE(cot->adjustment.has_value());
      continue;
    }
    ++go;
    ASSERT_EQ(cot->action, ActionKind::kGoTo) << k;
    ASSERT_EQ(cot->points.size(), 1u);
    std::vector<Vector2> places;
    for (const auto& [type, p] : v.visible_objects) places.push_back(p);
    for (const auto& f : v.frontiers) places.push_back(f.point_norm);
    for (const auto& d : v.doors) places.push_back(d.point_norm);
    for (const auto& r : v.regions)
      if (r.navigable) places.push_back(r.point_norm);
    const bool of_view = std::any_of(places.begin(), places.end(), [&](const Vector2& p) {
      return (p - cot->points[0]).cwiseAbs().maxCoeff() <= 0.005 + 1e-9;
    });
    EXPECT_TRUE(of_view) << k << ": " << cot->raw_text;
    if (!v.visible_objects.empty()) {
      EXPECT_LE((v.visible_objects[0].second - cot->points[0]).cwiseAbs().maxCoeff(), 0.0051);
    }
  }
  std::cout << "random views: " << go << " go-to answers, " << turn << " view adjustments\n";
  EXPECT_GT(go, 100);
  EXPECT_GT(turn, 20);
}

TEST(HeuristicNavigationPlan, OptionsAreValidated) {
  HeuristicOptions o;
  o.navigation.explored_room_factor = 1.5;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(Has(e.what(), "explored_room_factor")) << e.what();
  }
  o = {};
  o.navigation.distance_scale_m = 0.0;
  EXPECT_THROW(MakeHeuristicReasoner(o), std::invalid_argument);
  o = {};
  o.navigation.region_factor = 0.0;
  EXPECT_THROW((void)PlanNavigation(KitchenView(), o), std::invalid_argument);
  NavigationView empty;
  EXPECT_EQ(PlanNavigation(empty).status().code(), StatusCode::kInvalidArgument);
  NavigationView nan = KitchenView();
  nan.frontiers[1].distance_m = std::nan("");
  const auto refused = PlanNavigation(nan);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(Has(refused.status().message(), "frontiers[1]")) << refused.status();
}

}  // namespace
}  // namespace spatialcot::vlm
