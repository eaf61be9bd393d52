// The heuristic's navigation reasoning (PlanNavigation, heuristic.h): room priors read against
// the frontiers, doors and regions in view and what the robot's map remembers, and a rationale
// written from those facts. docs/vlm-heuristic.md, "Navigation", describes the rules.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "spatialcot/core/coord_text.h"
#include "spatialcot/vlm/heuristic.h"
#include "spatialcot/vlm/heuristic_room_priors.h"
#include "spatialcot/vlm/parse.h"

namespace spatialcot::vlm {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Wording only: an image point left of 0.4 is "on the left", right of 0.6 "on the right"; a
// bearing within 30 degrees of the heading is "ahead", beyond 150 degrees "behind me".
constexpr double kImageSideBand = 0.1;
constexpr double kAheadRad = kPi / 6.0;
constexpr double kBehindRad = 5.0 * kPi / 6.0;

// "LivingRoom" -> "living room".
std::string RoomWords(const std::string& type) {
  std::string out;
  for (size_t i = 0; i < type.size(); ++i) {
    const char c = type[i];
    if (c == '_') {
      out.push_back(' ');
      continue;
    }
    if (std::isupper(static_cast<unsigned char>(c)) && i > 0 && !out.empty() && out.back() != ' ') {
      out.push_back(' ');
    }
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

std::string Percent(double p) {
  if (p > 0.0 && p < 0.005) return "under 1%";
  std::ostringstream os;
  os << static_cast<int>(std::lround(100.0 * p)) << "%";
  return os.str();
}

std::string Metres(double d) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  os << d << " m";
  return os.str();
}

std::string WithArticle(const std::string& words) {
  const bool vowel = !words.empty() && std::string("aeiou").find(words[0]) != std::string::npos;
  return (vowel ? "an " : "a ") + words;
}

std::string ImageSide(const Vector2& p_norm) {
  if (p_norm.x() < 0.5 - kImageSideBand) return "on the left";
  if (p_norm.x() > 0.5 + kImageSideBand) return "on the right";
  return "ahead";
}

std::string BearingSide(double bearing_rad) {
  const double a = std::abs(bearing_rad);
  if (a <= kAheadRad) return "ahead of me";
  if (a >= kBehindRad) return bearing_rad > 0 ? "behind me on the left" : "behind me on the right";
  return bearing_rad > 0 ? "on my left" : "on my right";
}

ViewAdjustment TurnTowards(double bearing_rad) {
  return bearing_rad > 0 ? ViewAdjustment::kTurnLeft : ViewAdjustment::kTurnRight;
}

// What every scoring step needs.
struct Context {
  const NavigationView& view;
  const RoomPriors& priors;
  const NavigationHeuristicOptions& o;
  std::string key;                 // the target's canonical type
  bool known_target = false;       // the priors have the target type
  std::set<std::string> explored;  // canonical room types already explored
  double unknown_prior = 0.5;      // the prior of a room whose type is unknown
  // The previous answer's view adjustment, if it was one: no look around right after one, and
  // a remembered frontier is not turned to the other way right after a turn (a 90-degree turn
  // from one frontier and back to another looped).
  std::optional<ViewAdjustment> last_adjustment;
};

bool JustLookedAround(const Context& c) {
  return c.last_adjustment == ViewAdjustment::kLookAround;
}

// The previous answer's turn (left or right), if it was one.
std::optional<ViewAdjustment> LastTurn(const Context& c) {
  if (c.last_adjustment == ViewAdjustment::kTurnLeft ||
      c.last_adjustment == ViewAdjustment::kTurnRight) {
    return c.last_adjustment;
  }
  return std::nullopt;
}

bool IsExplored(const Context& c, const std::string& room_type) {
  return !room_type.empty() && c.explored.count(CanonicalTypeName(room_type)) > 0;
}

double PriorOf(const Context& c, const std::string& room_type) {
  if (!c.known_target) return 0.5;  // no information: every room alike
  if (room_type.empty()) return c.unknown_prior;
  return c.priors.Probability(c.view.target_object, room_type);
}

// An unknown room is one of the room types not explored yet (all of them when every type is).
double UnknownRoomPrior(const Context& c) {
  if (!c.known_target) return 0.5;
  double sum = 0.0, all = 0.0;
  int n = 0, n_all = 0;
  for (const std::string& r : c.priors.RoomTypes()) {
    const double p = c.priors.Probability(c.view.target_object, r);
    all += p;
    ++n_all;
    if (c.explored.count(CanonicalTypeName(r))) continue;
    sum += p;
    ++n;
  }
  if (n > 0) return sum / n;
  return n_all > 0 ? all / n_all : 0.5;
}

double DistanceFactor(const NavigationHeuristicOptions& o, double distance_m) {
  const double d = distance_m < 0 ? o.distance_scale_m : distance_m;
  return 1.0 / (1.0 + d / o.distance_scale_m);
}

double SizeFactor(const NavigationHeuristicOptions& o, double size_m) {
  const double s = size_m > 0 ? size_m : o.frontier_size_scale_m;
  return s / (s + o.frontier_size_scale_m);
}

NavigationCandidate Scored(const Context& c, NavigationPlaceKind kind, int index,
                           const std::string& leads_to, double kind_factor, double distance_m,
                           double size_factor, bool explored_place) {
  NavigationCandidate n;
  n.kind = kind;
  n.index = index;
  n.leads_to = leads_to;
  n.prior = PriorOf(c, leads_to);
  n.effective_prior = n.prior * (IsExplored(c, leads_to) ? c.o.explored_room_factor : 1.0) *
                      (explored_place ? c.o.explored_place_factor : 1.0);
  const bool frontier =
      kind == NavigationPlaceKind::kFrontier || kind == NavigationPlaceKind::kRememberedFrontier;
  if (frontier && !leads_to.empty()) {
    const double share = c.o.frontier_beyond_share;
    n.effective_prior = (1.0 - share) * n.effective_prior + share * c.unknown_prior;
  }
  n.score = n.effective_prior * kind_factor * DistanceFactor(c.o, distance_m) * size_factor;
  return n;
}

Vector2 PointOf(const NavigationView& v, const NavigationCandidate& n) {
  switch (n.kind) {
    case NavigationPlaceKind::kFrontier:
      return v.frontiers[static_cast<size_t>(n.index)].point_norm;
    case NavigationPlaceKind::kDoor:
      return v.doors[static_cast<size_t>(n.index)].point_norm;
    case NavigationPlaceKind::kRegion:
      return v.regions[static_cast<size_t>(n.index)].point_norm;
    case NavigationPlaceKind::kVisibleTarget:
      return v.visible_objects[static_cast<size_t>(n.index)].second;
    default:
      return Vector2(0.5, 0.5);
  }
}

double DistanceOf(const NavigationView& v, const NavigationCandidate& n) {
  switch (n.kind) {
    case NavigationPlaceKind::kFrontier:
      return v.frontiers[static_cast<size_t>(n.index)].distance_m;
    case NavigationPlaceKind::kDoor:
      return v.doors[static_cast<size_t>(n.index)].distance_m;
    case NavigationPlaceKind::kRegion:
      return v.regions[static_cast<size_t>(n.index)].distance_m;
    case NavigationPlaceKind::kRememberedFrontier:
      return v.remembered_frontiers[static_cast<size_t>(n.index)].distance_m;
    case NavigationPlaceKind::kRememberedTarget:
      return v.remembered_objects[static_cast<size_t>(n.index)].distance_m;
    default:
      return -1.0;
  }
}

// Every frontier, door and navigable region in view, best first. Ties: the point higher in the
// image (farther away: it explores more), then the view's order.
std::vector<NavigationCandidate> ScoreInView(const Context& c) {
  const NavigationView& v = c.view;
  std::vector<NavigationCandidate> out;
  for (size_t i = 0; i < v.frontiers.size(); ++i) {
    const auto& f = v.frontiers[i];
    out.push_back(Scored(c, NavigationPlaceKind::kFrontier, static_cast<int>(i), f.room_type,
                         c.o.frontier_factor, f.distance_m, SizeFactor(c.o, f.size_m), false));
  }
  for (size_t i = 0; i < v.doors.size(); ++i) {
    const auto& d = v.doors[i];
    out.push_back(Scored(c, NavigationPlaceKind::kDoor, static_cast<int>(i), d.room_type_beyond,
                         c.o.door_factor, d.distance_m, 1.0, false));
  }
  for (size_t i = 0; i < v.regions.size(); ++i) {
    const auto& r = v.regions[i];
    if (!r.navigable) continue;
    out.push_back(Scored(c, NavigationPlaceKind::kRegion, static_cast<int>(i), r.room_type,
                         c.o.region_factor, r.distance_m, 1.0, r.explored));
  }
  std::stable_sort(out.begin(), out.end(), [&](const auto& a, const auto& b) {
    if (std::abs(a.score - b.score) > 1e-12) return a.score > b.score;
    return PointOf(v, a).y() < PointOf(v, b).y() - 1e-12;
  });
  return out;
}

std::optional<NavigationCandidate> BestRememberedFrontier(const Context& c) {
  std::optional<NavigationCandidate> best;
  for (size_t i = 0; i < c.view.remembered_frontiers.size(); ++i) {
    const auto& f = c.view.remembered_frontiers[i];
    if (std::abs(f.bearing_rad) < c.o.min_turn_bearing_rad) continue;  // ahead, hidden
    const ViewAdjustment turn = TurnTowards(f.bearing_rad);
    if (const auto last = LastTurn(c); last && *last != turn) continue;  // turned from just now
    NavigationCandidate n =
        Scored(c, NavigationPlaceKind::kRememberedFrontier, static_cast<int>(i), f.room_type, 1.0,
               f.distance_m, SizeFactor(c.o, f.size_m), false);
    if (!best || n.score > best->score + 1e-12) best = n;
  }
  return best;
}

// ---- the rationale ---------------------------------------------------------------------------

std::string PriorClause(const Context& c) {
  const std::string& target = c.view.target_object;
  if (!c.known_target) {
    return "I have no prior for where " + WithArticle(target) +
           " usually is (the training houses have none), so I explore";
  }
  const auto ranking = c.priors.RankRooms(target);
  if (ranking.empty()) return "I know no room types, so I explore";
  const std::string top = RoomWords(ranking[0].first);
  std::string s = "The " + target + " is usually in " + WithArticle(top) + " (" +
                  Percent(ranking[0].second) + " of " + top + "s in the training houses";
  if (ranking.size() > 1 && ranking[1].second >= c.o.min_promising_prior) {  // a second candidate
    s += "; next " + WithArticle(RoomWords(ranking[1].first)) + ", " + Percent(ranking[1].second);
  }
  return s + ")";
}

std::string WhereIAmClause(const Context& c) {
  const NavigationView& v = c.view;
  std::vector<std::string> others;
  std::set<std::string> named;
  for (const auto& r : v.rooms_visited) {
    if (!r.empty() && CanonicalTypeName(r) != CanonicalTypeName(v.current_room_type) &&
        named.insert(CanonicalTypeName(r)).second) {
      others.push_back("the " + RoomWords(r));
    }
  }
  std::string s;
  if (!v.current_room_type.empty()) {
    s = "I am in the " + RoomWords(v.current_room_type) + ", which I have " +
        (IsExplored(c, v.current_room_type) ? "explored" : "not explored yet");
  }
  if (!others.empty()) {
    s += std::string(s.empty() ? "I have" : ", and I have") + " already explored ";
    for (size_t i = 0; i < others.size(); ++i) {
      s += (i == 0 ? "" : i + 1 == others.size() ? " and " : ", ") + others[i];
    }
  }
  return s;
}

std::string RoomPhrase(const Context& c, const std::string& room_type) {
  if (room_type.empty()) return "an unexplored room";
  return "the " + RoomWords(room_type) +
         (IsExplored(c, room_type) ? ", which I have explored" : "");
}

std::string PlaceClause(const Context& c, const NavigationCandidate& n) {
  const NavigationView& v = c.view;
  const std::string side = ImageSide(PointOf(v, n));
  switch (n.kind) {
    case NavigationPlaceKind::kFrontier: {
      const auto& f = v.frontiers[static_cast<size_t>(n.index)];
      std::string s = "the frontier " + side;
      if (f.size_m > 0 || f.distance_m >= 0) {
        s += " (";
        if (f.size_m > 0) s += Metres(f.size_m) + " wide";
        if (f.distance_m >= 0)
          s += std::string(f.size_m > 0 ? ", " : "") + Metres(f.distance_m) + " away";
        s += ")";
      }
      return s + " leads into " + RoomPhrase(c, f.room_type);
    }
    case NavigationPlaceKind::kDoor: {
      const auto& d = v.doors[static_cast<size_t>(n.index)];
      std::string s = "the door " + side + " leads";
      if (!d.room_type_here.empty()) s += " away from the " + RoomWords(d.room_type_here);
      return s + " to " + RoomPhrase(c, d.room_type_beyond);
    }
    case NavigationPlaceKind::kRegion: {
      const auto& r = v.regions[static_cast<size_t>(n.index)];
      std::vector<std::string> notes;
      if (r.room_type.empty()) notes.push_back("in a room I cannot name yet");
      if (r.explored) notes.push_back("explored already");
      std::string s =
          "the " + (r.room_type.empty() ? "" : RoomWords(r.room_type) + " ") + "floor " + side;
      for (size_t i = 0; i < notes.size(); ++i) s += (i == 0 ? " (" : ", ") + notes[i];
      if (!notes.empty()) s += ")";
      return s + " is the most promising place in view";
    }
    default:
      return "";
  }
}

// "the frontier on the left", "the door ahead", "the kitchen floor on the right".
std::string ShortPlace(const Context& c, const NavigationCandidate& n) {
  const std::string side = ImageSide(PointOf(c.view, n));
  switch (n.kind) {
    case NavigationPlaceKind::kFrontier:
      return "the frontier " + side;
    case NavigationPlaceKind::kDoor:
      return "the door " + side;
    default:
      return "the " + (n.leads_to.empty() ? std::string() : RoomWords(n.leads_to) + " ") +
             "floor " + side;
  }
}

// Why the runner-up lost, when it was nearer: its room is explored, less likely, or smaller.
std::string RunnerUpClause(const Context& c, const NavigationCandidate& best,
                           const NavigationCandidate& second) {
  const double d_best = DistanceOf(c.view, best), d_second = DistanceOf(c.view, second);
  if (d_second < 0 || d_best < 0 || d_second >= d_best) return "";
  std::string why;
  if (IsExplored(c, second.leads_to) && !IsExplored(c, best.leads_to)) {
    why = "I have already explored the " + RoomWords(second.leads_to);
  } else if (second.prior < best.prior) {
    why = (second.leads_to.empty() ? std::string("an unknown room")
                                   : WithArticle(RoomWords(second.leads_to))) +
          " is less likely to hold the " + c.view.target_object + " (" + Percent(second.prior) +
          " against " + Percent(best.prior) + ")";
  } else {
    why = "it promises less unexplored space";
  }
  std::string place = ShortPlace(c, second);
  place[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(place[0])));
  return " " + place + " is nearer (" + Metres(d_second) + "), but " + why + ".";
}

std::string Join(const std::vector<std::string>& parts) {
  std::string s;
  for (const auto& p : parts) {
    if (p.empty()) continue;
    s += (s.empty() ? "" : "; ") + p;
  }
  return s;
}

// ---- the decision ----------------------------------------------------------------------------

// A view with a non-finite number is the caller's bug; refused before it can poison the scores
// (a NaN score would break the sort's ordering).
Status CheckFinite(const NavigationView& v) {
  auto bad = [](const std::string& what) {
    return InvalidArgumentError("heuristic navigation: NavigationView::" + what + " is not finite");
  };
  auto point = [](const Vector2& p) { return p.allFinite(); };
  for (size_t i = 0; i < v.regions.size(); ++i) {
    const std::string at = "regions[" + std::to_string(i) + "]";
    if (!point(v.regions[i].point_norm)) return bad(at + ".point_norm");
    if (!std::isfinite(v.regions[i].distance_m)) return bad(at + ".distance_m");
  }
  for (size_t i = 0; i < v.frontiers.size(); ++i) {
    const auto& f = v.frontiers[i];
    const std::string at = "frontiers[" + std::to_string(i) + "]";
    if (!point(f.point_norm)) return bad(at + ".point_norm");
    if (!std::isfinite(f.size_m + f.distance_m + f.bearing_rad))
      return bad(at + " size/distance/bearing");
  }
  for (size_t i = 0; i < v.doors.size(); ++i) {
    const auto& d = v.doors[i];
    const std::string at = "doors[" + std::to_string(i) + "]";
    if (!point(d.point_norm)) return bad(at + ".point_norm");
    if (!std::isfinite(d.distance_m + d.bearing_rad)) return bad(at + " distance/bearing");
  }
  for (size_t i = 0; i < v.remembered_objects.size(); ++i) {
    const auto& o = v.remembered_objects[i];
    if (!std::isfinite(o.distance_m + o.bearing_rad))
      return bad("remembered_objects[" + std::to_string(i) + "] distance/bearing");
  }
  for (size_t i = 0; i < v.remembered_frontiers.size(); ++i) {
    const auto& f = v.remembered_frontiers[i];
    if (!std::isfinite(f.size_m + f.distance_m + f.bearing_rad))
      return bad("remembered_frontiers[" + std::to_string(i) + "] size/distance/bearing");
  }
  for (size_t i = 0; i < v.visible_objects.size(); ++i) {
    if (!point(v.visible_objects[i].second))
      return bad("visible_objects[" + std::to_string(i) + "] point");
  }
  return Status::Ok();
}

std::optional<ViewAdjustment> LastAdjustment(const std::vector<std::string>& history) {
  if (history.empty()) return std::nullopt;
  ParseOptions po;
  po.kind = TaskKind::kNavigation;
  const auto last = ParseAnswer(history.back(), po);
  if (!last.ok()) return std::nullopt;
  return last->adjustment;
}

HeuristicNavigationChoice GoTo(const Context& c, const NavigationCandidate& n,
                               const std::string& reason_prefix) {
  HeuristicNavigationChoice out;
  out.action = ActionKind::kGoTo;
  out.chosen = n;
  out.goal_norm = ClampToImage(PointOf(c.view, n));
  out.thought = Join({PriorClause(c), WhereIAmClause(c), reason_prefix, PlaceClause(c, n)}) +
                ", so I go to " + FormatPoint(out.goal_norm) + " to find the " +
                c.view.target_object + ".";
  return out;
}

HeuristicNavigationChoice Adjust(const Context& c, ViewAdjustment a, const std::string& reason) {
  HeuristicNavigationChoice out;
  out.action = ActionKind::kAdjustView;
  out.adjustment = a;
  out.thought = Join({PriorClause(c), WhereIAmClause(c), reason}) + ", so I " +
                ViewAdjustmentWords(a) + " to find the " + c.view.target_object + ".";
  return out;
}

// Nothing promising in view: the remembered frontier, a look around, or the best place anyway.
HeuristicNavigationChoice WhenNothingPromising(
    const Context& c, const std::vector<NavigationCandidate>& in_view,
    const std::optional<NavigationCandidate>& remembered) {
  std::string in_view_reason = "nothing navigable is in view";
  if (!in_view.empty()) {
    in_view_reason = "nothing in view is promising (at best " +
                     Percent(in_view[0].effective_prior) + ", " + ShortPlace(c, in_view[0]) +
                     (in_view[0].leads_to.empty() || in_view[0].kind == NavigationPlaceKind::kRegion
                          ? std::string()
                          : " into the " + RoomWords(in_view[0].leads_to)) +
                     ")";
  }
  const double best_in_view = in_view.empty() ? -1.0 : in_view[0].effective_prior;
  if (remembered && remembered->effective_prior > best_in_view) {
    const auto& f = c.view.remembered_frontiers[static_cast<size_t>(remembered->index)];
    std::string where = "the best frontier I remember is ";
    if (f.distance_m >= 0) where += Metres(f.distance_m) + " away ";
    where += BearingSide(f.bearing_rad) + " and leads to " + RoomPhrase(c, f.room_type);
    HeuristicNavigationChoice out =
        Adjust(c, TurnTowards(f.bearing_rad), in_view_reason + "; " + where);
    out.chosen = *remembered;
    return out;
  }
  if (!JustLookedAround(c)) {
    return Adjust(c, ViewAdjustment::kLookAround,
                  in_view_reason + " and I remember no better frontier");
  }
  if (!in_view.empty()) {
    return GoTo(c, in_view[0], "I have just looked around and found nothing better");
  }
  return Adjust(c, ViewAdjustment::kTurnLeft,
                "I have just looked around and still see no navigable floor");
}

}  // namespace

