// Stage 2 in the house: "I should go to (x, y) to find the X", the (x, y) the candidate subgoal
// of the view nearest the target by path (ground truth), and a thought written from what the
// view shows and the room priors, as the heuristic reasoner writes its own.
#include "spatialcot/datagen/cot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <regex>
#include <stdexcept>

#include "cot_internal.h"
#include "driver.h"
#include "geodesic.h"
#include "image_codec.h"
#include "spatialcot/core/coord_text.h"
#include "spatialcot/core/words.h"
#include "spatialcot/planner/objectnav_metrics.h"
#include "spatialcot/sim/house_episodes.h"
#include "spatialcot/sim/overlay.h"
#include "spatialcot/vlm/heuristic_room_priors.h"
#include "spatialcot/vlm/openai.h"
#include "spatialcot/vlm/prompts.h"
#include "views.h"

namespace spatialcot::datagen {
namespace {

using internal::SampleRecord;
using internal::View;
using internal::ViewResult;

constexpr uint64_t kTargetStream = 0x74617267657473ULL;  // "targets"
// A sample no target of its shared view can serve gets a view of its own, at most this often.
constexpr int kMaxSpareViews = 8;
// Wording only: an image point left of 0.4 is "on the left", right of 0.6 "on the right".
constexpr double kSideBand = 0.1;
// Wording only: a room is one where the target is "likely" when its prior is at least this
// share of the most likely room's.
constexpr double kLikelyShare = 0.5;

std::string Side(const Vector2& xy) {
  if (xy.x() < 0.5 - kSideBand) return "on the left";
  if (xy.x() > 0.5 + kSideBand) return "on the right";
  return "ahead";
}

std::string Percent(double p) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%d%%", static_cast<int>(std::lround(100.0 * p)));
  return buf;
}

std::string RoomTypeAt(const sim::House& house, const Vector2& p_F) {
  const int room = house.RoomAt(p_F);
  return room < 0 ? "" : house.rooms[static_cast<size_t>(room)].type;
}

// What every view of a house shares: the target types it can be asked about (the evaluation's
// targets that the house has and that have a navigable approach), their goal cells, and the
// moves of its grid for the distance fields. Made once per house.
struct HouseTargets {
  std::vector<std::string> types;
  std::map<std::string, std::vector<solvers::GridCell>> goals;
  std::unique_ptr<const internal::DistanceField::Moves> moves;
};

// HouseTargets by house, made the first time a view of the house needs them; thread-safe.
class TargetCache {
 public:
  const HouseTargets& Of(const internal::HouseCache::Entry& house) {
    Slot* slot = nullptr;
    {
      const std::lock_guard<std::mutex> lock(mu_);
      std::unique_ptr<Slot>& s = slots_[&house];
      if (!s) s = std::make_unique<Slot>();
      slot = s.get();
    }
    std::call_once(slot->once, [&] {
      for (const std::string& t : sim::DefaultObjectNavTargetTypes()) {
        if (house.house.ObjectsOfType(t).empty()) continue;
        std::vector<solvers::GridCell> goals = house.map->GoalCells(t);
        if (goals.empty()) continue;
        slot->targets.types.push_back(t);
        slot->targets.goals.emplace(t, std::move(goals));
      }
      slot->targets.moves = std::make_unique<const internal::DistanceField::Moves>(house.map->grid());
    });
    return slot->targets;
  }

 private:
  struct Slot {
    std::once_flag once;
    HouseTargets targets;
  };
  std::mutex mu_;
  std::map<const internal::HouseCache::Entry*, std::unique_ptr<Slot>> slots_;
};

struct Optimal {
  Vector2 xy_norm;
  Vector2 p_F;
  double geodesic_m = 0.0;
  double robot_geodesic_m = 0.0;
  int candidates = 0;
};

// What the samples of one view share: the grid points whose pixel shows floor with their floor
// points, the visible pixels of each object, and the answer for each target asked so far (a
// function of the view and the target alone).
struct ViewMemo {
  const HouseTargets* targets = nullptr;
  std::vector<std::pair<Vector2, Vector2>> floor_points;
  std::map<int, int> visible_pixels;
  std::map<std::string, std::optional<Optimal>> best;
  // The grid cells the geodesic distances of the robot and the candidates read: a field needs
  // to be exact there only.
  std::vector<solvers::GridCell> read_cells;

