// A noise wrapper around any backend, to emulate weaker VLMs in ablations.
#pragma once

#include <cstdint>
#include <memory>

#include "spatialcot/vlm/reasoner.h"

namespace spatialcot::vlm {

struct NoiseOptions {
  /// Gaussian standard deviation added to every coordinate (move start/end, plan, relations,
  /// points), normalized image units; results are clamped into [0, 1].
  double sigma = 0.0;
  /// Probability per answer of a hallucinated object: a random extra move inserted into the
  /// plan (the next move when there is no plan: its start becomes a random point; a "done"
  /// becomes a random move), or a random extra point (kPoints), or a random subgoal (kGoTo).
  double hallucinate_prob = 0.0;
  /// Probability per move / point / relation of leaving it out (a kMove that loses every move
  /// becomes kDone; a kGoTo keeps its point).
  double omit_prob = 0.0;
  /// Probability per move of swapping its start and end.
  double swap_prob = 0.0;
  uint64_t seed = 0;
  /// Throws std::invalid_argument for a negative or non-finite sigma or a probability outside
  /// [0, 1].
  void Validate() const;
};

/// Perturbs the inner backend's outputs. The random stream is seeded by (seed, episode_id, step),
/// so a run is reproducible and independent of call order. raw_text is rewritten in the fixed
/// grammar (parse.h) to match the perturbed output. Go-to answers are perturbed; view
/// adjustments (kAdjustView) and alignment words pass through unchanged. Errors of the inner
/// backend pass through.
/// name() is "noisy(<inner>)". Calls options.Validate().
std::unique_ptr<Reasoner> MakeNoisyReasoner(std::unique_ptr<Reasoner> inner,
                                            const NoiseOptions& options);

}  // namespace spatialcot::vlm