void NavigationHeuristicOptions::Validate() const {
  auto unit = [](double v, bool open_at_zero, const char* name) {
    if (!std::isfinite(v) || v > 1.0 || (open_at_zero ? v <= 0.0 : v < 0.0)) {
      throw std::invalid_argument(std::string("NavigationHeuristicOptions::") + name +
                                  (open_at_zero ? " must be in (0, 1]" : " must be in [0, 1]"));
    }
  };
  unit(explored_room_factor, false, "explored_room_factor");
  unit(explored_place_factor, false, "explored_place_factor");
  unit(frontier_factor, true, "frontier_factor");
  unit(door_factor, true, "door_factor");
  unit(region_factor, true, "region_factor");
  unit(min_promising_prior, false, "min_promising_prior");
  unit(frontier_beyond_share, false, "frontier_beyond_share");
  unit(remembered_turn_factor, false, "remembered_turn_factor");
  auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(std::string("NavigationHeuristicOptions::") + name +
                                  " must be finite and > 0");
    }
  };
  if (!(min_turn_bearing_rad >= 0.0 && min_turn_bearing_rad <= kPi)) {
    throw std::invalid_argument(
        "NavigationHeuristicOptions::min_turn_bearing_rad must be in [0, pi]");
  }
  positive(distance_scale_m, "distance_scale_m");
  positive(frontier_size_scale_m, "frontier_size_scale_m");
}

