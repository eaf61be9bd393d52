#include "dataset_io.h"

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "image_codec.h"
#include "spatialcot/core/version.h"
#include "spatialcot/vlm/prompts.h"

namespace spatialcot::datagen::internal {

std::string ShareGptLine(const SampleRecord& s) {
  // LLaMA-Factory's multimodal ShareGPT layout: OpenAI-style messages, one <image> token in the
  // user turn, the image paths relative to the data set's folder.
  const Json j{{"messages", Json::array({Json{{"role", "user"}, {"content", "<image>" + s.prompt}},
                                         Json{{"role", "assistant"}, {"content", s.answer}}})},
               {"images", Json::array({s.image})}};
  return j.dump();
}

std::string LlavaLine(const SampleRecord& s) {
  const Json j{
      {"id", s.id},
      {"image", s.image},
      {"conversations", Json::array({Json{{"from", "human"}, {"value", "<image>\n" + s.prompt}},
                                     Json{{"from", "gpt"}, {"value", s.answer}}})}};
  return j.dump();
}

std::string TruthLine(const SampleRecord& s) {
  Json j{{"id", s.id},       {"form", s.form}, {"prompt", s.prompt_key},
         {"image", s.image}, {"view", s.view}, {"truth", s.truth}};
  if (s.yes) j["yes"] = *s.yes;
  return j.dump();
}

Json OptionsJson(const AlignmentOptions& o) {
  Json forms = Json::array();
  for (const Form& f : FormsOf(o.world)) {
    const bool type_on =
        o.types.empty() || std::find(o.types.begin(), o.types.end(), f.type) != o.types.end();
    const bool dir_on = o.directions.empty() || std::find(o.directions.begin(), o.directions.end(),
                                                          f.direction) != o.directions.end();
    if (type_on && dir_on) forms.push_back(Name(f));
  }
  Json j{{"world", Name(o.world)},
         {"n", o.n},
         {"seed", o.seed},
         {"forms", forms},
         {"samples_per_view", o.samples_per_view},
         {"width", o.width_px},
         {"height", o.height_px},
         {"image_format", Name(o.image_format)},
         {"min_object_pixels", o.min_object_pixels},
         {"point_margin_px", o.point_margin_px},
         {"decision_margin_m", o.decision_margin_m}};
  if (o.image_format == ImageFormat::kJpeg) {
    j["jpeg_quality"] = o.jpeg_quality;
    j["jpeg_encoder"] = kJpegEncoder;
  }
  if (o.image_format == ImageFormat::kPng) j["png_encoder"] = kPngEncoder;
  if (o.world == DataWorld::kHouse) {
    // Absolute, so that `datagen check` finds them from any folder (the same bytes for the same
    // seed and the same input files at the same place).
    j["houses"] = std::filesystem::absolute(o.houses).lexically_normal().string();
    j["assets"] = std::filesystem::absolute(o.assets).lexically_normal().string();
  }
  return j;
}

void Counts::Add(const std::string& form, std::optional<bool> yes, const std::string& image) {
  ++samples;
  ++by_form[form];
  if (yes && *yes) ++yes_by_form[form];
  images.insert(image);
}

void Counts::Add(const Json& t) {
  std::optional<bool> yes;
  if (t.contains("yes")) yes = t.at("yes").get<bool>();
  Add(t.at("form").get<std::string>(), yes, t.at("image").get<std::string>());
}

namespace {

// Table 5 of the paper: rows navigation / manipulation, columns without / with rationale.
Json CotTable(const Counts& counts) {
  Json table = Json::object();
  int64_t without_total = 0;
  int64_t with_total = 0;
  for (const char* task : {"navigation", "manipulation"}) {
    const auto count = [&](const char* kind) {
      const auto it = counts.by_form.find(std::string(task) + "." + kind);
      return it == counts.by_form.end() ? int64_t{0} : it->second;
    };
    const int64_t without = count("direct");
    const int64_t with = count("cot");
    without_total += without;
    with_total += with;
    table[task] =
        Json{{"without_rationale", without}, {"with_rationale", with}, {"total", without + with}};
  }
  table["total"] = Json{{"without_rationale", without_total},
                        {"with_rationale", with_total},
                        {"total", without_total + with_total}};
  return table;
}

// Table 4 of the paper: rows are types, columns understanding / generation / total.
Json AlignmentTable(const Counts& counts) {
  Json table = Json::object();
  int64_t u_total = 0;
  int64_t g_total = 0;
  for (const SampleType t : {SampleType::kObject, SampleType::kAffordance, SampleType::kRelation,
                             SampleType::kCompatibility}) {
    const auto count = [&](Direction d) {
      const auto it = counts.by_form.find(Name(Form{t, d}));
      return it == counts.by_form.end() ? int64_t{0} : it->second;
    };
    const int64_t u = count(Direction::kUnderstanding);
    const int64_t g = count(Direction::kGeneration);
    u_total += u;
    g_total += g;
    table[Name(t)] = Json{{"understanding", u}, {"generation", g}, {"total", u + g}};
  }
  table["total"] =
      Json{{"understanding", u_total}, {"generation", g_total}, {"total", u_total + g_total}};
  return table;
}

Json AlignmentPrompts(const Json& options_json) {
  Json prompts = Json::object();
  for (const Json& name : options_json.at("forms")) {
    const std::string f = name.get<std::string>();
    const Result<Form> form = ParseForm(f);
    if (form.ok()) prompts[f] = vlm::PromptKey(vlm::GetPrompt(PromptIdOf(*form)));
  }
  return prompts;
}

}  // namespace

Json Manifest(const Json& options_json, const Counts& counts, const std::optional<Shard>& shard,
              int64_t first_sample, int64_t end_sample) {
  Json j{{"spatialcot_version", Version()},
         {"options", options_json},
         {"samples", counts.samples},
         {"images", static_cast<int64_t>(counts.images.size())},
         {"by_form", counts.by_form},
         {"refused_by_form", counts.refused_by_form},
         {"files",
          {{"sharegpt", kShareGptFile},
           {"llava", kLlavaFile},
           {"truth", kTruthFile},
           {"dataset_info", kDatasetInfoFile},
           {"images", kImagesDir}}}};
  if (options_json.value("stage", "") == "cot") {
    j["generator"] = "spatialcot datagen cot";
    j["prompts"] = options_json.at("prompts");
    j["counts"] = CotTable(counts);
    j["leakage_rejected_by_reason"] = counts.leakage_by_reason;
  } else {
    j["generator"] = "spatialcot datagen alignment";
    j["prompts"] = AlignmentPrompts(options_json);
    j["counts"] = AlignmentTable(counts);
    j["yes_by_form"] = counts.yes_by_form;
  }
  if (shard) {
    j["shard"] = Json{{"index", shard->index},
                      {"count", shard->count},
                      {"first_sample", first_sample},
                      {"end_sample", end_sample}};
  }
  return j;
}

Json DatasetInfo(DataWorld world, const Json& options_json) {
  const bool cot = options_json.value("stage", "") == "cot";
  return Json{{std::string(cot ? "spatialcot_cot_" : "spatialcot_alignment_") + Name(world),
               {{"file_name", kShareGptFile},
                {"formatting", "sharegpt"},
                {"columns", {{"messages", "messages"}, {"images", "images"}}},
                {"tags",
                 {{"role_tag", "role"},
                  {"content_tag", "content"},
                  {"user_tag", "user"},
                  {"assistant_tag", "assistant"}}}}}};
}

std::string Pretty(const Json& json) { return json.dump(2) + "\n"; }

Result<std::vector<Json>> ReadJsonLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return IoError("cannot read '" + path.string() + "'");
  std::vector<Json> out;
  std::string line;
  int64_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    Json j = Json::parse(line, nullptr, false);
    if (j.is_discarded()) {
      return InvalidArgumentError("'" + path.string() + "' line " + std::to_string(number) +
                                  ": not JSON");
    }
    out.push_back(std::move(j));
  }
  return out;
}