  ViewMemo(const View& view, TargetCache& cache) : targets(&cache.Of(*view.house)) {
    const planner::objectnav::CandidateGridOptions grid;
    for (const Vector2& xy : planner::objectnav::CandidateImagePoints(grid)) {
      if (const std::optional<Vector2> p =
              planner::objectnav::ExactFloorPointAt(*view.observation, xy)) {
        floor_points.emplace_back(xy, *p);
      }
    }
    internal::CellsGeodesicAtReads(*view.house->map, view.pose.p_F, grid.snap_m, read_cells);
    for (const auto& [xy, p] : floor_points) {
      internal::CellsGeodesicAtReads(*view.house->map, p, grid.snap_m, read_cells);
    }
    // sim::VisibleObjectPixels(scene, observation), from the labels already counted.
    for (const auto& [label, inst] : view.truth.instances) {
      if (inst.object >= 0) visible_pixels[inst.object] += inst.pixels;
    }
  }
};

// The candidate subgoal nearest the target by path, when it brings the robot min_progress_m
// nearer than it stands.
std::optional<Optimal> FindOptimalSubgoal(const View& view, const std::string& target,
                                          const ViewMemo& memo, const CotOptions& o) {
  const planner::objectnav::CandidateGridOptions grid;
  const internal::DistanceField field(*memo.targets->moves, memo.targets->goals.at(target),
                                      &memo.read_cells);
  const std::optional<double> here =
      internal::GeodesicAt(*view.house->map, field, view.pose.p_F, grid.snap_m);
  if (!here) return std::nullopt;
  std::optional<Optimal> best;
  int candidates = 0;
  for (const auto& [xy, p] : memo.floor_points) {
    const std::optional<double> d = internal::GeodesicAt(*view.house->map, field, p, grid.snap_m);
    if (!d) continue;
    ++candidates;
    if (!best || *d < best->geodesic_m) best = Optimal{xy, p, *d, *here, 0};
  }
  if (!best || *here - best->geodesic_m < o.min_progress_m) return std::nullopt;
  best->candidates = candidates;
  return best;
}

std::optional<Optimal> OptimalSubgoal(const View& view, const std::string& target, ViewMemo& memo,
                                      const CotOptions& o) {
  const auto it = memo.best.find(target);
  if (it != memo.best.end()) return it->second;
  return memo.best.emplace(target, FindOptimalSubgoal(view, target, memo, o)).first->second;
}

// The thought: what the view shows of the target, the room priors, the room the robot stands
// in and where the subgoal's floor leads; never the subgoal's coordinates.
std::string Thought(const View& view, const ViewMemo& memo, const std::string& target,
                    const Optimal& best, const CotOptions& o) {
  const std::string words = TypeWords(target);
  int visible = 0;
  for (const auto& [object, pixels] : memo.visible_pixels) {
    if (view.house->house.objects[static_cast<size_t>(object)].type == target) visible += pixels;
  }
  if (visible >= o.min_target_pixels) {
    return "I can see the " + words + " " + Side(best.xy_norm) +
           "; the floor in front of it is where to stand to find the " + words + ".";
  }
  std::string t;
  const auto ranked = vlm::RoomPriors::Embedded().RankRooms(target);
  if (!ranked.empty()) {
    t = "The " + words + " is usually in a " + TypeWords(ranked[0].first) + " (" +
        Percent(ranked[0].second) + " of " + TypeWords(ranked[0].first) +
        "s in the training houses";
    if (ranked.size() > 1) {
      t += "; next a " + TypeWords(ranked[1].first) + ", " + Percent(ranked[1].second);
    }
    t += "). ";
  }
  const std::string here = RoomTypeAt(view.house->house, view.pose.p_F);
  const std::string there = RoomTypeAt(view.house->house, best.p_F);
  // A room is "likely" when its prior is at least half the best room's.
  const vlm::RoomPriors& priors = vlm::RoomPriors::Embedded();
  const double best_prior = ranked.empty() ? 0.0 : ranked[0].second;
  auto likely = [&](const std::string& room) {
    return !room.empty() && best_prior > 0.0 &&
           priors.Probability(target, room) >= kLikelyShare * best_prior;
  };
  const std::string side = Side(best.xy_norm);
  if (!here.empty()) t += "I am in the " + TypeWords(here) + ". ";
  if (!there.empty() && there != here) {
    t += "The floor " + side + " leads into the " + TypeWords(there) +
         (likely(there) ? ", where the " + words + " is likely to be."
                        : ", the way on to the other rooms of the house.");
  } else if (likely(here)) {
    t += "The " + words + " may well be in this room: the open floor " + side +
         " leads further into it.";
  } else {
    t += "The " + words + " is unlikely to be here: the open floor " + side +
         " leads on towards the rest of the house.";
  }
  return t;
}

std::string ImageName(const CotOptions& o, const std::string& tag) {
  char name[128];
  std::snprintf(name, sizeof name, "%s/house-cot-s%llu-%s.%s", internal::kImagesDir,
                static_cast<unsigned long long>(o.seed), tag.c_str(),
                o.image_format == ImageFormat::kPng ? "png" : "jpg");
  return name;
}

AlignmentOptions ViewOptions(const CotOptions& o) {
  AlignmentOptions a;
  a.world = DataWorld::kHouse;
  a.seed = o.seed;
  a.width_px = o.width_px;
  a.height_px = o.height_px;
  a.houses = o.houses;
  a.assets = o.assets;
  return a;
}

// Sample s on `view`: its target (the view's targets in a seeded order, from the sample's turn
// on), the optimal subgoal, the texts; nullopt when no target of the view can be asked.
std::optional<SampleRecord> MakeOne(const CotOptions& o, const View& view, ViewMemo& memo,
                                    int64_t s, int64_t turn, ViewResult& out) {
  std::vector<std::string> targets = memo.targets->types;
  if (targets.empty()) return std::nullopt;
  RandomGenerator(o.seed ^ kTargetStream).Fork(static_cast<uint64_t>(s - turn)).Shuffle(targets);
  for (size_t k = 0; k < targets.size(); ++k) {
    const std::string& target = targets[(static_cast<size_t>(turn) + k) % targets.size()];
    const std::optional<Optimal> best = OptimalSubgoal(view, target, memo, o);
    if (!best) continue;
    const std::string words = TypeWords(target);
    const std::string action =
        "I should go to " + FormatPoint(best->xy_norm) + " to find the " + words + ".";
    SampleRecord r;
    char id[64];
    std::snprintf(id, sizeof id, "house-cot-s%llu-%09lld", static_cast<unsigned long long>(o.seed),
                  static_cast<long long>(s));
    r.id = id;
    r.form = o.rationale ? "navigation.cot" : "navigation.direct";
    const char* prompt_id = o.rationale ? vlm::kPromptNavigationCot : vlm::kPromptNavigationDirect;
    r.prompt_key = vlm::PromptKey(vlm::GetPrompt(prompt_id));
    const Result<std::string> prompt = vlm::RenderPrompt(prompt_id, {{"target", words}});
    if (!prompt.ok()) std::abort();  // our slot for our catalogue
    r.prompt = *prompt;
    r.answer = action;
    if (o.rationale) {
      ImageRgb8 annotated;
      if (o.rationale_source == RationaleSource::kOpenAi) {
        sim::Overlay overlay(view.rgb);
        overlay.Point(best->xy_norm, {230, 40, 40}, "subgoal");
        annotated = overlay.Finish();
      }
      const std::optional<std::string> thought = internal::FinalThought(
          o, Thought(view, memo, target, *best, o), annotated, "find the " + words + ".",
          "a red dot labelled 'subgoal' marks the floor point to go to next", {best->xy_norm}, out);
      if (!thought) continue;
      r.answer = "Thought: " + *thought + "\nAction: " + action;
    }
    r.truth = Json{{"target", target},
                   {"subgoal_F", {best->p_F.x(), best->p_F.y()}},
                   {"geodesic_m", best->geodesic_m},
                   {"robot_geodesic_m", best->robot_geodesic_m},
                   {"candidates", best->candidates}};
    r.view = view.source;
    return r;
  }
  return std::nullopt;
}

// A view's plain image (what the model is trained on), encoded once: for its file and for the
// annotated images drawn on it, which compress again only the rows their drawing changes.
class ViewImage {
 public:
  ViewImage(const CotOptions& o, const ImageRgb8& rgb) : o_(o), rgb_(rgb) {}

