#include "spatialcot/sim/predicates.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include "spatialcot/core/relations.h"

namespace spatialcot::sim {
namespace {

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

// Result of one subject-reference pair.
struct PairResult {
  bool holds = false;
  double violation_m = 0.0;
  std::string detail;
};

PairResult CheckPair(const Predicate& p, const TableObject& s, const TableObject& r) {
  PairResult out;
  if (p.relation == Relation::kOn) {
    out.holds = s.on.has_value() && *s.on == r.id;
    out.violation_m = out.holds ? 0.0 : std::max(1e-3, (s.pose.p() - r.pose.p()).norm());
    out.detail = s.id + " on " + r.id + ": stands on " + (s.on ? *s.on : std::string("table"));
    return out;
  }
  if (!IsPairRelation(p.relation)) {
    out.detail = "not a binary relation";
    return out;
  }
  // The one meaning of the relation (core/relations.h).
  const double value = PairRelationValue(p, s.footprint(), s.pose, r.footprint(), r.pose);
  out.holds = value >= 0.0;
  out.violation_m = std::max(0.0, -value);
  const std::string head = s.id + " " + RelationName(p.relation) + " " + r.id;
  if (p.relation == Relation::kNear) {
    const double d = (s.pose.p() - r.pose.p()).norm();
    out.detail = s.id + " near " + r.id + ": distance " + Fmt(d) + " m in [" + Fmt(p.min_m) + ", " +
                 Fmt(p.max_m) + "]";
  } else if (IsAngularRelation(p.relation)) {
    out.detail = head + ": angle " + Fmt(p.tolerance_rad - value) +
                 " rad <= " + Fmt(p.tolerance_rad) + " rad";
  } else {
    out.detail = head + ": gap " + Fmt(value + p.margin_m) + " m >= " + Fmt(p.margin_m) + " m";
  }
  return out;
}

// Maximum bipartite matching (Kuhn); ok[i][j]: subject i may take reference j.
bool MatchAll(const std::vector<std::vector<bool>>& ok, size_t n_refs,
              std::vector<int>* assignment) {
  std::vector<int> ref_owner(n_refs, -1);
  std::function<bool(size_t, std::vector<bool>&)> augment = [&](size_t i, std::vector<bool>& seen) {
    for (size_t j = 0; j < n_refs; ++j) {
      if (!ok[i][j] || seen[j]) continue;
      seen[j] = true;
      if (ref_owner[j] < 0 || augment(static_cast<size_t>(ref_owner[j]), seen)) {
        ref_owner[j] = static_cast<int>(i);
        return true;
      }
    }
    return false;
  };
  for (size_t i = 0; i < ok.size(); ++i) {
    std::vector<bool> seen(n_refs, false);
    if (!augment(i, seen)) return false;
  }
  assignment->assign(ok.size(), -1);
  for (size_t j = 0; j < n_refs; ++j)
    if (ref_owner[j] >= 0) (*assignment)[static_cast<size_t>(ref_owner[j])] = static_cast<int>(j);
  return true;
}

std::vector<const TableObject*> Resolve(const std::vector<std::string>& ids,
                                        const TabletopScene& scene, std::string* missing) {
  std::vector<const TableObject*> out;
  if (ids.empty()) {
    for (const auto& o : scene.objects) out.push_back(&o);
    return out;
  }
  for (const auto& id : ids) {
    const TableObject* o = scene.Find(id);
    if (o == nullptr) {
      *missing = id;
      return {};
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace

Vector2 FootprintHalfExtentsT(const TableObject& o) {
  return FootprintHalfExtents(o.footprint(), o.pose);
}

bool FootprintContainsPoint(const TableObject& o, const Vector2& p_T) {
  return spatialcot::FootprintContainsPoint(o.footprint(), o.pose, p_T);
}

PredicateCheck CheckPredicate(const Predicate& p, const TabletopScene& scene) {
  PredicateCheck out;
  out.predicate = p;
  std::string missing;
  const std::string name = RelationName(p.relation);
  auto fail_missing = [&](const std::string& id) {
    out.holds = false;
    out.violation_m = 1.0;
    out.detail = name + ": no object '" + id + "' in the scene";
    return out;
  };

  switch (p.relation) {
    case Relation::kLeftOf:
    case Relation::kRightOf:
    case Relation::kInFrontOf:
    case Relation::kBehind:
    case Relation::kNear:
    case Relation::kParallel:
    case Relation::kFacing:
    case Relation::kOn: {
      if (p.subjects.empty()) {
        out.detail = name + ": no subjects";
        out.violation_m = 1.0;
        return out;
      }
      auto subjects = Resolve(p.subjects, scene, &missing);
      if (!missing.empty()) return fail_missing(missing);
      if (!p.reference.empty() || p.references.empty()) {
        const std::string ref = p.reference;
        if (p.relation == Relation::kOn && ref == "table") {
          out.holds = true;
          std::vector<std::string> bad;
          for (const TableObject* s : subjects) {
            if (s->on) {
              out.holds = false;
              bad.push_back(s->id + " is on " + *s->on);
            }
          }
          out.violation_m = out.holds ? 0.0 : 1.0;
          out.detail = Join(p.subjects) + " on table" + (bad.empty() ? "" : ": " + Join(bad));
          return out;
        }
        const TableObject* r = scene.Find(ref);
        if (r == nullptr) return fail_missing(ref);
        out.holds = true;
        for (const TableObject* s : subjects) {
          const PairResult pr = CheckPair(p, *s, *r);
          out.holds = out.holds && pr.holds;
          out.violation_m = std::max(out.violation_m, pr.violation_m);
          out.detail += (out.detail.empty() ? "" : "; ") + pr.detail;
        }
        return out;
      }
      // One-to-one matching against `references`.
      auto refs = Resolve(p.references, scene, &missing);
      if (!missing.empty()) return fail_missing(missing);
      std::vector<std::vector<bool>> ok(subjects.size(), std::vector<bool>(refs.size()));
      std::vector<double> best(subjects.size(), std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < subjects.size(); ++i) {
        for (size_t j = 0; j < refs.size(); ++j) {
          if (subjects[i] == refs[j]) continue;
          const PairResult pr = CheckPair(p, *subjects[i], *refs[j]);
          ok[i][j] = pr.holds;
          best[i] = std::min(best[i], pr.violation_m);
        }
      }
      std::vector<int> assignment;
      out.holds = subjects.size() <= refs.size() && MatchAll(ok, refs.size(), &assignment);
      if (out.holds) {
        for (size_t i = 0; i < subjects.size(); ++i) {
          out.detail +=
              (out.detail.empty() ? "" : "; ") +
              CheckPair(p, *subjects[i], *refs[static_cast<size_t>(assignment[i])]).detail;
        }
      } else {
        for (double b : best)
          out.violation_m = std::max(out.violation_m, std::isfinite(b) ? b : 1.0);
        if (out.violation_m <= 0.0) out.violation_m = 1e-3;  // each fits, but not one-to-one
        out.detail = Join(p.subjects) + " " + name + " distinct ones of {" + Join(p.references) +
                     "}: no one-to-one matching";
      }
      return out;
    }
    case Relation::kInside:
    case Relation::kOutside: {
      auto subjects = Resolve(p.subjects, scene, &missing);
      if (!missing.empty()) return fail_missing(missing);
      if (p.region_T.size() < 3) {
        out.detail = name + ": the region needs at least 3 vertices";
        out.violation_m = 1.0;
        return out;
      }
      out.holds = true;
      std::vector<std::string> bad;
      for (const TableObject* s : subjects) {
        double v = 0.0;
        if (p.relation == Relation::kInside) {
          v = std::max(0.0, FootprintExcursion(s->footprint(), s->pose, p.region_T));
        } else {
          v = std::max(0.0, -FootprintRegionSeparation(s->footprint(), s->pose, p.region_T));
        }
        if (v > 0.0) {
          out.holds = false;
          bad.push_back(s->id + " by " + Fmt(v) + " m");
        }
        out.violation_m = std::max(out.violation_m, v);
      }
      out.detail = (p.subjects.empty() ? std::string("all objects") : Join(p.subjects)) + " " +
                   name + " region" + (bad.empty() ? "" : ": " + Join(bad));
      return out;
    }
    case Relation::kAligned: {
      auto subjects = Resolve(p.subjects, scene, &missing);
      if (!missing.empty()) return fail_missing(missing);
      std::vector<Vector2> c;
      for (const TableObject* s : subjects) c.push_back(s->pose.p());
      const double value = AlignedValue(c, p.axis, p.tolerance_m);
      const double hw = p.tolerance_m - value;
      out.holds = value >= 0.0;
      out.violation_m = std::max(0.0, -value);
      out.detail = Join(p.subjects) + " aligned along " + p.axis + ": half-width " + Fmt(hw) +
                   " m <= " + Fmt(p.tolerance_m) + " m";
      return out;
    }
    case Relation::kWithinTable: {
      auto subjects = Resolve(p.subjects, scene, &missing);
      if (!missing.empty()) return fail_missing(missing);
      out.holds = true;
      std::vector<std::string> bad;
      for (const TableObject* s : subjects) {
        const double e = FootprintExcursion(s->footprint(), s->pose, scene.table.polygon_T);
        if (e > 0.0) {
          out.holds = false;
          bad.push_back(s->id + " sticks out " + Fmt(e) + " m");
        }
        out.violation_m = std::max(out.violation_m, std::max(0.0, e));
      }
      out.detail = "within table" + (bad.empty() ? std::string() : ": " + Join(bad));
      return out;
    }
    case Relation::kNoOverlap: {
      auto subjects = Resolve(p.subjects, scene, &missing);
      if (!missing.empty()) return fail_missing(missing);
      out.holds = true;
      std::vector<std::string> bad;
      for (size_t i = 0; i < subjects.size(); ++i) {
        for (size_t j = i + 1; j < subjects.size(); ++j) {
          const TableObject& a = *subjects[i];
          const TableObject& b = *subjects[j];
          if (a.on != b.on) continue;  // different levels
          const double d = FootprintSignedDistance(a.footprint(), a.pose, b.footprint(), b.pose);
          if (d < 0.0) {
            out.holds = false;
            bad.push_back(a.id + "/" + b.id + " by " + Fmt(-d) + " m");
            out.violation_m = std::max(out.violation_m, -d);
          }
        }
      }
      out.detail = "no overlap" + (bad.empty() ? std::string() : ": " + Join(bad));
      return out;
    }
  }
  out.detail = "unknown relation";
  out.violation_m = 1.0;
  return out;
}

GoalCheck CheckGoal(const Goal& goal, const TabletopScene& scene) {
  GoalCheck best;
  size_t best_failures = std::numeric_limits<size_t>::max();
  for (size_t a = 0; a < goal.any_of.size(); ++a) {
    std::vector<PredicateCheck> checks;
    size_t failures = 0;
    for (const auto& p : goal.any_of[a]) {
      checks.push_back(CheckPredicate(p, scene));
      if (!checks.back().holds) ++failures;
    }
    if (failures < best_failures) {
      best_failures = failures;
      best.alternative = static_cast<int>(a);
      best.checks = std::move(checks);
      best.holds = failures == 0;
      if (best.holds) break;
    }
  }
  return best;
}

std::string GoalCheck::Summary() const {
  std::ostringstream os;
  os << (holds ? "goal holds" : "goal does not hold") << " (alternative " << alternative << ")\n";
  for (const auto& c : checks) {
    os << (c.holds ? "[ok]   " : "[FAIL] ") << RelationName(c.predicate.relation) << ": "
       << c.detail;
    if (!c.holds) os << " (violation " << Fmt(c.violation_m) << " m)";
    os << "\n";
  }
  return os.str();
}

Predicate MakeBinary(Relation relation, const std::string& subject, const std::string& reference,
                     double margin_m) {
  Predicate p;
  p.relation = relation;
  p.subjects = {subject};
  p.reference = reference;
  p.margin_m = margin_m;
  return p;
}

Predicate MakeMatched(Relation relation, std::vector<std::string> subjects,
                      std::vector<std::string> references, double margin_m) {
  Predicate p;
  p.relation = relation;
  p.subjects = std::move(subjects);
  p.references = std::move(references);
  p.margin_m = relation == Relation::kNear || relation == Relation::kOn ? 0.0 : margin_m;
  return p;
}

Predicate MakeNear(const std::string& subject, const std::string& reference, double max_m,
                   double min_m) {
  Predicate p;
  p.relation = Relation::kNear;
  p.subjects = {subject};
  p.reference = reference;
  p.min_m = min_m;
  p.max_m = max_m;
  return p;
}

Predicate MakeOn(const std::string& subject, const std::string& reference) {
  Predicate p;
  p.relation = Relation::kOn;
  p.subjects = {subject};
  p.reference = reference;
  return p;
}

Predicate MakeOnTable(std::vector<std::string> subjects) {
  Predicate p;
  p.relation = Relation::kOn;
  p.subjects = std::move(subjects);
  p.reference = "table";
  return p;
}

Predicate MakeInside(std::vector<std::string> subjects, Polygon2 region_T) {
  Predicate p;
  p.relation = Relation::kInside;
  p.subjects = std::move(subjects);
  p.region_T = std::move(region_T);
  return p;
}

Predicate MakeOutside(std::vector<std::string> subjects, Polygon2 region_T) {
  Predicate p;
  p.relation = Relation::kOutside;
  p.subjects = std::move(subjects);
  p.region_T = std::move(region_T);
  return p;
}

Predicate MakeAligned(std::vector<std::string> subjects, const std::string& axis,
                      double tolerance_m) {
  Predicate p;
  p.relation = Relation::kAligned;
  p.subjects = std::move(subjects);
  p.axis = axis;
  p.tolerance_m = tolerance_m;
  return p;
}

Predicate MakeWithinTable() {
  Predicate p;
  p.relation = Relation::kWithinTable;
  return p;
}

Predicate MakeNoOverlap() {
  Predicate p;
  p.relation = Relation::kNoOverlap;
  return p;
}

}  // namespace spatialcot::sim
