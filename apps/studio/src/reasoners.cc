#include "reasoners.h"

#include <stdexcept>

#include "spatialcot/vlm/heuristic.h"
#include "spatialcot/vlm/noise.h"
#include "spatialcot/vlm/openai.h"
#include "spatialcot/vlm/parse.h"
#include "spatialcot/vlm/replay.h"

namespace spatialcot::studio {

Reply MakeReasoner(const Json& spec, double noise_sigma, const DataFolders& folders,
                   std::unique_ptr<vlm::Reasoner>* out) {
  if (!spec.is_object()) return Reply::Error(400, "invalid_argument", "field 'reasoner': expected an object");
  STUDIO_ASSIGN_OR_REPLY(const std::string kind, StringField(spec, "kind", "heuristic"));
  STUDIO_ASSIGN_OR_REPLY(const std::string format_name, StringField(spec, "coord_format", "normalized"));
  STUDIO_ASSIGN_OR_REPLY(const vlm::CoordFormat format, vlm::ParseCoordFormat(format_name));
  std::unique_ptr<vlm::Reasoner> r;
  if (kind == "heuristic") {
    r = vlm::MakeHeuristicReasoner();
  } else if (kind == "openai") {
    vlm::OpenAiOptions o;
    STUDIO_ASSIGN_OR_REPLY(o.model, StringField(spec, "model", ""));
    STUDIO_ASSIGN_OR_REPLY(o.base_url, StringField(spec, "base_url", o.base_url));
    STUDIO_ASSIGN_OR_REPLY(o.timeout_s, NumberField(spec, "timeout_s", o.timeout_s));
    STUDIO_ASSIGN_OR_REPLY(o.temperature, NumberField(spec, "temperature", o.temperature));
    STUDIO_ASSIGN_OR_REPLY(o.max_tokens, IntField(spec, "max_tokens", o.max_tokens));
    o.coord_format = format;
    if (o.model.empty()) {
      return Reply::Error(400, "invalid_argument", "reasoner openai needs \"model\"");
    }
    try {
      r = vlm::MakeOpenAiReasoner(o);
    } catch (const std::invalid_argument& e) {
      return Reply::Error(400, "invalid_argument", e.what());
    }
  } else if (kind == "replay") {
    STUDIO_ASSIGN_OR_REPLY(const std::string path, StringField(spec, "path", ""));
    std::filesystem::path file;
    if (Reply found = folders.Resolve(path, &file); !found.ok()) return found;
    vlm::ReplayOptions o;
    o.format = format;
    STUDIO_ASSIGN_OR_REPLY(r, vlm::LoadReplayReasoner(file, o));
  } else {
    return Reply::Error(400, "invalid_argument",
                        "unknown reasoner '" + kind + "' (heuristic, openai, replay)");
  }
  if (noise_sigma > 0.0) {
    vlm::NoiseOptions n;
    n.sigma = noise_sigma;
    try {
      r = vlm::MakeNoisyReasoner(std::move(r), n);
    } catch (const std::invalid_argument& e) {
      return Reply::Error(400, "invalid_argument", e.what());
    }
  }
  *out = std::move(r);
  return Reply::Ok(Json::object());
}

GatedReasoner::GatedReasoner(std::shared_ptr<vlm::Reasoner> inner, Job& job)
    : inner_(std::move(inner)), job_(job) {}

std::string GatedReasoner::name() const { return inner_->name(); }

Result<vlm::ReasonerOutput> GatedReasoner::Propose(const vlm::ReasonerInput& input) {
  // The view the answer is for; the job waits with it for the page's control in step mode.
  Json view{{"step", input.step}};
  view["image"] = input.image != nullptr ? PngDataUrl(*input.image) : "";
  const GateDecision decision = job_.Wait(std::move(view));
  switch (decision.kind) {
    case GateDecision::Kind::kCancel:
      return UnavailableError("cancelled");
    case GateDecision::Kind::kGoTo: {
      vlm::ReasonerOutput out;
      out.action = vlm::ActionKind::kGoTo;
      out.points = {decision.point_norm};
      out.thought = "(the subgoal was chosen in the studio)";
      const std::string target =
          input.navigation != nullptr ? input.navigation->target_object : std::string("target");
      out.raw_text = vlm::FormatNavigationAnswer(out.thought, decision.point_norm, target);
      return out;
    }
    case GateDecision::Kind::kAnswer:
      break;
  }
  return inner_->Propose(input);
}

}  // namespace spatialcot::studio