  Result<const internal::EncodedImage*> Plain() {
    if (!plain_) {
      SPATIALCOT_ASSIGN_OR_RETURN(internal::EncodedImage e,
                                  internal::EncodeImageParts(o_.image_format, o_.jpeg_quality, rgb_));
      plain_ = std::move(e);
    }
    return &*plain_;
  }
  // The view's file added to the output.
  Status AddPlain(const std::string& name, ViewResult& out) {
    SPATIALCOT_ASSIGN_OR_RETURN(const internal::EncodedImage* plain, Plain());
    out.images.emplace_back(name, plain->bytes);
    return Status();
  }
  // A drawing on the view added to the output.
  Status AddDrawn(const ImageRgb8& drawn, const std::string& name, ViewResult& out) {
    SPATIALCOT_ASSIGN_OR_RETURN(const internal::EncodedImage* plain, Plain());
    SPATIALCOT_ASSIGN_OR_RETURN(internal::EncodedImage e,
                                internal::EncodeEditedImage(*plain, rgb_, drawn));
    out.images.emplace_back(name, std::move(e.bytes));
    return Status();
  }

 private:
  const CotOptions& o_;
  const ImageRgb8& rgb_;
  std::optional<internal::EncodedImage> plain_;
};

std::string AnnotatedName(const CotOptions& o, const std::string& id) {
  return std::string(internal::kImagesDir) + "/annotated/" + id +
         (o.image_format == ImageFormat::kPng ? ".png" : ".jpg");
}

// The sample's annotated image: its subgoal drawn on the view, the picture the paper's rationale
// writer is shown (one per sample, so shards that split a view write the same files).
Status AddAnnotatedImage(const CotOptions& o, ViewImage& image, const View& view,
                         const SampleRecord& r, const Vector2& subgoal, ViewResult& out) {
  if (!o.annotated_images) return Status();
  sim::Overlay overlay(view.rgb);
  overlay.Point(subgoal, {230, 40, 40}, "subgoal");
  return image.AddDrawn(overlay.Finish(), AnnotatedName(o, r.id), out);
}

Vector2 SubgoalOf(const SampleRecord& r) {
  const size_t at = r.answer.find("go to (");
  const Result<Vector2> p = ParsePoint(r.answer.substr(at + 6, r.answer.find(')', at) - at - 5));
  if (!p.ok()) std::abort();  // our own FormatPoint
  return *p;
}

ViewResult RunView(const CotOptions& o, int64_t v, int64_t begin, int64_t end,
                   internal::HouseCache* houses, TargetCache& targets) {
  ViewResult out;
  const AlignmentOptions a = ViewOptions(o);
  Result<View> view = internal::DrawView(a, v, houses);
  if (!view.ok()) {
    out.status = view.status();
    return out;
  }
  const int64_t k = o.samples_per_view;
  const std::string shared = ImageName(o, "v" + std::to_string(v));
  bool shared_used = false;
  ViewMemo memo(*view, targets);
  ViewImage image(o, view->rgb);
  for (int64_t s = std::max(begin, v * k); s < std::min(end, (v + 1) * k) && out.status.ok(); ++s) {
    if (std::optional<SampleRecord> r = MakeOne(o, *view, memo, s, s - v * k, out)) {
      r->image = shared;
      shared_used = true;
      out.status = AddAnnotatedImage(o, image, *view, *r, SubgoalOf(*r), out);
      out.samples.push_back(std::move(*r));
      continue;
    }
    for (int attempt = 0; attempt < kMaxSpareViews; ++attempt) {
      Result<View> spare = internal::DrawSpareView(a, s, attempt, houses);
      if (!spare.ok()) continue;
      ViewMemo spare_memo(*spare, targets);
      std::optional<SampleRecord> r = MakeOne(o, *spare, spare_memo, s, 0, out);
      if (!r) continue;
      r->image = ImageName(o, "x" + std::to_string(s) + "-" + std::to_string(attempt));
      ViewImage spare_image(o, spare->rgb);
      out.status = spare_image.AddPlain(r->image, out);
      if (out.status.ok()) {
        out.status = AddAnnotatedImage(o, spare_image, *spare, *r, SubgoalOf(*r), out);
      }
      out.samples.push_back(std::move(*r));
      break;
    }
  }
  if (shared_used && out.status.ok()) {
    ViewResult plain;
    out.status = image.AddPlain(shared, plain);
    out.images.insert(out.images.begin(), std::make_move_iterator(plain.images.begin()),
                      std::make_move_iterator(plain.images.end()));
  }
  return out;
}

// The table: one sample per "view" (each its own task state and image).
ViewResult RunTabletopView(const CotOptions& o, int64_t s) {
  ViewResult out;
  std::optional<internal::CotSample> c = internal::MakeTabletopCot(o, s, out);
  if (!c) return out;
  char id[64];
  std::snprintf(id, sizeof id, "tabletop-cot-s%llu-%09lld", static_cast<unsigned long long>(o.seed),
                static_cast<long long>(s));
  c->record.id = id;
  const char* ext = o.image_format == ImageFormat::kPng ? ".png" : ".jpg";
  c->record.image = std::string(internal::kImagesDir) + "/" + id + ext;
  ViewImage image(o, c->rgb);
  out.status = image.AddPlain(c->record.image, out);
  if (out.status.ok() && o.annotated_images) {
    out.status = image.AddDrawn(internal::DrawMove(c->rgb, c->arrow), AnnotatedName(o, id), out);
  }
  out.samples.push_back(std::move(c->record));
  return out;
}

Json OptionsJson(const CotOptions& o) {
  const bool table = o.world == DataWorld::kTabletop;
  const char* prompt_id =
      table ? (o.rationale ? vlm::kPromptManipulationCot : vlm::kPromptManipulationDirect)
            : (o.rationale ? vlm::kPromptNavigationCot : vlm::kPromptNavigationDirect);
  const std::string form =
      std::string(table ? "manipulation" : "navigation") + (o.rationale ? ".cot" : ".direct");
  Json j{{"stage", "cot"},
         {"world", Name(o.world)},
         {"n", o.n},
         {"seed", o.seed},
         {"rationale", o.rationale},
         {"rationale_source", o.rationale ? Name(o.rationale_source) : "none"},
         {"samples_per_view", table ? 1 : o.samples_per_view},
         {"width", o.width_px},
         {"height", o.height_px},
         {"image_format", Name(o.image_format)},
         {"min_progress_m", o.min_progress_m},
         {"min_target_pixels", o.min_target_pixels},
         {"done_share", o.done_share},
         {"annotated_images", o.annotated_images},
         {"prompts", {{form, vlm::PromptKey(vlm::GetPrompt(prompt_id))}}}};
  if (!table) {
    j["candidate_grid"] = "10 x 10";
    j["houses"] = std::filesystem::absolute(o.houses).lexically_normal().string();
    j["assets"] = std::filesystem::absolute(o.assets).lexically_normal().string();
  }
  if (o.image_format == ImageFormat::kJpeg) {
    j["jpeg_quality"] = o.jpeg_quality;
    j["jpeg_encoder"] = internal::kJpegEncoder;
  }
  if (o.image_format == ImageFormat::kPng) j["png_encoder"] = internal::kPngEncoder;
  if (o.rationale && o.rationale_source == RationaleSource::kOpenAi) {
    j["rationale_model"] = o.rationale_model;
    j["rationale_base_url"] = o.rationale_base_url;
    j["rationale_prompt"] = vlm::PromptKey(vlm::GetPrompt(vlm::kPromptDatagenRationale));
  }
  return j;
}

}  // namespace

