#include "spatialcot/sim/generator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

#include "spatialcot/core/random.h"
#include "spatialcot/sim/categories.h"
#include "spatialcot/sim/predicates.h"

namespace spatialcot::sim {
namespace {

constexpr double kClearanceM = 0.02;      // free space between generated objects
constexpr double kEdgeClearanceM = 0.01;  // free space to the table edge
constexpr double kLayoutGapM = 0.025;     // gaps in constructed goal layouts (> every margin)

const char* const kNumberWords[] = {"zero", "one", "two", "three", "four"};

// Rounds to a decimal step (0.01, 0.001, 1e-4) so that JSON shows short decimals.
double Round(double v, double step) {
  const double inv = std::round(1.0 / step);
  return std::round(v * inv) / inv;
}

double Area(const TableObject& o) { return o.footprint().Area(); }

// True when [base_a, base_a + h_a] and [base_b, base_b + h_b] overlap by more than 1e-9 m
// (stacked objects touch: base of one == top of the other).
bool VerticalOverlap(double base_a, double h_a, double base_b, double h_b) {
  return base_a < base_b + h_b - 1e-9 && base_b < base_a + h_a - 1e-9;
}

struct Box2 {
  Vector2 lo, hi;
  Polygon2 Polygon() const { return {lo, Vector2(hi.x(), lo.y()), hi, Vector2(lo.x(), hi.y())}; }
};

// One generation attempt.
class Attempt {
 public:
  Attempt(const GeneratorOptions& options, RandomGenerator rng)
      : opt_(options), rng_(std::move(rng)), level_(options.level) {}

  Result<TabletopTask> Run(const std::string& family);

 private:
  // --- scene helpers ---
  void MakeTable(TabletopScene* scene) {
    const double w = Round(rng_.Uniform(opt_.min_table_width_m, opt_.max_table_width_m), 0.01);
    const double d = Round(rng_.Uniform(opt_.min_table_depth_m, opt_.max_table_depth_m), 0.01);
    scene->table.polygon_T = {Vector2(-w / 2, -d / 2), Vector2(w / 2, -d / 2),
                              Vector2(w / 2, d / 2), Vector2(-w / 2, d / 2)};
    scene->table.height_m = 0.75;
    table_ = {Vector2(-w / 2, -d / 2), Vector2(w / 2, d / 2)};
  }

  TableObject NewObject(const std::string& category, bool allow_quarter_turn = true) {
    const CategoryInfo& c = GetCategory(category);
    TableObject o;
    o.id = CategoryIdStem(c.name) + "_" + std::to_string(++counters_[c.name]);
    o.category = c.name;
    o.shape = c.shape;
    for (int i = 0; i < 3; ++i)
      o.size_m[i] = Round(rng_.Uniform(c.min_size_m[i], c.max_size_m[i] + 1e-12), 0.001);
    if (c.shape == ShapeType::kCylinder) {
      o.size_m.y() = o.size_m.x();
      o.pose.yaw_rad = 0.0;
    } else {
      double yaw = rng_.Uniform(-0.3, 0.3);
      if (allow_quarter_turn && rng_.Bernoulli(0.25)) yaw += M_PI / 2;
      o.pose.yaw_rad = Round(WrapAngle(yaw), 0.001);
    }
    return o;
  }

  int CountObjects() {
    switch (level_) {
      case 1:
        return static_cast<int>(rng_.UniformInt(1, 3));
      case 2:
        return static_cast<int>(rng_.UniformInt(4, 5));
      case 3:
        return static_cast<int>(rng_.UniformInt(6, 8));
      default:
        return static_cast<int>(rng_.UniformInt(9, std::max(9, opt_.max_objects_level4)));
    }
  }
  bool Unique() const { return level_ <= 2; }
  bool NeedsStack() const { return level_ >= 2; }

  std::string Pick(const std::vector<std::string>& v) {
    return v[static_cast<size_t>(rng_.UniformInt(0, static_cast<int64_t>(v.size()) - 1))];
  }

  static std::vector<std::string> AllCategoryNames(
      const std::function<bool(const CategoryInfo&)>& keep) {
    std::vector<std::string> out;
    for (const auto& c : Categories())
      if (keep(c)) out.push_back(c.name);
    return out;
  }

  // `n` categories from `pool`, excluding `used`; unique or with repetition.
  std::vector<std::string> DrawCategories(int n, std::vector<std::string> pool,
                                          std::set<std::string>* used, bool unique) {
    std::vector<std::string> out;
    std::vector<std::string> avail;
    for (const auto& p : pool)
      if (!used->count(p)) avail.push_back(p);
    for (int i = 0; i < n; ++i) {
      if (unique) {
        if (avail.empty()) return {};
        rng_.Shuffle(avail);
        out.push_back(avail.back());
        used->insert(avail.back());
        avail.pop_back();
      } else {
        if (avail.empty()) return {};
        out.push_back(Pick(avail));
      }
    }
    return out;
  }

  bool FitsTable(const TableObject& o, double edge = kEdgeClearanceM) const {
    return FootprintExcursion(o.footprint(), o.pose, scene_table_) <= -edge;
  }

  // Free space for `o` (standing on `on`): no footprint overlap (with clearance) at the same
  // level, and no interpenetration with any object whose vertical extent overlaps o's (an object
  // on a low supporter may overhang it, but not into a taller neighbour).
  bool FreeAt(const TabletopScene& scene, const TableObject& o,
              const std::optional<std::string>& on, double clearance = kClearanceM) const {
    const double base = scene.BaseHeight(o.id);
    for (const auto& other : scene.objects) {
      if (other.id == o.id) continue;
      if (other.on == on) {
        if (FootprintsOverlap(o.footprint(), o.pose, other.footprint(), other.pose, clearance))
          return false;
        continue;
      }
      const double ob = scene.BaseHeight(other.id);
      if (VerticalOverlap(base, o.height_m(), ob, other.height_m()) &&
          FootprintsOverlap(o.footprint(), o.pose, other.footprint(), other.pose, 0.005))
        return false;
    }
    return true;
  }