Result<HeuristicNavigationChoice> PlanNavigation(const NavigationView& view,
                                                 const HeuristicOptions& options,
                                                 const std::vector<std::string>& history) {
  options.navigation.Validate();
  if (view.target_object.empty()) {
    return InvalidArgumentError("heuristic navigation: NavigationView::target_object is empty");
  }
  SPATIALCOT_RETURN_IF_ERROR(CheckFinite(view));
  const RoomPriors& priors =
      options.room_priors != nullptr ? *options.room_priors : RoomPriors::Embedded();
  Context c{view, priors, options.navigation, CanonicalTypeName(view.target_object), false,
            {},   0.5,     std::nullopt};
  c.known_target = priors.HasObjectType(view.target_object);
  for (const auto& r : view.rooms_visited)
    if (!r.empty()) c.explored.insert(CanonicalTypeName(r));
  c.unknown_prior = UnknownRoomPrior(c);
  c.last_adjustment = LastAdjustment(history);

  for (size_t i = 0; i < view.visible_objects.size(); ++i) {
    if (CanonicalTypeName(view.visible_objects[i].first) != c.key) continue;
    HeuristicNavigationChoice out;
    out.chosen = NavigationCandidate{};
    out.chosen->kind = NavigationPlaceKind::kVisibleTarget;
    out.chosen->index = static_cast<int>(i);
    out.goal_norm = ClampToImage(view.visible_objects[i].second);
    out.thought = "I can see the " + view.target_object + " at " + FormatPoint(out.goal_norm) +
                  ", so I go to it.";
    return out;
  }
  // The target seen earlier and out of view now (not just hidden ahead): turn to face the
  // nearest sighting.
  std::optional<size_t> seen;
  for (size_t i = 0; i < view.remembered_objects.size(); ++i) {
    const auto& o = view.remembered_objects[i];
    if (CanonicalTypeName(o.type) != c.key) continue;
    if (std::abs(o.bearing_rad) < c.o.min_turn_bearing_rad) continue;  // ahead, hidden
    if (!seen || (o.distance_m >= 0 && (view.remembered_objects[*seen].distance_m < 0 ||
                                        o.distance_m < view.remembered_objects[*seen].distance_m)))
      seen = i;
  }
  if (seen) {
    const auto& o = view.remembered_objects[*seen];
    HeuristicNavigationChoice out;
    out.action = ActionKind::kAdjustView;
    out.adjustment = TurnTowards(o.bearing_rad);
    out.chosen = NavigationCandidate{};
    out.chosen->kind = NavigationPlaceKind::kRememberedTarget;
    out.chosen->index = static_cast<int>(*seen);
    out.thought = "I saw the " + view.target_object + " earlier" +
                  (o.distance_m >= 0 ? ", " + Metres(o.distance_m) + " away" : std::string()) +
                  " " + BearingSide(o.bearing_rad) + ", out of view now, so I " +
                  ViewAdjustmentWords(*out.adjustment) + " to find the " + view.target_object + ".";
    return out;
  }
  const std::vector<NavigationCandidate> in_view = ScoreInView(c);
  HeuristicNavigationChoice out;
  // A room not looked around yet: the full circle shows what the single view misses (a turn
  // costs no path length).
  if (c.o.look_around_new_rooms && !view.looked_around_here && !JustLookedAround(c)) {
    out = Adjust(c, ViewAdjustment::kLookAround,
                 "I have not looked around " +
                     (view.current_room_type.empty() ? std::string("here")
                                                     : "the " + RoomWords(view.current_room_type)) +
                     " yet");
    out.in_view = in_view;
    return out;
  }
  const auto remembered = BestRememberedFrontier(c);
  const bool promising_in_view =
      !in_view.empty() && in_view[0].effective_prior >= c.o.min_promising_prior;
  if (promising_in_view && remembered && remembered->effective_prior >= c.o.min_promising_prior &&
      remembered->score * c.o.remembered_turn_factor > in_view[0].score) {
    const auto& f = c.view.remembered_frontiers[static_cast<size_t>(remembered->index)];
    std::string where = "the frontier I remember " +
                        (f.distance_m >= 0 ? Metres(f.distance_m) + " away " : std::string()) +
                        BearingSide(f.bearing_rad) + " leads to " + RoomPhrase(c, f.room_type) +
                        " and promises more than " + ShortPlace(c, in_view[0]);
    out = Adjust(c, TurnTowards(f.bearing_rad), where);
    out.chosen = *remembered;
  } else if (promising_in_view) {
    out = GoTo(c, in_view[0], "");
    if (in_view.size() > 1) out.thought += RunnerUpClause(c, in_view[0], in_view[1]);
  } else {
    out = WhenNothingPromising(c, in_view, remembered);
  }
  out.in_view = in_view;
  return out;
}

}  // namespace spatialcot::vlm