namespace internal {

std::optional<std::string> FinalThought(const CotOptions& o, const std::string& rule_thought,
                                        const ImageRgb8& annotated, const std::string& task,
                                        const std::string& drawing,
                                        const std::vector<Vector2>& answer_points,
                                        ViewResult& out) {
  std::string thought = rule_thought;
  if (o.rationale_source == RationaleSource::kOpenAi) {
    vlm::OpenAiOptions openai;
    openai.base_url = o.rationale_base_url;
    openai.model = o.rationale_model;
    openai.api_key_env = o.rationale_api_key_env;
    openai.timeout_s = o.rationale_timeout_s;
    openai.max_retries = o.rationale_retries;
    openai.temperature = 0.0;
    const std::unique_ptr<vlm::Reasoner> writer = vlm::MakeOpenAiReasoner(openai);
    const Result<std::string> prompt =
        vlm::RenderPrompt(vlm::kPromptDatagenRationale, {{"task", task}, {"drawing", drawing}});
    if (!prompt.ok()) std::abort();  // our slots for our catalogue
    vlm::ReasonerInput input;
    input.kind = vlm::TaskKind::kAlignment;  // free text back, parsed as an answer
    input.prompt_id = vlm::kPromptDatagenRationale;
    input.prompt = *prompt;
    input.image = &annotated;
    const Result<vlm::ReasonerOutput> reply = writer->Propose(input);
    if (!reply.ok()) {
      ++out.leakage["VLM error"];
      return std::nullopt;
    }
    thought = reply->raw_text;
    if (thought.rfind("Thought:", 0) == 0) thought = thought.substr(8);
    const size_t first = thought.find_first_not_of(" \t\n");
    const size_t last = thought.find_last_not_of(" \t\n");
    thought = first == std::string::npos ? "" : thought.substr(first, last - first + 1);
  }
  for (const Vector2& p : answer_points) {
    if (const std::optional<std::string> leak = RationaleLeak(thought, p)) {
      ++out.leakage[*leak];
      return std::nullopt;
    }
  }
  if (answer_points.empty()) {
    if (const std::optional<std::string> leak = RationaleLeak(thought, Vector2(-1.0, -1.0))) {
      ++out.leakage[*leak];
      return std::nullopt;
    }
  }
  return thought;
}

}  // namespace internal

