#include "spatialcot/vlm/noise.h"

#include <cmath>
#include <regex>
#include <stdexcept>

#include "spatialcot/core/coord_text.h"
#include "spatialcot/core/random.h"
#include "spatialcot/vlm/parse.h"

namespace spatialcot::vlm {
namespace {

uint64_t Fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

/// The text after "to find the" in a navigation answer ("dishwasher"), or "".
std::string NavigationTarget(const std::string& raw) {
  static const std::regex kFind(R"(to find (?:the |a |an )?([^.\n\]]+))", std::regex::icase);
  std::smatch m;
  std::string last;
  for (auto it = std::sregex_iterator(raw.begin(), raw.end(), kFind); it != std::sregex_iterator();
       ++it) {
    last = (*it)[1].str();
  }
  while (!last.empty() && (last.back() == ' ' || last.back() == '"')) last.pop_back();
  return last;
}

class NoisyReasoner : public Reasoner {
 public:
  NoisyReasoner(std::unique_ptr<Reasoner> inner, const NoiseOptions& options)
      : inner_(std::move(inner)), options_(options) {}

  Result<ReasonerOutput> Propose(const ReasonerInput& input) override {
    SPATIALCOT_ASSIGN_OR_RETURN(ReasonerOutput out, inner_->Propose(input));
    const uint64_t stream =
        Fnv1a(input.episode_id) ^
        (static_cast<uint64_t>(static_cast<uint32_t>(input.step)) * 0x9E3779B97F4A7C15ULL);
    RandomGenerator rng = RandomGenerator(options_.seed).Fork(stream);
    const std::string original = out.raw_text;
    switch (out.action) {
      case ActionKind::kMove:
      case ActionKind::kDone:
        PerturbManipulation(rng, &out);
        out.raw_text = FormatManipulationAnswer(out, !out.thought.empty());
        break;
      case ActionKind::kGoTo: {
        if (rng.Bernoulli(options_.hallucinate_prob) && !out.points.empty()) {
          out.points[0] = RandomPoint(rng);
        }
        for (auto& p : out.points) p = Jitter(rng, p);
        std::string target = NavigationTarget(original);
        if (target.empty()) target = "target";
        out.raw_text = FormatNavigationAnswer(out.thought, out.points.front(), target);
        break;
      }
      case ActionKind::kPoints: {
        std::vector<Vector2> kept;
        for (const auto& p : out.points)
          if (!rng.Bernoulli(options_.omit_prob)) kept.push_back(Jitter(rng, p));
        if (rng.Bernoulli(options_.hallucinate_prob)) {
          const auto at = static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(kept.size())));
          kept.insert(kept.begin() + static_cast<std::ptrdiff_t>(at), RandomPoint(rng));
        }
        out.points = kept;
        const std::string list = FormatPointList(out.points);
        out.raw_text = out.answer.empty()
                           ? (out.points.size() == 1 ? FormatPoint(out.points[0]) : list)
                           : "Detected " + out.answer + "(s): " + list;
        break;
      }
      case ActionKind::kAnswer:
      case ActionKind::kAdjustView:
        break;  // no coordinates: a view adjustment passes through unchanged
    }
    return out;
  }

  std::string name() const override { return "noisy(" + inner_->name() + ")"; }

 private:
  Vector2 Jitter(RandomGenerator& rng, const Vector2& p) const {
    if (options_.sigma <= 0) return p;
    return ClampToImage(
        Vector2(p.x() + rng.Normal(0.0, options_.sigma), p.y() + rng.Normal(0.0, options_.sigma)));
  }

  static Vector2 RandomPoint(RandomGenerator& rng) { return {rng.Uniform(), rng.Uniform()}; }

  ImageMove PerturbMove(RandomGenerator& rng, ImageMove m) const {
    if (rng.Bernoulli(options_.swap_prob)) std::swap(m.start_norm, m.end_norm);
    m.start_norm = Jitter(rng, m.start_norm);
    m.end_norm = Jitter(rng, m.end_norm);
    return m;
  }

  void PerturbManipulation(RandomGenerator& rng, ReasonerOutput* out) const {
    // The moves the model intends, the next one first.
    std::vector<ImageMove> moves = out->layout;
    if (moves.empty() && out->move) moves.push_back(*out->move);
    const bool had_layout = !out->layout.empty();
    std::vector<ImageMove> kept;
    for (const auto& m : moves)
      if (!rng.Bernoulli(options_.omit_prob)) kept.push_back(PerturbMove(rng, m));
    if (rng.Bernoulli(options_.hallucinate_prob)) {
      const ImageMove fake{RandomPoint(rng), RandomPoint(rng)};
      if (had_layout || kept.empty()) {
        const auto at = static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(kept.size())));
        kept.insert(kept.begin() + static_cast<std::ptrdiff_t>(at), fake);
      } else {
        kept.front().start_norm = fake.start_norm;  // picks where there may be no object
      }
    }
    std::vector<IntendedRelation> relations;
    for (auto r : out->relations) {
      if (rng.Bernoulli(options_.omit_prob)) continue;
      r.subject_norm = Jitter(rng, r.subject_norm);
      r.reference_norm = Jitter(rng, r.reference_norm);
      relations.push_back(r);
    }
    out->relations = relations;
    if (kept.empty()) {
      out->action = ActionKind::kDone;
      out->move.reset();
      out->layout.clear();
      return;
    }
    out->action = ActionKind::kMove;
    out->move = kept.front();
    out->layout = had_layout || kept.size() > 1 ? kept : std::vector<ImageMove>{};
  }

  std::unique_ptr<Reasoner> inner_;
  NoiseOptions options_;
};

}  // namespace

void NoiseOptions::Validate() const {
  auto prob = [](double p, const char* name) {
    if (!std::isfinite(p) || p < 0 || p > 1) {
      throw std::invalid_argument(std::string("NoiseOptions: ") + name + " must be in [0, 1]");
    }
  };
  if (!std::isfinite(sigma) || sigma < 0) {
    throw std::invalid_argument("NoiseOptions: sigma must be finite and >= 0");
  }
  prob(hallucinate_prob, "hallucinate_prob");
  prob(omit_prob, "omit_prob");
  prob(swap_prob, "swap_prob");
}

std::unique_ptr<Reasoner> MakeNoisyReasoner(std::unique_ptr<Reasoner> inner,
                                            const NoiseOptions& options) {
  options.Validate();
  if (inner == nullptr) throw std::invalid_argument("MakeNoisyReasoner: inner is null");
  return std::make_unique<NoisyReasoner>(std::move(inner), options);
}

}  // namespace spatialcot::vlm
