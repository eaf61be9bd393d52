// The `replay` backend and the recording wrapper. A replay file is JSONL, one record per answer:
//   {"episode_id": "ep-3", "step": 2, "prompt_id": "manipulation.cot", "answer": "Thought: ...",
//    "format": "normalized", "image_size": [640, 480], "kind": "tabletop", "prompt": "...",
//    "backend": "openai:qwen2-vl-7b"}
// keyed by (episode_id, step, prompt_id); only episode_id, step and answer are required. A
// record without prompt_id matches any prompt id. A record may hold "error": {"code":
// "unavailable", "message": "..."} instead of an answer: replay then returns that error, so
// recorded failures replay too. See docs/vlm.md.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "spatialcot/vlm/parse.h"
#include "spatialcot/vlm/reasoner.h"

namespace spatialcot::vlm {

struct ReplayOptions {
  /// Format of answers whose record has no "format".
  CoordFormat format = CoordFormat::kNormalized;
  /// When a record has "prompt", require it to equal the input's prompt (kFailedPrecondition
  /// otherwise: the prompt changed since the recording).
  bool check_prompt = true;
};

/// Loads `jsonl` now; a load error (missing file, bad line, duplicate key) is returned by every
/// Propose call (use LoadReplayReasoner to see it at once). name() is "replay:<file name>".
/// Propose: kNotFound when no record matches, else the record's answer parsed with ParseAnswer
/// (the input's kind; the record's format and image size, else the options' and the input
/// image's).
std::unique_ptr<Reasoner> MakeReplayReasoner(const std::filesystem::path& jsonl,
                                             const ReplayOptions& options = {});
/// As MakeReplayReasoner, but returns the load error.
Result<std::unique_ptr<Reasoner>> LoadReplayReasoner(const std::filesystem::path& jsonl,
                                                     const ReplayOptions& options = {});

/// How many answers of a replay file parse (to score answers produced elsewhere).
struct ReplayParseReport {
  struct Failure {
    int line = 0;
    std::string episode_id;
    int step = 0;
    Status status;
  };
  int records = 0;
  int parsed = 0;
  int recorded_errors = 0;  // records holding an "error" instead of an answer
  std::vector<Failure> failures;
  /// "204 records: 150 parsed, 4 recorded errors, 50 unparsable".
  std::string BriefReport() const;
};

/// Parses every answer of `jsonl` with its record's kind ("tabletop" when absent), format and
/// image size. Load errors as LoadReplayReasoner.
Result<ReplayParseReport> ParseReplayFile(const std::filesystem::path& jsonl,
                                          const ReplayOptions& options = {});

struct RecordingOptions {
  /// Written as each record's "format" (the inner backend's coordinate format).
  CoordFormat format = CoordFormat::kNormalized;
  /// Start a new file (true) or append to an existing one.
  bool truncate = true;
  /// Also write the rendered prompt (makes replay check it) and the instruction.
  bool write_prompt = true;
};

/// Forwards to `inner` and appends one replay record per Propose call (answers and errors),
/// flushed at once. name() is the inner name.
class RecordingReasoner : public Reasoner {
 public:
  /// Throws std::runtime_error when the file cannot be opened.
  RecordingReasoner(std::unique_ptr<Reasoner> inner, const std::filesystem::path& jsonl,
                    const RecordingOptions& options = {});
  ~RecordingReasoner() override;
  Result<ReasonerOutput> Propose(const ReasonerInput& input) override;
  std::string name() const override;
  /// Records written so far.
  int records() const { return records_; }

 private:
  struct Impl;
  std::unique_ptr<Reasoner> inner_;
  std::unique_ptr<Impl> impl_;
  RecordingOptions options_;
  int records_ = 0;
};

}  // namespace spatialcot::vlm