std::string Name(RationaleSource source) {
  return source == RationaleSource::kHeuristic ? "heuristic" : "openai";
}

Result<RationaleSource> ParseRationaleSource(const std::string& text) {
  if (text == "heuristic") return RationaleSource::kHeuristic;
  if (text == "openai") return RationaleSource::kOpenAi;
  return InvalidArgumentError("unknown rationale source '" + text + "' (heuristic, openai)");
}

void CotOptions::Validate() const {
  auto fail = [](const std::string& m) { throw std::invalid_argument("CotOptions: " + m); };
  if (n < 1) fail("n must be >= 1");
  if (samples_per_view < 1) fail("samples_per_view must be >= 1");
  if (width_px < 64 || height_px < 64) fail("the image must be at least 64 x 64");
  if (jpeg_quality < 1 || jpeg_quality > 100) fail("jpeg_quality must be in 1..100");
  if (!(min_progress_m >= 0.0)) fail("min_progress_m must be >= 0");
  if (min_target_pixels < 1) fail("min_target_pixels must be >= 1");
  if (!(done_share >= 0.0 && done_share <= 1.0)) fail("done_share must be in [0, 1]");
  if (threads < 0) fail("threads must be >= 0");
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) fail("bad shard");
  if (rationale && rationale_source == RationaleSource::kOpenAi && rationale_model.empty()) {
    fail("the openai rationale source needs the served model's name");
  }
  if (!(rationale_timeout_s > 0.0) || rationale_retries < 0)
    fail("bad rationale timeout / retries");
  if (world == DataWorld::kHouse && (houses.empty() || assets.empty())) {
    fail("the house world needs the houses and the assets");
  }
}

