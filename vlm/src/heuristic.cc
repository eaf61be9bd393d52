// The heuristic reasoner: turns the tabletop plan (heuristic_tabletop.cc) or the navigation
// choice (heuristic_navigation.cc) into a model-like answer in the fixed grammar, then parses that
// answer with ParseAnswer like any other backend's.
#include "spatialcot/vlm/heuristic.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "spatialcot/core/coord_text.h"
#include "spatialcot/vlm/heuristic_room_priors.h"
#include "spatialcot/vlm/parse.h"

namespace spatialcot::vlm {
namespace {

class HeuristicReasoner final : public Reasoner {
 public:
  explicit HeuristicReasoner(const HeuristicOptions& options) : options_(options) {
    options_.Validate();
  }

  std::string name() const override { return "heuristic"; }

  Result<ReasonerOutput> Propose(const ReasonerInput& input) override {
    switch (input.kind) {
      case TaskKind::kTabletop:
        return ProposeTabletop(input);
      case TaskKind::kNavigation:
        return ProposeNavigation(input);
      case TaskKind::kAlignment:
        break;
    }
    return FailedPreconditionError(
        "the heuristic reasoner answers tabletop and navigation inputs, not alignment queries");
  }

 private:
  Result<ReasonerOutput> ProposeTabletop(const ReasonerInput& input) const {
    if (input.scene_graph == nullptr || input.camera == nullptr) {
      return FailedPreconditionError(
          "the heuristic reasoner needs ReasonerInput::scene_graph and ::camera for tabletop "
          "tasks");
    }
    const SceneGraph& graph = *input.scene_graph;
    const PinholeCamera& camera = *input.camera;
    // The instruction as people write it, read against what the scene graph shows; the plan is
    // made for its template sentence.
    std::vector<std::string> seen;
    for (const auto& o : graph.objects) seen.push_back(o.category);
    SPATIALCOT_ASSIGN_OR_RETURN(const TabletopInstruction instruction,
                                UnderstandTabletopInstruction(input.instruction, seen));
    SPATIALCOT_ASSIGN_OR_RETURN(
        const HeuristicPlan plan,
        PlanTabletop(TabletopInstructionText(instruction), graph, options_, &camera));
    const Isometry3& X_FS = graph.support.X_FS;
    auto project = [&](const Vector3& p_S) -> Result<Vector2> {
      auto xy = camera.ProjectToNormalized(X_FS * p_S);
      if (!xy.ok()) {
        return xy.status().WithContext("heuristic: a planned point is not in front of the camera");
      }
      return ClampToImage(*xy);
    };
    ReasonerOutput out;
    if (plan.done) {
      out.action = ActionKind::kDone;
      out.thought = plan.intent + " Everything is already in place, so I am done.";
    } else {
      out.action = ActionKind::kMove;
      // Point at an object where it is seen (not at a centre covered by what stands on it or
      // hidden behind a taller object), as long as the earlier moves of the plan leave its view
      // unchanged: it has not moved, nothing was taken off it.
      std::set<int> moved_before;
      for (const HeuristicMove& m : plan.moves) {
        ImageMove im;
        SPATIALCOT_ASSIGN_OR_RETURN(im.start_norm, project(m.start_S));
        bool view_unchanged = !moved_before.count(m.object_id);
        for (const SceneObject& o : graph.objects) {
          if (o.on == m.object_id && moved_before.count(o.id)) view_unchanged = false;
        }
        if (view_unchanged) {
          if (const auto seen = VisiblePointOf(graph, m.object_id, im.start_norm)) {
            im.start_norm = *seen;
          }
        }
        SPATIALCOT_ASSIGN_OR_RETURN(im.end_norm, project(m.end_S));
        im.label = m.category;  // named as the paper's prompts do ("moving the [plate] from")
        out.layout.push_back(im);
        moved_before.insert(m.object_id);
      }
      out.move = out.layout.front();
      std::string thought = plan.intent + " " + plan.moves.front().reason;
      if (plan.moves.size() > 1) {
        std::vector<std::string> rest;
        for (size_t k = 1; k < plan.moves.size(); ++k) {
          rest.push_back(plan.moves[k].category.empty() ? "object" : plan.moves[k].category);
        }
        thought += " After that I still move the ";
        for (size_t k = 0; k < rest.size(); ++k) {
          thought += (k == 0 ? "" : (k + 1 == rest.size() ? " and the " : ", the ")) + rest[k];
        }
        thought += ".";
      }
      out.thought = thought;
      // Relations name objects by where they are now: a seen point nearest their top-face centres.
      for (const HeuristicRelation& r : plan.relations) {
        const SceneObject* a = graph.Find(r.subject);
        const SceneObject* b = graph.Find(r.reference);
        if (a == nullptr || b == nullptr) continue;
        IntendedRelation ir;
        ir.relation = r.relation;
        ir.margin_m = r.margin_m;
        ir.max_m = r.max_m;
        ir.subject_label = a->category;
        ir.reference_label = b->category;
        SPATIALCOT_ASSIGN_OR_RETURN(
            ir.subject_norm, project({a->footprint_pose_S.x, a->footprint_pose_S.y, a->height_m}));
        SPATIALCOT_ASSIGN_OR_RETURN(
            ir.reference_norm,
            project({b->footprint_pose_S.x, b->footprint_pose_S.y, b->height_m}));
        if (const auto seen = VisiblePointOf(graph, a->id, ir.subject_norm))
          ir.subject_norm = *seen;
        if (const auto seen = VisiblePointOf(graph, b->id, ir.reference_norm)) {
          ir.reference_norm = *seen;
        }
        out.relations.push_back(ir);
      }
      if (!options_.emit_plan) {
        out.layout.clear();
        out.relations.clear();
      }
    }
    return ParseOwn(out, input, TaskKind::kTabletop,
                    [&] { return FormatManipulationAnswer(out, input.with_rationale); });
  }

