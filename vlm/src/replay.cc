#include "spatialcot/vlm/replay.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "spatialcot/core/io.h"
#include "spatialcot/vlm/parse.h"

namespace spatialcot::vlm {
namespace {

using Json = nlohmann::json;

std::string CodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
    case StatusCode::kNotFound:
      return "not_found";
    case StatusCode::kOutOfRange:
      return "out_of_range";
    case StatusCode::kInfeasible:
      return "infeasible";
    case StatusCode::kUnavailable:
      return "unavailable";
    case StatusCode::kFailedPrecondition:
      return "failed_precondition";
    case StatusCode::kIoError:
      return "io_error";
    case StatusCode::kInternal:
      return "internal";
  }
  return "internal";
}

StatusCode CodeFromName(const std::string& name) {
  for (StatusCode c :
       {StatusCode::kInvalidArgument, StatusCode::kNotFound, StatusCode::kOutOfRange,
        StatusCode::kInfeasible, StatusCode::kUnavailable, StatusCode::kFailedPrecondition,
        StatusCode::kIoError, StatusCode::kInternal}) {
    if (CodeName(c) == name) return c;
  }
  return StatusCode::kInternal;
}

std::string Key(const std::string& episode, int step, const std::string& prompt_id) {
  return episode + '\x1f' + std::to_string(step) + '\x1f' + prompt_id;
}

struct Record {
  int line = 0;
  std::string episode_id;
  int step = 0;
  TaskKind kind = TaskKind::kTabletop;
  std::string answer;
  std::optional<Status> error;
  std::optional<CoordFormat> format;
  int width = 0, height = 0;
  std::optional<std::string> prompt;
};

class ReplayReasoner : public Reasoner {
 public:
  ReplayReasoner(std::filesystem::path path, ReplayOptions options)
      : path_(std::move(path)), options_(options) {
    load_status_ = Load();
  }

  const Status& load_status() const { return load_status_; }

  ReplayParseReport ParseAll() const {
    std::vector<const Record*> ordered;
    for (const auto& [key, r] : records_) ordered.push_back(&r);
    std::sort(ordered.begin(), ordered.end(),
              [](const Record* a, const Record* b) { return a->line < b->line; });
    ReplayParseReport report;
    for (const Record* r : ordered) {
      ++report.records;
      if (r->error) {
        ++report.recorded_errors;
        continue;
      }
      ParseOptions parse;
      parse.format = r->format.value_or(options_.format);
      parse.kind = r->kind;
      parse.image_width_px = r->width;
      parse.image_height_px = r->height;
      const auto parsed = ParseAnswer(r->answer, parse);
      if (parsed.ok()) {
        ++report.parsed;
      } else {
        report.failures.push_back({r->line, r->episode_id, r->step, parsed.status()});
      }
    }
    return report;
  }

  Result<ReasonerOutput> Propose(const ReasonerInput& input) override {
    if (!load_status_.ok()) return load_status_;
    auto it = records_.find(Key(input.episode_id, input.step, input.prompt_id));
    if (it == records_.end()) it = records_.find(Key(input.episode_id, input.step, ""));
    if (it == records_.end()) {
      return NotFoundError("replay " + path_.string() + ": no record for episode '" +
                           input.episode_id + "' step " + std::to_string(input.step) + " prompt '" +
                           input.prompt_id + "' (" + std::to_string(records_.size()) + " records)");
    }
    const Record& r = it->second;
    const std::string where = path_.filename().string() + ":" + std::to_string(r.line);
    if (options_.check_prompt && r.prompt && *r.prompt != input.prompt) {
      return FailedPreconditionError("replay " + where +
                                     ": the recorded prompt differs from this run's prompt "
                                     "(the prompt or its slots changed since the recording)");
    }
    if (r.error) return r.error->WithContext("replay " + where + " (recorded error)");
    ParseOptions parse;
    parse.format = r.format.value_or(options_.format);
    parse.kind = input.kind;
    parse.image_width_px = r.width;
    parse.image_height_px = r.height;
    if (parse.image_width_px == 0 && input.image != nullptr) {
      parse.image_width_px = input.image->width;
      parse.image_height_px = input.image->height;
    }
    auto parsed = ParseAnswer(r.answer, parse);
    if (!parsed.ok()) return parsed.status().WithContext("replay " + where);
    return parsed;
  }

  std::string name() const override { return "replay:" + path_.filename().string(); }