  // Places object `id` on the table inside `region` (its whole footprint), away from the
  // others; `accept` filters candidate poses.
  bool PlaceOnTable(TabletopScene* scene, const std::string& id, const Box2& region,
                    const std::function<bool(const TableObject&)>& accept = nullptr,
                    int tries = 300) {
    TableObject& o = scene->Get(id);
    const Vector2 h = FootprintHalfExtentsT(o);
    const Vector2 lo = region.lo + h + Vector2::Constant(kEdgeClearanceM);
    const Vector2 hi = region.hi - h - Vector2::Constant(kEdgeClearanceM);
    if (lo.x() > hi.x() || lo.y() > hi.y()) return false;
    const Pose2 old = o.pose;
    const auto old_on = o.on;
    for (int i = 0; i < tries; ++i) {
      o.pose.x = Round(rng_.Uniform(lo.x(), hi.x()), 1e-4);
      o.pose.y = Round(rng_.Uniform(lo.y(), hi.y()), 1e-4);
      o.on.reset();
      if (!FitsTable(o) || !FreeAt(*scene, o, std::nullopt)) continue;
      if (accept && !accept(o)) continue;
      return true;
    }
    o.pose = old;
    o.on = old_on;
    return false;
  }

  // Puts `child` on `parent` near its centre.
  bool PlaceOnObject(TabletopScene* scene, const std::string& child, const std::string& parent,
                     bool centred = false) {
    const TableObject p = scene->Get(parent);
    TableObject& c = scene->Get(child);
    const double reach = 0.3 * std::min(p.size_m.x(), p.size_m.y()) * 0.5;
    for (int i = 0; i < 60; ++i) {
      Vector2 off = centred ? Vector2::Zero()
                            : Vector2(rng_.Uniform(-reach, reach), rng_.Uniform(-reach, reach));
      const Vector2 q = p.pose.Transform(off);
      c.pose.x = Round(q.x(), 1e-4);
      c.pose.y = Round(q.y(), 1e-4);
      c.on = parent;
      if (FootprintContainsPoint(p, c.pose.p()) && FitsTable(c) && FreeAt(*scene, c, c.on))
        return true;
      if (centred) break;
    }
    return false;
  }

  // Whether `child` may stand on `parent` in a generated scene.
  static bool CanStack(const TableObject& child, const TableObject& parent) {
    const CategoryInfo* pc = FindCategory(parent.category);
    return pc && pc->can_support && child.id != parent.id && Area(child) <= 0.85 * Area(parent);
  }

  // Lays out `scene` (objects already inserted) at random: the pairs child -> parent stacked, the
  // rest on the table. `region` optional restriction for table objects.
  bool RandomLayout(TabletopScene* scene,
                    const std::vector<std::pair<std::string, std::string>>& stacks) {
    std::set<std::string> children;
    for (const auto& [c, p] : stacks) children.insert(c);
    // Place biggest first: rejection sampling works best that way.
    std::vector<std::string> order;
    for (const auto& o : scene->objects)
      if (!children.count(o.id)) order.push_back(o.id);
    std::stable_sort(order.begin(), order.end(), [&](const std::string& a, const std::string& b) {
      return Area(scene->Get(a)) > Area(scene->Get(b));
    });
    for (auto& o : scene->objects) o.on.reset(), o.pose.x = 1e3 + 10 * (&o - &scene->objects[0]);
    for (const auto& id : order)
      if (!PlaceOnTable(scene, id, table_)) return false;
    // Stacks in order (a child may itself be a parent of a later pair).
    for (const auto& [c, p] : stacks)
      if (!PlaceOnObject(scene, c, p)) return false;
    return true;
  }

  // Up to `n` random child -> parent pairs among objects (parents on the table, no chains).
  std::vector<std::pair<std::string, std::string>> RandomStacks(
      const TabletopScene& scene, int n, const std::set<std::string>& exclude = {}) {
    std::vector<std::pair<std::string, std::string>> out;
    std::set<std::string> used;
    std::vector<std::pair<std::string, std::string>> candidates;
    for (const auto& p : scene.objects)
      for (const auto& c : scene.objects)
        if (!exclude.count(c.id) && !exclude.count(p.id) && CanStack(c, p))
          candidates.emplace_back(c.id, p.id);
    rng_.Shuffle(candidates);
    for (const auto& [c, p] : candidates) {
      if (static_cast<int>(out.size()) >= n) break;
      if (used.count(c) || used.count(p)) continue;
      out.emplace_back(c, p);
      used.insert(c);
      used.insert(p);
    }
    return out;
  }

  void Finish(TabletopTask* t) {
    for (auto& alt : t->goal.any_of) {
      alt.push_back(MakeWithinTable());
      alt.push_back(MakeNoOverlap());
    }
  }

  Box2 LeftZone() const {
    return {table_.lo, Vector2(0.5 * (table_.lo.x() + table_.hi.x()), table_.hi.y())};
  }
  Box2 RightZone() const {
    return {Vector2(0.5 * (table_.lo.x() + table_.hi.x()), table_.lo.y()), table_.hi};
  }
  Box2 FrontZone() const {
    return {table_.lo, Vector2(table_.hi.x(), 0.5 * (table_.lo.y() + table_.hi.y()))};
  }
  Box2 BackZone() const {
    return {Vector2(table_.lo.x(), 0.5 * (table_.lo.y() + table_.hi.y())), table_.hi};
  }

  // Adds objects of the given categories to the scene; returns their ids.
  std::vector<std::string> Add(TabletopScene* scene, const std::vector<std::string>& cats,
                               bool quarter_turns = true) {
    std::vector<std::string> ids;
    for (const auto& c : cats) {
      scene->objects.push_back(NewObject(c, quarter_turns));
      ids.push_back(scene->objects.back().id);
    }
    return ids;
  }

  // Re-places on the table, away from everything, the objects in `ids` (and unstacks them).
  bool Relocate(TabletopScene* scene, const std::vector<std::string>& ids, const Box2& region,
                const std::function<bool(const TableObject&)>& accept = nullptr) {
    for (const auto& id : ids) {
      scene->Get(id).pose.x = 1e3;  // out of the way while sampling
      scene->Get(id).on.reset();
    }
    for (const auto& id : ids)
      if (!PlaceOnTable(scene, id, region, accept)) return false;
    return true;
  }

  std::vector<std::string> Descendants(const TabletopScene& scene, const std::string& id) {
    std::vector<std::string> out;
    for (const auto& c : scene.ObjectsOn(id)) {
      out.push_back(c);
      for (const auto& d : Descendants(scene, c)) out.push_back(d);
    }
    return out;
  }

  // --- families ---
  bool Dining(TabletopTask* t);
  bool TidyDesk(TabletopTask* t);
  bool Sort(TabletopTask* t);
  bool LineUp(TabletopTask* t);
  bool Stack(TabletopTask* t);
  bool Unstack(TabletopTask* t);
  bool PutOn(TabletopTask* t);
  bool MakeRoom(TabletopTask* t);
  bool SingleRelation(TabletopTask* t);