  Result<ReasonerOutput> ProposeNavigation(const ReasonerInput& input) const {
    if (input.navigation == nullptr) {
      return FailedPreconditionError(
          "the heuristic reasoner needs ReasonerInput::navigation (regions, visible objects, "
          "target) for navigation");
    }
    SPATIALCOT_ASSIGN_OR_RETURN(const HeuristicNavigationChoice choice,
                                PlanNavigation(*input.navigation, options_, input.history));
    const std::string thought = input.with_rationale ? choice.thought : "";
    const std::string& target = input.navigation->target_object;
    return ParseOwn({}, input, TaskKind::kNavigation, [&] {
      return choice.action == ActionKind::kAdjustView
                 ? FormatViewAdjustmentAnswer(thought, *choice.adjustment, target)
                 : FormatNavigationAnswer(thought, choice.goal_norm, target);
    });
  }

  // Writes the answer text and parses it back, as the planner does for a real model.
  template <typename Format>
  Result<ReasonerOutput> ParseOwn(const ReasonerOutput& mine, const ReasonerInput& input,
                                  TaskKind kind, Format format) const {
    std::string raw;
    try {
      raw = format();
    } catch (const std::invalid_argument& e) {
      return InternalError(std::string("heuristic: cannot write its answer: ") + e.what());
    }
    ParseOptions po;
    po.format = CoordFormat::kNormalized;
    po.kind = kind;
    if (input.camera) {
      po.image_width_px = input.camera->width_px();
      po.image_height_px = input.camera->height_px();
    }
    auto parsed = ParseAnswer(raw, po);
    if (!parsed.ok()) {
      return InternalError("heuristic: its own answer does not parse (" +
                           parsed.status().message() + "): " + raw);
    }
    ReasonerOutput out = std::move(parsed).value();
    // The grammar carries no margins: keep the ones the heuristic meant.
    for (size_t i = 0; i < out.relations.size() && i < mine.relations.size(); ++i) {
      if (out.relations[i].relation == mine.relations[i].relation) {
        out.relations[i].margin_m = mine.relations[i].margin_m;
        out.relations[i].max_m = mine.relations[i].max_m;
      }
    }
    out.raw_text = raw;
    return out;
  }

  HeuristicOptions options_;
};

}  // namespace

std::unique_ptr<Reasoner> MakeHeuristicReasoner(const HeuristicOptions& options) {
  return std::make_unique<HeuristicReasoner>(options);
}

}  // namespace spatialcot::vlm