 private:
  Status Load() {
    std::ifstream in(path_);
    if (!in) return NotFoundError("replay file " + path_.string() + " cannot be opened");
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const std::string where = path_.string() + ":" + std::to_string(number);
      const Json j = Json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object()) {
        return InvalidArgumentError(where + ": not a JSON object");
      }
      if (!j.contains("episode_id") || !j["episode_id"].is_string()) {
        return InvalidArgumentError(where + ": needs a string 'episode_id'");
      }
      if (!j.contains("step") || !j["step"].is_number_integer()) {
        return InvalidArgumentError(where + ": needs an integer 'step'");
      }
      Record r;
      r.line = number;
      r.episode_id = j["episode_id"].get<std::string>();
      r.step = j["step"].get<int>();
      if (j.contains("kind")) {
        const std::string kind = j["kind"].is_string() ? j["kind"].get<std::string>() : "";
        if (kind == "tabletop" || kind == "manipulation") {
          r.kind = TaskKind::kTabletop;
        } else if (kind == "navigation") {
          r.kind = TaskKind::kNavigation;
        } else if (kind == "alignment") {
          r.kind = TaskKind::kAlignment;
        } else {
          return InvalidArgumentError(where + ": 'kind' must be tabletop, navigation or alignment");
        }
      }
      const std::string prompt_id = j.contains("prompt_id") && j["prompt_id"].is_string()
                                        ? j["prompt_id"].get<std::string>()
                                        : "";
      if (j.contains("error") && j["error"].is_object()) {
        const Json& e = j["error"];
        // Json::value throws when the member has another type: test it first.
        for (const char* key : {"code", "message"}) {
          if (e.contains(key) && !e[key].is_string())
            return InvalidArgumentError(where + ": 'error." + key + "' must be a string");
        }
        const std::string code = e.value("code", std::string("internal"));
        r.error = Status(CodeFromName(code), e.value("message", std::string("recorded error")));
      } else if (j.contains("answer") && j["answer"].is_string()) {
        r.answer = j["answer"].get<std::string>();
      } else {
        return InvalidArgumentError(where + ": needs a string 'answer' or an 'error' object");
      }
      if (j.contains("format")) {
        if (!j["format"].is_string())
          return InvalidArgumentError(where + ": 'format' not a string");
        auto f = ParseCoordFormat(j["format"].get<std::string>());
        if (!f.ok()) return f.status().WithContext(where);
        r.format = *f;
      }
      if (j.contains("image_size")) {
        const Json& s = j["image_size"];
        if (!s.is_array() || s.size() != 2 || !s[0].is_number_integer() ||
            !s[1].is_number_integer() || s[0].get<int>() <= 0 || s[1].get<int>() <= 0) {
          return InvalidArgumentError(where + ": 'image_size' must be [width, height] > 0");
        }
        r.width = s[0].get<int>();
        r.height = s[1].get<int>();
      }
      if (j.contains("prompt") && j["prompt"].is_string())
        r.prompt = j["prompt"].get<std::string>();
      const std::string key =
          Key(j["episode_id"].get<std::string>(), j["step"].get<int>(), prompt_id);
      const auto [it, inserted] = records_.emplace(key, std::move(r));
      if (!inserted) {
        return InvalidArgumentError(
            where + ": duplicate record (episode '" + j["episode_id"].get<std::string>() +
            "', step " + std::to_string(j["step"].get<int>()) + ", prompt '" + prompt_id +
            "'; first at line " + std::to_string(it->second.line) + ")");
      }
    }
    return Status::Ok();
  }

  std::filesystem::path path_;
  ReplayOptions options_;
  Status load_status_;
  std::map<std::string, Record> records_;
};

}  // namespace

std::unique_ptr<Reasoner> MakeReplayReasoner(const std::filesystem::path& jsonl,
                                             const ReplayOptions& options) {
  return std::make_unique<ReplayReasoner>(jsonl, options);
}

Result<std::unique_ptr<Reasoner>> LoadReplayReasoner(const std::filesystem::path& jsonl,
                                                     const ReplayOptions& options) {
  auto reasoner = std::make_unique<ReplayReasoner>(jsonl, options);
  if (!reasoner->load_status().ok()) return reasoner->load_status();
  return std::unique_ptr<Reasoner>(std::move(reasoner));
}

std::string ReplayParseReport::BriefReport() const {
  return std::to_string(records) + " records: " + std::to_string(parsed) + " parsed, " +
         std::to_string(recorded_errors) + " recorded errors, " + std::to_string(failures.size()) +
         " unparsable";
}

Result<ReplayParseReport> ParseReplayFile(const std::filesystem::path& jsonl,
                                          const ReplayOptions& options) {
  ReplayReasoner reasoner(jsonl, options);
  if (!reasoner.load_status().ok()) return reasoner.load_status();
  return reasoner.ParseAll();
}

struct RecordingReasoner::Impl {
  std::ofstream out;
  std::mutex mutex;
};

RecordingReasoner::RecordingReasoner(std::unique_ptr<Reasoner> inner,
                                     const std::filesystem::path& jsonl,
                                     const RecordingOptions& options)
    : inner_(std::move(inner)), impl_(std::make_unique<Impl>()), options_(options) {
  if (inner_ == nullptr) throw std::invalid_argument("RecordingReasoner: inner is null");
  impl_->out.open(jsonl, options.truncate ? std::ios::trunc : std::ios::app);
  if (!impl_->out) {
    throw std::runtime_error("RecordingReasoner: cannot open " + jsonl.string() + " for writing");
  }
}

RecordingReasoner::~RecordingReasoner() = default;

Result<ReasonerOutput> RecordingReasoner::Propose(const ReasonerInput& input) {
  auto result = inner_->Propose(input);
  Json j = {{"episode_id", input.episode_id},
            {"step", input.step},
            {"prompt_id", input.prompt_id},
            {"kind", TaskKindName(input.kind)},
            {"backend", inner_->name()}};
  if (result.ok()) {
    j["answer"] = result->raw_text;
    j["format"] = CoordFormatName(options_.format);
  } else {
    j["error"] = {{"code", CodeName(result.status().code())},
                  {"message", result.status().message()}};
  }
  if (input.image != nullptr) j["image_size"] = {input.image->width, input.image->height};
  if (options_.write_prompt) {
    j["prompt"] = input.prompt;
    j["instruction"] = input.instruction;
  }
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->out << j.dump() << '\n';
  impl_->out.flush();
  ++records_;
  return result;
}

std::string RecordingReasoner::name() const { return inner_->name(); }

}  // namespace spatialcot::vlm