  const GeneratorOptions& opt_;
  RandomGenerator rng_;
  int level_;
  Box2 table_;
  Polygon2 scene_table_;
  std::map<std::string, int> counters_;
};

bool Attempt::Dining(TabletopTask* t) {
  TabletopScene& s = t->scene;
  int people = 1;
  int extras = 0;
  if (level_ == 1) {
    people = 1;
  } else if (level_ == 2) {
    extras = static_cast<int>(rng_.UniformInt(1, 2));
  } else if (level_ == 3) {
    people = 2;
    extras = static_cast<int>(rng_.UniformInt(0, 2));
  } else {
    people = opt_.max_objects_level4 >= 12 && rng_.Bernoulli(0.4) ? 4 : 3;
    const int room = std::max(9, opt_.max_objects_level4) - 3 * people;
    extras = static_cast<int>(rng_.UniformInt(0, std::min(room, people)));
  }
  std::vector<std::string> plates, forks, knives, spoons, drinks, napkins;
  for (int p = 0; p < people; ++p) {
    plates.push_back(Add(&s, {"plate"})[0]);
    forks.push_back(Add(&s, {"fork"}, false)[0]);
    knives.push_back(Add(&s, {"knife"}, false)[0]);
  }
  // Extras: spoon, a drink (glass or cup), napkin; unique categories at level 2.
  std::vector<std::string> extra_kinds = {"spoon", "drink", "napkin"};
  std::map<std::string, int> extra_count;
  for (int e = 0; e < extras; ++e) {
    std::vector<std::string> avail;
    for (const auto& k : extra_kinds)
      if (extra_count[k] < (Unique() ? 1 : people)) avail.push_back(k);
    if (avail.empty()) break;
    const std::string k = Pick(avail);
    ++extra_count[k];
    if (k == "spoon") spoons.push_back(Add(&s, {"spoon"}, false)[0]);
    if (k == "napkin") napkins.push_back(Add(&s, {"napkin"}, false)[0]);
    if (k == "drink") {
      std::string cat = rng_.Bernoulli(0.5) ? "glass" : "cup";
      if (Unique() && !drinks.empty()) break;
      drinks.push_back(Add(&s, {cat})[0]);
    }
  }
  t->instruction =
      people == 1 ? std::string("Set up a dining table for me.")
                  : std::string("Set up a dining table for ") + kNumberWords[people] + " people.";
  // Goal.
  std::vector<Predicate> g;
  auto rel = [&](Relation r, const std::vector<std::string>& subj,
                 const std::vector<std::string>& refs, double margin) {
    if (subj.empty()) return;
    if (refs.size() == 1 && subj.size() == 1) {
      Predicate p = MakeBinary(r, subj[0], refs[0], margin);
      g.push_back(p);
    } else {
      g.push_back(MakeMatched(r, subj, refs, margin));
    }
  };
  auto near = [&](const std::vector<std::string>& subj, const std::vector<std::string>& refs,
                  double max_m) {
    if (subj.empty()) return;
    Predicate p = MakeMatched(Relation::kNear, subj, refs);
    if (refs.size() == 1 && subj.size() == 1) {
      p.references.clear();
      p.reference = refs[0];
    }
    p.max_m = max_m;
    g.push_back(p);
  };
  rel(Relation::kLeftOf, forks, plates, kRelationMarginM);
  near(forks, plates, 0.25);
  rel(Relation::kRightOf, knives, plates, kRelationMarginM);
  near(knives, plates, 0.25);
  rel(Relation::kRightOf, spoons, knives, kRelationMarginM);
  rel(Relation::kBehind, drinks, plates, kRelationMarginM);
  near(drinks, plates, 0.35);
  rel(Relation::kLeftOf, napkins, forks, kRelationMarginM);
  g.push_back(MakeOnTable(plates));
  t->goal.any_of = {g};

  // Initial scene.
  std::vector<std::pair<std::string, std::string>> stacks;
  if (NeedsStack()) {
    if (people >= 2 && rng_.Bernoulli(0.6)) {
      for (int p = 1; p < people && p < 3; ++p) stacks.emplace_back(plates[p], plates[p - 1]);
    } else {
      stacks = RandomStacks(s, level_ >= 3 ? 2 : 1);
    }
    if (stacks.empty()) return false;
  }
  if (!RandomLayout(&s, stacks)) return false;

  // Reference: one place setting per person, in a front row and a back row.
  TabletopScene ref = s;
  for (auto& o : ref.objects) o.on.reset(), o.pose.x = 1e3 + 10 * (&o - &ref.objects[0]);
  struct Setting {
    std::vector<std::pair<std::string, Vector2>> items;  // id, offset from the plate centre
    double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  };
  std::vector<Setting> settings(people);
  auto half = [&](const std::string& id) { return FootprintHalfExtentsT(ref.Get(id)); };
  for (int p = 0; p < people; ++p) {
    Setting& st = settings[p];
    const double r = half(plates[p]).x();
    st.items.emplace_back(plates[p], Vector2::Zero());
    const double fx = -(r + kLayoutGapM + half(forks[p]).x());
    st.items.emplace_back(forks[p], Vector2(fx, 0));
    const double kx = r + kLayoutGapM + half(knives[p]).x();
    st.items.emplace_back(knives[p], Vector2(kx, 0));
    if (p < static_cast<int>(spoons.size()))
      st.items.emplace_back(
          spoons[p], Vector2(kx + half(knives[p]).x() + kLayoutGapM + half(spoons[p]).x(), 0));
    if (p < static_cast<int>(napkins.size()))
      st.items.emplace_back(
          napkins[p], Vector2(fx - half(forks[p]).x() - kLayoutGapM - half(napkins[p]).x(), 0));
    if (p < static_cast<int>(drinks.size()))
      st.items.emplace_back(drinks[p], Vector2(0.5 * r, r + kLayoutGapM + half(drinks[p]).y()));
    st.x_lo = st.y_lo = 1e9;
    st.x_hi = st.y_hi = -1e9;
    for (const auto& [id, off] : st.items) {
      const Vector2 h = half(id);
      st.x_lo = std::min(st.x_lo, off.x() - h.x());
      st.x_hi = std::max(st.x_hi, off.x() + h.x());
      st.y_lo = std::min(st.y_lo, off.y() - h.y());
      st.y_hi = std::max(st.y_hi, off.y() + h.y());
    }
  }
  const double usable = table_.hi.x() - table_.lo.x() - 2 * 0.03;
  std::vector<std::vector<int>> rows(2);
  double width = 0;
  for (int p = 0; p < people; ++p) {
    const double w = settings[p].x_hi - settings[p].x_lo;
    const int row = (rows[0].empty() || width + 0.05 + w <= usable) && rows[0].size() < 2 ? 0 : 1;
    if (row == 0) width += (rows[0].empty() ? 0 : 0.05) + w;
    rows[row].push_back(p);
  }
  for (int row = 0; row < 2; ++row) {
    if (rows[row].empty()) continue;
    double total = 0;
    for (int p : rows[row]) total += settings[p].x_hi - settings[p].x_lo;
    total += 0.05 * (rows[row].size() - 1);
    if (total > usable) return false;
    double x = table_.lo.x() + 0.03 + rng_.Uniform(0, usable - total);
    for (int p : rows[row]) {
      const Setting& st = settings[p];
      const double px = x - st.x_lo;
      const double py = row == 0 ? table_.lo.y() + 0.04 - st.y_lo : table_.hi.y() - 0.04 - st.y_hi;
      for (const auto& [id, off] : st.items) {
        TableObject& o = ref.Get(id);
        o.pose.x = Round(px + off.x(), 1e-4);
        o.pose.y = Round(py + off.y(), 1e-4);
      }
      x += st.x_hi - st.x_lo + 0.05;
    }
  }
  t->reference_layout = ref;
  return true;
}

bool Attempt::TidyDesk(TabletopTask* t) {
  TabletopScene& s = t->scene;
  const int n = CountObjects();
  const std::vector<std::string> stack_pool = {"book", "book", "notebook", "notebook", "box"};
  const std::string a = Pick(stack_pool);
  const int na = static_cast<int>(rng_.UniformInt(2, level_ >= 4 ? 4 : 3));
  std::vector<std::string> as = Add(&s, std::vector<std::string>(na, a), true);
  std::set<std::string> used = {a};
  auto desk = AllCategoryNames([&](const CategoryInfo& c) {
    return (c.group == "desk" || c.name == "cup" || c.name == "glass" || c.name == "bottle" ||
            c.name == "apple" || c.name == "banana" || c.name == "can") &&
           c.name != a && c.name != "laptop";
  });
  auto others_cats = DrawCategories(n - na, desk, &used, false);
  if (static_cast<int>(others_cats.size()) != n - na) return false;
  std::vector<std::string> others = Add(&s, others_cats);
  const CategoryInfo& ca = GetCategory(a);
  t->instruction =
      "Tidy the desk: stack the " + ca.plural + " and move everything else to the back.";
  std::vector<std::string> sorted = as;
  std::sort(sorted.begin(), sorted.end(), [&](const std::string& x, const std::string& y) {
    return Area(s.Get(x)) > Area(s.Get(y));
  });
  std::vector<Predicate> g;
  for (size_t k = 1; k < sorted.size(); ++k) g.push_back(MakeOn(sorted[k], sorted[k - 1]));
  g.push_back(MakeInside(others, BackZone().Polygon()));
  t->goal.any_of = {g};
  auto stacks = RandomStacks(s, 1);
  if (!RandomLayout(&s, stacks)) return false;
  TabletopScene ref = s;
  for (const auto& id : as)
    ref.Get(id).pose.x = 1e3 + 10 * ref.Get(id).pose.y, ref.Get(id).on.reset();
  if (!Relocate(&ref, others, BackZone())) return false;
  if (!Relocate(&ref, {sorted[0]}, FrontZone())) return false;
  for (size_t k = 1; k < sorted.size(); ++k) {
    ref.Get(sorted[k]).pose.x = 1e3;
  }
  for (size_t k = 1; k < sorted.size(); ++k)
    if (!PlaceOnObject(&ref, sorted[k], sorted[k - 1], true)) return false;
  t->reference_layout = ref;
  return true;
}

bool Attempt::Sort(TabletopTask* t) {
  TabletopScene& s = t->scene;
  const int n = std::max(2, CountObjects());
  std::vector<std::string> left, right;  // object ids per zone
  const bool by_group = rng_.Bernoulli(0.4);
  std::set<std::string> used;
  if (by_group) {
    std::vector<std::string> groups = {"dining", "desk", "kitchen"};
    rng_.Shuffle(groups);
    const std::string gl = groups[0], gr = groups[1];
    auto pool_l = AllCategoryNames([&](const CategoryInfo& c) {
      return c.group == gl && c.name != "cutting board" && c.name != "laptop";
    });
    auto pool_r = AllCategoryNames([&](const CategoryInfo& c) {
      return c.group == gr && c.name != "cutting board" && c.name != "laptop";
    });
    const int nl = static_cast<int>(rng_.UniformInt(1, n - 1));
    auto cl = DrawCategories(nl, pool_l, &used, Unique());
    auto cr = DrawCategories(n - nl, pool_r, &used, Unique());
    if (static_cast<int>(cl.size()) != nl || static_cast<int>(cr.size()) != n - nl) return false;
    if (!Unique()) {
      // Make sure some category repeats.
      std::set<std::string> all(cl.begin(), cl.end());
      all.insert(cr.begin(), cr.end());
      if (all.size() == cl.size() + cr.size()) cl.back() = cl.front();
    }
    left = Add(&s, cl);
    right = Add(&s, cr);
    t->instruction =
        "Sort the objects by group: " + gl + " things on the left, " + gr + " things on the right.";
  } else {
    auto pool = AllCategoryNames(
        [](const CategoryInfo& c) { return c.name != "cutting board" && c.name != "laptop"; });
    auto ab = DrawCategories(2, pool, &used, true);
    int na = 1, nb = 1;
    if (!Unique()) {
      na = static_cast<int>(rng_.UniformInt(2, 3));
      nb = static_cast<int>(rng_.UniformInt(1, 3));
      if (na + nb > n) nb = std::max(1, n - na);
    }
    left = Add(&s, std::vector<std::string>(na, ab[0]));
    right = Add(&s, std::vector<std::string>(nb, ab[1]));
    const int nd = n - na - nb;
    if (nd > 0) {
      std::vector<std::string> dpool = pool;
      if (NeedsStack()) {
        // A supporter among the distractors makes an initial stack possible.
        dpool = AllCategoryNames([&](const CategoryInfo& c) {
          return c.can_support && c.name != "cutting board" && c.name != "laptop";
        });
      }
      auto first = DrawCategories(1, dpool, &used, true);
      auto rest = DrawCategories(nd - 1, pool, &used, Unique());
      if (first.size() != 1 || static_cast<int>(rest.size()) != nd - 1) return false;
      Add(&s, first);
      Add(&s, rest);
    }
    t->instruction = "Sort the objects: put the " + GetCategory(ab[0]).plural +
                     " on the left and the " + GetCategory(ab[1]).plural + " on the right.";
  }
  std::vector<Predicate> g = {MakeInside(left, LeftZone().Polygon()),
                              MakeInside(right, RightZone().Polygon())};
  t->goal.any_of = {g};
  std::vector<std::pair<std::string, std::string>> stacks;
  if (NeedsStack()) {
    stacks = RandomStacks(s, level_ >= 3 ? 2 : 1);
    if (stacks.empty()) return false;
  }
  if (!RandomLayout(&s, stacks)) return false;
  TabletopScene ref = s;
  for (auto& o : ref.objects) o.pose.x = 1e3 + 10 * (&o - &ref.objects[0]), o.on.reset();
  if (!Relocate(&ref, left, LeftZone()) || !Relocate(&ref, right, RightZone())) return false;
  std::vector<std::string> rest;
  for (const auto& o : ref.objects)
    if (std::find(left.begin(), left.end(), o.id) == left.end() &&
        std::find(right.begin(), right.end(), o.id) == right.end())
      rest.push_back(o.id);
  if (!Relocate(&ref, rest, table_)) return false;
  t->reference_layout = ref;
  return true;
}

bool Attempt::LineUp(TabletopTask* t) {
  TabletopScene& s = t->scene;
  const int n = std::max(2, CountObjects());
  auto small = AllCategoryNames(
      [](const CategoryInfo& c) { return c.max_size_m.x() <= 0.1 && c.name != "napkin"; });
  std::set<std::string> used;
  std::vector<std::string> cats;
  if (NeedsStack()) {
    // One supporter (small) so that the initial scene can hold a stack.
    cats = DrawCategories(1, {"saucer", "napkin", "notebook", "plate"}, &used, true);
  }
  auto rest = DrawCategories(n - static_cast<int>(cats.size()), small, &used, Unique());
  cats.insert(cats.end(), rest.begin(), rest.end());
  if (static_cast<int>(cats.size()) != n) return false;
  if (!Unique()) {
    std::set<std::string> distinct(cats.begin(), cats.end());
    if (distinct.size() == cats.size()) cats.back() = cats[1];
  }
  std::vector<std::string> ids = Add(&s, cats, false);
  std::vector<std::string> sorted = ids;
  std::sort(sorted.begin(), sorted.end(), [&](const std::string& a, const std::string& b) {
    return Area(s.Get(a)) < Area(s.Get(b));
  });
  for (size_t k = 1; k < sorted.size(); ++k)
    if (Area(s.Get(sorted[k])) < 1.03 * Area(s.Get(sorted[k - 1]))) return false;  // well posed
  t->instruction = "Line up the objects in a row from smallest to largest, left to right.";
  std::vector<Predicate> g;
  for (size_t k = 1; k < sorted.size(); ++k)
    g.push_back(MakeBinary(Relation::kLeftOf, sorted[k - 1], sorted[k]));
  g.push_back(MakeAligned(ids, "x"));
  g.push_back(MakeOnTable(ids));
  t->goal.any_of = {g};
  std::vector<std::pair<std::string, std::string>> stacks;
  if (NeedsStack()) {
    stacks = RandomStacks(s, 1);
    if (stacks.empty()) return false;
  }
  if (!RandomLayout(&s, stacks)) return false;
  TabletopScene ref = s;
  double total = 0;
  for (const auto& id : sorted) total += 2 * FootprintHalfExtentsT(ref.Get(id)).x();
  total += 0.03 * (sorted.size() - 1);
  const double usable = table_.hi.x() - table_.lo.x() - 0.06;
  if (total > usable) return false;
  double x = table_.lo.x() + 0.03 + rng_.Uniform(0, usable - total);
  double ymax = 0;
  for (const auto& id : sorted) ymax = std::max(ymax, FootprintHalfExtentsT(ref.Get(id)).y());
  const double y =
      Round(rng_.Uniform(table_.lo.y() + ymax + 0.03, table_.hi.y() - ymax - 0.03), 1e-4);
  for (const auto& id : sorted) {
    TableObject& o = ref.Get(id);
    const double hx = FootprintHalfExtentsT(o).x();
    o.pose.x = Round(x + hx, 1e-4);
    o.pose.y = y;
    o.on.reset();
    x += 2 * hx + 0.03;
  }
  t->reference_layout = ref;
  return true;
}

bool Attempt::Stack(TabletopTask* t) {
  TabletopScene& s = t->scene;
  const int n = CountObjects();
  const std::string a =
      Pick({"book", "notebook", "plate", "bowl", "saucer", "box", "cutting board"});
  const int na = static_cast<int>(rng_.UniformInt(2, level_ >= 4 ? 4 : 3));
  std::vector<std::string> as = Add(&s, std::vector<std::string>(na, a));
  std::set<std::string> used = {a};
  auto pool = AllCategoryNames([&](const CategoryInfo& c) {
    return c.name != a && c.name != "cutting board" && c.name != "laptop";
  });
  auto dc = DrawCategories(n - na, pool, &used, false);
  if (static_cast<int>(dc.size()) != n - na) return false;
  Add(&s, dc);
  std::vector<std::string> sorted = as;
  std::sort(sorted.begin(), sorted.end(), [&](const std::string& x, const std::string& y) {
    return Area(s.Get(x)) > Area(s.Get(y));
  });
  for (size_t k = 1; k < sorted.size(); ++k)
    if (Area(s.Get(sorted[k])) > 0.97 * Area(s.Get(sorted[k - 1]))) return false;  // well posed
  t->instruction = "Stack the " + GetCategory(a).plural + " with the largest at the bottom.";
  std::vector<Predicate> g;
  for (size_t k = 1; k < sorted.size(); ++k) g.push_back(MakeOn(sorted[k], sorted[k - 1]));
  t->goal.any_of = {g};
  std::vector<std::pair<std::string, std::string>> stacks;
  if (rng_.Bernoulli(0.5)) {
    // A wrong-order start: the smallest under a larger one is not possible (CanStack), so stack
    // a distractor on the largest instead.
    stacks = RandomStacks(s, 1);
  }
  if (!RandomLayout(&s, stacks)) return false;
  TabletopScene ref = s;
  // Free the stack members, keep the base where it is if it is on the table and free.
  std::vector<std::string> move;
  for (const auto& id : as)
    for (const auto& d : Descendants(ref, id))
      if (std::find(as.begin(), as.end(), d) == as.end()) move.push_back(d);
  if (!Relocate(&ref, move, table_)) return false;
  if (ref.Get(sorted[0]).on && !Relocate(&ref, {sorted[0]}, table_)) return false;
  for (size_t k = 1; k < sorted.size(); ++k)
    ref.Get(sorted[k]).pose.x = 1e3 + k, ref.Get(sorted[k]).on.reset();
  for (size_t k = 1; k < sorted.size(); ++k)
    if (!PlaceOnObject(&ref, sorted[k], sorted[k - 1], true)) return false;
  t->reference_layout = ref;
  return true;
}

bool Attempt::Unstack(TabletopTask* t) {
  TabletopScene& s = t->scene;
  const int n = CountObjects();
  std::set<std::string> used;
  auto supp = AllCategoryNames([](const CategoryInfo& c) { return c.can_support; });
  const int nstacks = level_ == 2   ? 1
                      : level_ == 3 ? static_cast<int>(rng_.UniformInt(1, 2))
                                    : static_cast<int>(rng_.UniformInt(2, 3));
  auto sc = DrawCategories(nstacks, supp, &used, Unique());
  auto pool = AllCategoryNames([](const CategoryInfo&) { return true; });
  auto rc = DrawCategories(n - nstacks, pool, &used, Unique());
  if (static_cast<int>(sc.size() + rc.size()) != n) return false;
  sc.insert(sc.end(), rc.begin(), rc.end());
  if (!Unique()) {
    std::set<std::string> distinct(sc.begin(), sc.end());
    if (distinct.size() == sc.size()) sc.back() = sc.front();
  }
  std::vector<std::string> ids = Add(&s, sc);
  t->instruction = "Unstack everything and put all objects on the table.";
  t->goal.any_of = {{MakeOnTable(ids)}};
  auto stacks = RandomStacks(s, nstacks);
  if (stacks.empty()) return false;
  if (!RandomLayout(&s, stacks)) return false;
  TabletopScene ref = s;
  std::vector<std::string> children;
  for (const auto& o : ref.objects)
    if (o.on) children.push_back(o.id);
  if (!Relocate(&ref, children, table_)) return false;
  t->reference_layout = ref;
  return true;
}

bool Attempt::PutOn(TabletopTask* t) {
  TabletopScene& s = t->scene;
  const int n = CountObjects();
  std::set<std::string> used;
  const std::string b = Pick(AllCategoryNames([](const CategoryInfo& c) { return c.can_support; }));
  used.insert(b);
  const CategoryInfo& cb = GetCategory(b);
  auto apool = AllCategoryNames([&](const CategoryInfo& c) {
    return c.name != b && c.max_size_m.head<2>().prod() <= 0.7 * cb.min_size_m.head<2>().prod();
  });
  if (apool.empty()) return false;
  const std::string a = Pick(apool);
  used.insert(a);
  std::vector<std::string> ab = Add(&s, {a, b});
  auto pool = AllCategoryNames([](const CategoryInfo&) { return true; });
  auto rc = DrawCategories(n - 2, pool, &used, Unique());
  if (static_cast<int>(rc.size()) != n - 2) return false;
  if (!Unique()) {
    std::set<std::string> distinct(rc.begin(), rc.end());
    if (distinct.size() == rc.size() && !rc.empty()) rc.back() = rc.front();
  }
  Add(&s, rc);
  t->instruction = "Put the " + a + " on the " + b + ".";
  t->goal.any_of = {{MakeOn(ab[0], ab[1])}};
  std::vector<std::pair<std::string, std::string>> stacks;
  if (level_ >= 3) stacks = RandomStacks(s, 1, {ab[0]});
  if (!RandomLayout(&s, stacks)) return false;
  TabletopScene ref = s;
  std::vector<std::string> move;
  for (const auto& d : Descendants(ref, ab[1])) move.push_back(d);
  for (const auto& d : Descendants(ref, ab[0])) move.push_back(d);
  if (std::find(move.begin(), move.end(), ab[0]) != move.end()) {
    move.erase(std::find(move.begin(), move.end(), ab[0]));
  }
  if (std::find(move.begin(), move.end(), ab[1]) != move.end()) return false;  // b on a
  ref.Get(ab[0]).pose.x = 1e3;
  ref.Get(ab[0]).on.reset();
  if (!Relocate(&ref, move, table_)) return false;
  if (!PlaceOnObject(&ref, ab[0], ab[1], true)) return false;
  t->reference_layout = ref;
  return true;
}

bool Attempt::MakeRoom(TabletopTask* t) {
  TabletopScene& s = t->scene;
  const int n = CountObjects();
  const std::string a = Pick({"plate", "bowl", "laptop", "cutting board", "box", "book"});
  const CategoryInfo& ca = GetCategory(a);
  std::set<std::string> used = {a};
  auto pool = AllCategoryNames([&](const CategoryInfo& c) { return c.name != a; });
  std::vector<std::string> cats;
  if (NeedsStack()) {
    cats = DrawCategories(
        1, AllCategoryNames([&](const CategoryInfo& c) { return c.can_support && c.name != a; }),
        &used, true);
  }
  auto rc = DrawCategories(n - static_cast<int>(cats.size()), pool, &used, Unique());
  cats.insert(cats.end(), rc.begin(), rc.end());
  if (static_cast<int>(cats.size()) != n) return false;
  if (!Unique()) {
    std::set<std::string> distinct(cats.begin(), cats.end());
    if (distinct.size() == cats.size()) cats.back() = cats.front();
  }
  std::vector<std::string> ids = Add(&s, cats);
  t->instruction = "Make room for a " + a + " in the middle of the table.";
  const Vector2 c = 0.5 * (table_.lo + table_.hi);
  const Vector2 h = 0.5 * ca.max_size_m.head<2>() + Vector2::Constant(0.05);
  const Box2 middle{c - h, c + h};
  t->goal.any_of = {{MakeOutside({}, middle.Polygon())}};
  std::vector<std::pair<std::string, std::string>> stacks;
  if (NeedsStack()) {
    stacks = RandomStacks(s, level_ >= 3 ? 2 : 1);
    if (stacks.empty()) return false;
  }
  // One object (a table-level one) starts in the middle.
  std::set<std::string> kids;
  for (const auto& [k, p] : stacks) kids.insert(k);
  std::vector<std::string> bases;
  for (const auto& id : ids)
    if (!kids.count(id)) bases.push_back(id);
  const std::string blocker = Pick(bases);
  {
    TableObject& o = s.Get(blocker);
    o.pose.x = Round(c.x() + rng_.Uniform(-0.5, 0.5) * h.x(), 1e-4);
    o.pose.y = Round(c.y() + rng_.Uniform(-0.5, 0.5) * h.y(), 1e-4);
  }
  // Lay out everything else around it.
  std::vector<std::string> order;
  for (const auto& id : bases)
    if (id != blocker) order.push_back(id);
  for (auto& o : s.objects)
    if (o.id != blocker) o.pose.x = 1e3 + 10 * (&o - &s.objects[0]), o.on.reset();
  std::stable_sort(order.begin(), order.end(), [&](const std::string& x, const std::string& y) {
    return Area(s.Get(x)) > Area(s.Get(y));
  });
  for (const auto& id : order)
    if (!PlaceOnTable(&s, id, table_)) return false;
  for (const auto& [k, p] : stacks)
    if (!PlaceOnObject(&s, k, p)) return false;
  TabletopScene ref = s;
  Predicate outside = MakeOutside({}, middle.Polygon());
  std::vector<std::string> move;
  for (const auto& o : ref.objects) {
    Predicate one = outside;
    one.subjects = {o.id};
    if (!CheckPredicate(one, ref).holds) {
      if (std::find(move.begin(), move.end(), o.id) == move.end()) move.push_back(o.id);
      for (const auto& d : Descendants(ref, o.id))
        if (std::find(move.begin(), move.end(), d) == move.end()) move.push_back(d);
    }
  }
  auto clear_of_middle = [&](const TableObject& o) {
    Predicate one = outside;
    TabletopScene tmp;
    tmp.table = ref.table;
    tmp.objects = {o};
    one.subjects = {o.id};
    return CheckPredicate(one, tmp).holds;
  };
  if (!Relocate(&ref, move, table_, clear_of_middle)) return false;
  t->reference_layout = ref;
  return true;
}

bool Attempt::SingleRelation(TabletopTask* t) {
  TabletopScene& s = t->scene;
  const int n = std::max(2, CountObjects());
  std::set<std::string> used;
  auto pool = AllCategoryNames([](const CategoryInfo& c) { return c.name != "cutting board"; });
  auto ab = DrawCategories(2, pool, &used, true);
  std::vector<std::string> cats;
  if (NeedsStack() && n > 2) {
    cats = DrawCategories(1, AllCategoryNames([](const CategoryInfo& c) { return c.can_support; }),
                          &used, true);
  }
  if (NeedsStack() && cats.empty()) return false;
  auto rc = DrawCategories(n - 2 - static_cast<int>(cats.size()), pool, &used, Unique());
  cats.insert(cats.end(), rc.begin(), rc.end());
  if (static_cast<int>(cats.size()) != n - 2) return false;
  if (!Unique()) {
    // Repeat a distractor category (A and B stay unique).
    std::set<std::string> distinct(cats.begin(), cats.end());
    if (distinct.size() == cats.size()) cats.back() = cats.front();
  }
  std::vector<std::string> abid = Add(&s, ab);
  Add(&s, cats);
  const std::string& a = abid[0];
  const std::string& b = abid[1];
  const int kind = static_cast<int>(rng_.UniformInt(0, 4));
  static const char* const kWords[] = {"to the left of", "to the right of", "in front of", "behind",
                                       "next to"};
  static const Relation kRel[] = {Relation::kLeftOf, Relation::kRightOf, Relation::kInFrontOf,
                                  Relation::kBehind, Relation::kNear};
  t->instruction = kind == 4 ? "Put the " + ab[0] + " next to the " + ab[1] + "."
                             : "Put the " + ab[0] + " " + kWords[kind] + " the " + ab[1] + ".";
  Predicate p;
  if (kind == 4) {
    p = MakeNear(a, b, kNextToExtraM + s.Get(a).BoundingRadius() + s.Get(b).BoundingRadius());
  } else {
    p = MakeBinary(kRel[kind], a, b);
  }
  t->goal.any_of = {{p}};
  std::vector<std::pair<std::string, std::string>> stacks;
  if (NeedsStack()) {
    stacks = RandomStacks(s, 1, {b});
    if (stacks.empty()) return false;
  }
  if (!RandomLayout(&s, stacks)) return false;
  TabletopScene ref = s;
  const auto da = Descendants(ref, a);
  if (std::find(da.begin(), da.end(), b) != da.end()) return false;
  if (!Relocate(&ref, da, table_)) return false;
  auto ok = [&](const TableObject& o) {
    TabletopScene tmp;
    tmp.table = ref.table;
    tmp.objects = {o, ref.Get(b)};
    return CheckPredicate(p, tmp).holds;
  };
  if (!Relocate(&ref, {a}, table_, ok)) return false;
  t->reference_layout = ref;
  return true;
}

Result<TabletopTask> Attempt::Run(const std::string& family) {
  TabletopTask t;
  t.level = level_;
  t.family = family;
  t.seed = opt_.seed;
  MakeTable(&t.scene);
  scene_table_ = t.scene.table.polygon_T;
  bool ok = false;
  if (family == "dining")
    ok = Dining(&t);
  else if (family == "tidy_desk")
    ok = TidyDesk(&t);
  else if (family == "sort")
    ok = Sort(&t);
  else if (family == "line_up")
    ok = LineUp(&t);
  else if (family == "stack")
    ok = Stack(&t);
  else if (family == "unstack")
    ok = Unstack(&t);
  else if (family == "put_on")
    ok = PutOn(&t);
  else if (family == "make_room")
    ok = MakeRoom(&t);
  else if (family == "single_relation")
    ok = SingleRelation(&t);
  if (!ok) return InfeasibleError("attempt failed");
  Finish(&t);
  t.step_limit = 2 * static_cast<int>(t.scene.objects.size()) + 6;
  t.id = "L" + std::to_string(level_) + "-" + family + "-" + std::to_string(opt_.seed);
  SPATIALCOT_RETURN_IF_ERROR(CheckPhysicalScene(t.scene));
  SPATIALCOT_RETURN_IF_ERROR(CheckPhysicalScene(*t.reference_layout));
  SPATIALCOT_RETURN_IF_ERROR(CheckLevelRules(t));
  if (!CheckGoal(t.goal, *t.reference_layout).holds)
    return InternalError("reference layout fails its goal:\n" +
                         CheckGoal(t.goal, *t.reference_layout).Summary());
  if (CheckGoal(t.goal, t.scene).holds)
    return InfeasibleError("initial scene already solves the goal");
  return t;
}

bool FamilyAtLevel(const std::string& family, int level) {
  if (family == "stack" || family == "tidy_desk") return level >= 3;
  if (family == "unstack" || family == "put_on") return level >= 2;
  return true;
}

}  // namespace

const std::vector<std::string>& TaskFamilies() {
  static const std::vector<std::string> families = {"dining",  "tidy_desk", "sort",
                                                    "line_up", "stack",     "unstack",
                                                    "put_on",  "make_room", "single_relation"};
  return families;
}

std::vector<std::string> FamiliesAtLevel(int level) {
  std::vector<std::string> out;
  for (const auto& f : TaskFamilies())
    if (FamilyAtLevel(f, level)) out.push_back(f);
  return out;
}

void GeneratorOptions::Validate() const {
  if (level < 1 || level > 4)
    throw std::invalid_argument("GeneratorOptions: level must be 1..4, got " +
                                std::to_string(level));
  if (!family.empty()) {
    const auto& all = TaskFamilies();
    if (std::find(all.begin(), all.end(), family) == all.end()) {
      std::string known;
      for (const auto& f : all) known += (known.empty() ? "" : ", ") + f;
      throw std::invalid_argument("GeneratorOptions: unknown family '" + family +
                                  "' (known: " + known + ")");
    }
    if (!FamilyAtLevel(family, level))
      throw std::invalid_argument("GeneratorOptions: family '" + family +
                                  "' is not possible at level " + std::to_string(level) +
                                  " (stack/tidy_desk need level >= 3, "
                                  "unstack/put_on level >= 2)");
  }
  if (!(min_table_width_m >= 0.6) || !(max_table_width_m >= min_table_width_m) ||
      !(min_table_depth_m >= 0.5) || !(max_table_depth_m >= min_table_depth_m) ||
      !std::isfinite(max_table_width_m) || !std::isfinite(max_table_depth_m))
    throw std::invalid_argument(
        "GeneratorOptions: table size ranges must be finite, min >= 0.6 x 0.5 m, max >= min");
  if (max_objects_level4 < 9)
    throw std::invalid_argument("GeneratorOptions: max_objects_level4 must be >= 9");
  if (max_attempts < 1) throw std::invalid_argument("GeneratorOptions: max_attempts must be >= 1");
}

Result<TabletopTask> GenerateTask(const GeneratorOptions& options) {
  options.Validate();
  RandomGenerator root(options.seed);
  const auto families = FamiliesAtLevel(options.level);
  std::string family = options.family;
  if (family.empty()) {
    RandomGenerator pick = root.Fork(0x5eed + static_cast<uint64_t>(options.level));
    family = families[static_cast<size_t>(
        pick.UniformInt(0, static_cast<int64_t>(families.size()) - 1))];
  }
  Status last;
  for (int a = 0; a < options.max_attempts; ++a) {
    Attempt attempt(options, root.Fork(static_cast<uint64_t>(a) + 1));
    auto task = attempt.Run(family);
    if (task.ok()) return task;
    last = task.status();
    if (last.code() == StatusCode::kInternal) return last;
  }
  return InfeasibleError("no " + family + " task at level " + std::to_string(options.level) +
                         " found in " + std::to_string(options.max_attempts) + " attempts (seed " +
                         std::to_string(options.seed) + "); last: " + last.message());
}

Status CheckPhysicalScene(const TabletopScene& scene) {
  SPATIALCOT_RETURN_IF_ERROR(scene.Validate());
  for (const auto& o : scene.objects) {
    const double e = FootprintExcursion(o.footprint(), o.pose, scene.table.polygon_T);
    if (e > 0.0)
      return FailedPreconditionError("object '" + o.id + "' sticks out of the table by " +
                                     std::to_string(e) + " m");
    if (o.on) {
      const TableObject& s = scene.Get(*o.on);
      const CategoryInfo* c = FindCategory(s.category);
      if (c == nullptr || !c->can_support)
        return FailedPreconditionError("object '" + o.id + "' stands on '" + s.id +
                                       "', which cannot support");
      if (!FootprintContainsPoint(s, o.pose.p()))
        return FailedPreconditionError("object '" + o.id + "' has its centre off its supporter '" +
                                       s.id + "'");
    }
  }
  for (size_t i = 0; i < scene.objects.size(); ++i)
    for (size_t j = i + 1; j < scene.objects.size(); ++j) {
      const auto& a = scene.objects[i];
      const auto& b = scene.objects[j];
      if (a.on == b.on && FootprintsOverlap(a.footprint(), a.pose, b.footprint(), b.pose))
        return FailedPreconditionError("objects '" + a.id + "' and '" + b.id + "' overlap");
      if (a.on != b.on &&
          VerticalOverlap(scene.BaseHeight(a.id), a.height_m(), scene.BaseHeight(b.id),
                          b.height_m()) &&
          FootprintsOverlap(a.footprint(), a.pose, b.footprint(), b.pose))
        return FailedPreconditionError("objects '" + a.id + "' and '" + b.id +
                                       "' interpenetrate (different levels, overlapping heights)");
    }
  return Status::Ok();
}

Status CheckLevelRules(const TabletopTask& t) {
  const int n = static_cast<int>(t.scene.objects.size());
  const int lo[] = {0, 1, 4, 6, 9};
  const int hi[] = {0, 3, 5, 8, 1 << 20};
  if (t.level < 1 || t.level > 4) return FailedPreconditionError("level must be 1..4");
  if (n < lo[t.level] || n > hi[t.level])
    return FailedPreconditionError("level " + std::to_string(t.level) + " needs " +
                                   std::to_string(lo[t.level]) + ".." +
                                   (t.level == 4 ? std::string("") : std::to_string(hi[t.level])) +
                                   " objects, has " + std::to_string(n));
  std::set<std::string> cats;
  for (const auto& o : t.scene.objects) cats.insert(o.category);
  const bool unique = static_cast<int>(cats.size()) == n;
  if (t.level <= 2 && !unique) return FailedPreconditionError("levels 1-2 need unique categories");
  if (t.level >= 3 && unique) return FailedPreconditionError("levels 3-4 need a repeated category");
  auto stacked = [](const TabletopScene& s) {
    for (const auto& o : s.objects)
      if (o.on) return true;
    return false;
  };
  const bool any = stacked(t.scene) || (t.reference_layout && stacked(*t.reference_layout));
  if (t.level == 1 && any) return FailedPreconditionError("level 1 allows no stacking");
  if (t.level >= 2 && !any)
    return FailedPreconditionError("levels 2-4 need a stack in the initial scene or the goal");
  return Status::Ok();
}

}  // namespace spatialcot::sim
