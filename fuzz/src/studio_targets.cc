// Fuzz target of the studio's request bodies: the body handling of the API routes that answer
// at once (the routes that start episodes or render run the same field readers first).
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "api.h"
#include "check.h"
#include "spatialcot/core/tabletop.h"
#include "targets.h"

namespace spatialcot::fuzz {

namespace {

// A data folder of its own holding one task file, so that paths inside and outside it are
// both reachable.
struct StudioFixture {
  StudioFixture() {
    folder = std::filesystem::temp_directory_path() / "spatialcot_fuzz_studio";
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "task.json") << R"({"id": "t", "level": 1, "family": "single_relation",
      "instruction": "Put the mug left of the plate.", "seed": 1, "step_limit": 8,
      "scene": {"table": {"polygon": [[-0.6, -0.4], [0.6, -0.4], [0.6, 0.4], [-0.6, 0.4]],
                          "height_m": 0.75},
                "objects": []},
      "goal": {"any_of": [[]]}})";
    options.data_dirs = {folder.string()};
    folders = std::make_unique<studio::DataFolders>(options.data_dirs);
  }
  std::filesystem::path folder;
  studio::StudioOptions options;
  std::unique_ptr<studio::DataFolders> folders;
  studio::JobRegistry jobs{1, 0.0, 1};
  studio::HouseCache houses;
};

StudioFixture& Fixture() {
  static StudioFixture fixture;
  return fixture;
}

// The body as the server sends it: bytes that are not UTF-8 (a request's own, quoted in an error
// message) replaced, never thrown on.
std::string Text(const Json& body) { return body.dump(-1, ' ', false, Json::error_handler_t::replace); }

void CheckReply(const studio::Reply& r, const std::string& route) {
  static const std::set<int> kStatuses = {200, 400, 403, 404, 409, 422};
  Check(kStatuses.count(r.status) == 1,
        route + " answered HTTP " + std::to_string(r.status) + ": " + Text(r.body));
  Check(r.body.is_object(), route + " answered no JSON object");
  if (r.status >= 400) {
    Check(r.body.contains("error") && r.body["error"].contains("code") &&
              r.body["error"].contains("message") && r.body["error"]["message"].is_string() &&
              !r.body["error"]["message"].get<std::string>().empty(),
          route + " answered an error without code and message: " + Text(r.body));
  }
}

// A placement problem small enough to refine within a fuzz run's time per input.
bool SmallProblem(const Json& body) {
  if (!body.is_object() || !body.contains("problem") || !body["problem"].is_object()) return true;
  const Json& p = body["problem"];
  const auto count = [&](const char* key) { return p.contains(key) && p[key].is_array() ? p[key].size() : 0; };
  return count("objects") <= 8 && count("constraints") <= 8 && count("region") <= 16;
}

}  // namespace

int FuzzStudioRequest(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  StudioFixture& f = Fixture();
  const studio::ApiContext ctx{f.options, *f.folders, f.jobs, f.houses};
  Json body;
  const studio::Reply parsed = studio::ParseBody(Text(data + 1, size - 1), &body);
  if (!parsed.ok()) {
    CheckReply(parsed, "the body parser");
    return 0;
  }
  switch (data[0] % 6) {
    case 0: {
      const studio::Reply r = studio::TableTask(ctx, body);
      CheckReply(r, "/api/table/task");
      if (r.ok()) {
        const Result<TabletopTask> task = TaskFromJson(r.body["task"]);
        Check(task.ok(), "/api/table/task answered a task that does not read back: " +
                             task.status().message());
      }
      break;
    }
    case 1: {
      if (body.is_object() && body.contains("objects") && body["objects"].is_number() &&
          body["objects"].get<double>() > 12) {
        break;  // larger examples are valid, only slow
      }
      CheckReply(studio::SolversExample(ctx, body), "/api/solvers/example");
      break;
    }
    case 2:
      if (SmallProblem(body)) CheckReply(studio::SolversRefine(ctx, body), "/api/solvers/refine");
      break;
    case 3:
      CheckReply(studio::HouseList(ctx, body), "/api/house/list");
      break;
    case 4:
      CheckReply(studio::HouseEpisodes(ctx, body), "/api/house/episodes");
      break;
    case 5: {
      const std::string id = body.is_object() && body.contains("job") && body["job"].is_string()
                                 ? body["job"].get<std::string>()
                                 : "jfuzz";
      CheckReply(studio::JobControl(ctx, id, body), "/api/jobs/ID/control");
      break;
    }
  }
  return 0;
}

}  // namespace spatialcot::fuzz
