// The reasoner a request asks for ({"kind": "heuristic" | "openai" | "replay", ...}, docs/studio.md)
// and, for house jobs, the gate that lets the page step the episode or answer a step itself.
#pragma once

#include <memory>

#include "files.h"
#include "jobs.h"
#include "reply.h"
#include "spatialcot/vlm/reasoner.h"

namespace spatialcot::studio {

/// The backend of `spec` wrapped in the noise wrapper when `noise_sigma` > 0. Replay files must
/// lie in the data folders. On success `*out` is set and the reply is OK.
Reply MakeReasoner(const Json& spec, double noise_sigma, const DataFolders& folders,
                   std::unique_ptr<vlm::Reasoner>* out);

/// Before each answer: shows the view the answer is for as a "view" event, waits at the job's
/// gate, then lets the inner reasoner answer, or answers "go to" the page's point, or "cancelled".
class GatedReasoner : public vlm::Reasoner {
 public:
  GatedReasoner(std::shared_ptr<vlm::Reasoner> inner, Job& job);
  Result<vlm::ReasonerOutput> Propose(const vlm::ReasonerInput& input) override;
  std::string name() const override;

 private:
  std::shared_ptr<vlm::Reasoner> inner_;
  Job& job_;
};

}  // namespace spatialcot::studio