Result<Json> ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return IoError("cannot read '" + path.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  Json j = Json::parse(ss.str(), nullptr, false);
  if (j.is_discarded()) return InvalidArgumentError("'" + path.string() + "' is not JSON");
  return j;
}

Status CheckOutputFolder(const std::filesystem::path& out_dir) {
  std::error_code ec;
  if (!std::filesystem::exists(out_dir, ec)) return Status();
  if (!std::filesystem::is_directory(out_dir, ec)) {
    return InvalidArgumentError("'" + out_dir.string() + "' exists and is not a folder");
  }
  if (!std::filesystem::is_empty(out_dir, ec)) {
    return InvalidArgumentError("'" + out_dir.string() +
                                "' is not empty: choose a new folder (earlier output is kept)");
  }
  return Status();
}

Result<std::filesystem::path> MakeStagingFolder(const std::filesystem::path& out_dir) {
  const std::filesystem::path abs = std::filesystem::absolute(out_dir).lexically_normal();
  const std::filesystem::path staging =
      abs.parent_path() /
      ("." + abs.filename().string() + ".partial-" + std::to_string(::getpid()));
  std::error_code ec;
  std::filesystem::remove_all(staging, ec);
  std::filesystem::create_directories(staging / kImagesDir, ec);
  if (ec) return IoError("cannot create '" + staging.string() + "': " + ec.message());
  return staging;
}

Status CommitStagingFolder(const std::filesystem::path& staging,
                           const std::filesystem::path& out_dir) {
  std::error_code ec;
  if (std::filesystem::exists(out_dir, ec)) std::filesystem::remove(out_dir, ec);  // empty
  std::filesystem::rename(staging, out_dir, ec);
  if (ec)
    return IoError("cannot move the data set into '" + out_dir.string() + "': " + ec.message());
  return Status();
}

LineWriter::LineWriter(const std::filesystem::path& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  failed_ = file_ == nullptr;
}

LineWriter::~LineWriter() {
  if (file_) std::fclose(file_);
}

void LineWriter::Write(const std::string& line) {
  if (failed_) return;
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
      std::fputc('\n', file_) == EOF) {
    failed_ = true;
  }
  bytes_ += static_cast<int64_t>(line.size()) + 1;
}

Status LineWriter::Close() {
  if (file_ && std::fclose(file_) != 0) failed_ = true;
  file_ = nullptr;
  if (failed_) return IoError("cannot write '" + path_.string() + "'");
  return Status();
}

}  // namespace spatialcot::datagen::internal
