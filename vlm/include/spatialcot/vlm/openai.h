// The `openai` backend: OpenAI-compatible chat completions (vLLM, llama.cpp's server, Ollama's
// /v1, OpenAI). The image goes as a base64 PNG data URI in an `image_url` part; the answer is
// parsed with ParseAnswer in the model's coordinate format. See docs/vlm.md.
#pragma once

#include <memory>
#include <string>

#include "spatialcot/vlm/parse.h"
#include "spatialcot/vlm/reasoner.h"

namespace spatialcot::vlm {

struct OpenAiOptions {
  /// Up to and including the API version path; "/chat/completions" is appended. http or https.
  std::string base_url = "http://127.0.0.1:8000/v1";
  /// The served model name (required).
  std::string model;
  /// Environment variable holding the API key; sent as "Authorization: Bearer <key>" when set
  /// and not empty (local servers need none).
  std::string api_key_env = "OPENAI_API_KEY";
  double temperature = 0.0;
  int max_tokens = 512;
  /// Connect, read and write timeout of one attempt, seconds.
  double timeout_s = 60.0;
  /// Extra attempts after the first on timeouts, refused connections, 5xx and 429.
  int max_retries = 3;
  /// Wait before the first retry; doubles on each further retry (a 429's Retry-After, when
  /// larger, wins, capped at backoff_max_s).
  double backoff_initial_s = 0.5;
  double backoff_max_s = 30.0;
  /// How the model writes coordinates (Qwen2-VL/Qwen3-VL kQwen1000, Qwen2.5-VL kPixels, Molmo
  /// kMolmo, most others kNormalized).
  CoordFormat coord_format = CoordFormat::kNormalized;
  /// Structured output: "" (none); "json_schema" (response_format json_schema: OpenAI, vLLM,
  /// Ollama >= 0.5, recent llama.cpp); "guided_json" / "regex" (vLLM's guided_json /
  /// guided_regex); "llama_json_schema" / "grammar" (llama.cpp server's top-level json_schema /
  /// GBNF grammar). Alignment prompts are never constrained.
  std::string structured;
  /// Send the episode's previous answers (ReasonerInput::history) as a second text part.
  bool include_history = false;
  /// A JSON object merged into the request body (server-specific parameters), or "".
  std::string extra_body_json;

  /// Throws std::invalid_argument for an empty model, a base_url that is not http(s), negative
  /// or non-finite numbers, or an unknown `structured` value.
  void Validate() const;
};

/// Creates the backend (calls options.Validate()). name() is "openai:<model>".
std::unique_ptr<Reasoner> MakeOpenAiReasoner(const OpenAiOptions& options);

/// The request body MakeOpenAiReasoner sends for `input` (exposed for tests and logs).
/// kInvalidArgument when the image cannot be encoded or extra_body_json is not an object.
Result<std::string> BuildChatRequest(const OpenAiOptions& options, const ReasonerInput& input);

/// The assistant text of a chat-completions response body. kInvalidArgument for malformed JSON,
/// an error object, empty `choices`, or missing/empty content (names a refusal or a
/// finish_reason "length" when there is one).
Result<std::string> ExtractChatContent(const std::string& response_body);

}  // namespace spatialcot::vlm