std::optional<std::string> RationaleLeak(const std::string& rationale, const Vector2& answer) {
  if (rationale.find_first_not_of(" \t\n") == std::string::npos) return "empty";
  static const std::regex point(R"(\(\s*\d*\.\d+\s*,\s*\d*\.\d+\s*\))");
  if (std::regex_search(rationale, point)) return "coordinates";
  for (const double c : {answer.x(), answer.y()}) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.2f", c);
    if (rationale.find(buf) != std::string::npos) return "the answer's numbers";
  }
  static const std::regex action(R"(should go to|go to \()", std::regex::icase);
  if (std::regex_search(rationale, action)) return "the action";
  return std::nullopt;
}

Result<DatasetSummary> GenerateCot(const CotOptions& o, const std::filesystem::path& out_dir,
                                   const ProgressFn& progress) {
  o.Validate();
  SPATIALCOT_RETURN_IF_ERROR(internal::CheckOutputFolder(out_dir));
  internal::DriverSpec spec;
  spec.world = o.world;
  spec.n = o.n;
  spec.threads = o.threads;
  spec.shard = o.shard;
  spec.options_json = OptionsJson(o);
  if (o.world == DataWorld::kTabletop) {
    spec.samples_per_view = 1;
    spec.run_view = [&](int64_t v, int64_t, int64_t) { return RunTabletopView(o, v); };
    return internal::RunDriver(spec, out_dir, progress);
  }
  SPATIALCOT_ASSIGN_OR_RETURN(std::unique_ptr<internal::HouseCache> houses,
                              internal::HouseCache::Load(o.houses, o.assets));
  spec.samples_per_view = o.samples_per_view;
  TargetCache targets;
  spec.run_view = [&](int64_t v, int64_t begin, int64_t end) {
    return RunView(o, v, begin, end, houses.get(), targets);
  };
  return internal::RunDriver(spec, out_dir, progress);
}

}  // namespace spatialcot::datagen
