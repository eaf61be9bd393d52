// The studio's server in process (docs/studio.md): the page, the API's answers and errors, the
// limits, the data folders, jobs and their event streams, against the loops run directly.
#include <Eigen/Core>  // before httplib.h: resolv.h's _res macro breaks Eigen

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "spatialcot/core/io.h"
#include "spatialcot/planner/tabletop_loop.h"
#include "spatialcot/sim/generator.h"
#include "spatialcot/studio/studio.h"
#include "spatialcot/vlm/heuristic.h"

namespace spatialcot::studio {
namespace {

namespace fs = std::filesystem;

const fs::path kRepoData = SPATIALCOT_REPO_DATA_DIR;
const fs::path kHouses = kRepoData / "houses" / "procthor" / "tiny-val.jsonl.gz";

// A studio on a free port, served on its own thread for one test.
class Running {
 public:
  explicit Running(StudioOptions o) : studio_(std::move(o)) {
    const Result<int> port = studio_.Bind();
    if (!port.ok()) throw std::runtime_error(port.status().message());
    port_ = *port;
    thread_ = std::thread([this] { studio_.Serve(); });
  }
  ~Running() {
    studio_.Stop();
    thread_.join();
  }
  httplib::Client Client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(120, 0);
    return c;
  }

 private:
  Studio studio_;
  int port_ = 0;
  std::thread thread_;
};

StudioOptions Options() {
  StudioOptions o;
  o.port = 0;
  o.data_dirs = {kRepoData.string()};
  return o;
}

struct Answer {
  int status = 0;
  Json body;
};

Answer Post(httplib::Client& c, const std::string& path, const std::string& body) {
  const httplib::Result r = c.Post(path, body, "application/json");
  if (!r) return {0, Json()};
  Answer a{r->status, Json()};
  a.body = Json::parse(r->body, nullptr, false);
  return a;
}

Answer Post(httplib::Client& c, const std::string& path, const Json& body) {
  return Post(c, path, body.dump());
}

Answer Get(httplib::Client& c, const std::string& path) {
  const httplib::Result r = c.Get(path);
  if (!r) return {0, Json()};
  return {r->status, Json::parse(r->body, nullptr, false)};
}

// Reads a job's event stream on its own thread.
class EventReader {
 public:
  struct Event {
    std::string name;
    Json data;
  };
  EventReader(const Running& studio, const std::string& path) : client_(studio.Client()) {
    thread_ = std::thread([this, path] {
      std::string buffer;
      client_.Get(path, [&](const char* data, size_t n) {
        buffer.append(data, n);
        size_t end;
        while ((end = buffer.find("\n\n")) != std::string::npos) {
          const std::string frame = buffer.substr(0, end);
          buffer.erase(0, end + 2);
          Event e;
          std::istringstream lines(frame);
          for (std::string line; std::getline(lines, line);) {
            if (line.rfind("event: ", 0) == 0) e.name = line.substr(7);
            if (line.rfind("data: ", 0) == 0) e.data = Json::parse(line.substr(6), nullptr, false);
          }
          if (e.name.empty()) continue;  // a keep-alive comment
          std::lock_guard lock(mutex_);
          events_.push_back(std::move(e));
          changed_.notify_all();
        }
        return true;
      });
      std::lock_guard lock(mutex_);
      closed_ = true;
      changed_.notify_all();
    });
  }
  ~EventReader() { thread_.join(); }

  /// Waits until `count` events named `name` arrived (or the stream closed); returns how many.
  int WaitFor(const std::string& name, int count, double timeout_s = 120.0) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                      [&] { return CountLocked(name) >= count || closed_; });
    return CountLocked(name);
  }
  void WaitClosed(double timeout_s = 300.0) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return closed_; });
  }
  std::vector<Event> events() {
    std::lock_guard lock(mutex_);
    return events_;
  }

 private:
  int CountLocked(const std::string& name) const {
    int n = 0;
    for (const Event& e : events_) n += e.name == name;
    return n;
  }
  httplib::Client client_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Event> events_;
  bool closed_ = false;
  std::thread thread_;
};

void ExpectError(const Answer& a, int status, const std::string& code) {
  EXPECT_EQ(a.status, status) << a.body.dump();
  ASSERT_TRUE(a.body.is_object()) << "the error body is not JSON";
  ASSERT_TRUE(a.body.contains("error")) << a.body.dump();
  EXPECT_EQ(a.body["error"]["code"], code) << a.body.dump();
  EXPECT_FALSE(a.body["error"]["message"].get<std::string>().empty());
}

TEST(Studio, ServesThePageAndWhatItCanDo) {
  Running s(Options());
  httplib::Client c = s.Client();
  const httplib::Result page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(page->body.find("<html"), std::string::npos);
  const Answer info = Get(c, "/api/info");
  ASSERT_EQ(info.status, 200);
  EXPECT_EQ(info.body["families"].size(), sim::TaskFamilies().size());
  EXPECT_EQ(info.body["data"][0], fs::canonical(kRepoData).string());
  const Answer example = Post(c, "/api/table/task", Json{{"path", "tasks/L2-put_on-3.json"}});
  ASSERT_EQ(example.status, 200) << example.body.dump();
  EXPECT_EQ(example.body["task"]["id"], "L2-put_on-3");
  const Answer files = Get(c, "/api/files?ext=.jsonl.gz");
  ASSERT_EQ(files.status, 200);
  bool listed = false;
  for (const Json& f : files.body["files"]) listed |= f["path"] == fs::canonical(kHouses).string();
  EXPECT_TRUE(listed) << files.body.dump();
}

TEST(Studio, BadRequestsAreJsonErrorsWithTheirStatus) {
  StudioOptions o = Options();
  o.max_body_bytes = 4096;
  Running s(o);
  httplib::Client c = s.Client();
  ExpectError(Post(c, "/api/table/task", std::string("{\"level\": 2,")), 400, "invalid_argument");
  // A number too large for a double (nlohmann's out_of_range, not a parse error; found by fuzzing).
  ExpectError(Post(c, "/api/table/task", std::string("{\"seed\": 2e2222222}")), 400, "invalid_argument");
  ExpectError(Post(c, "/api/table/task", std::string(5000, ' ')), 413, "payload_too_large");
  ExpectError(Post(c, "/api/table/task", Json{{"family", "juggling"}}), 404, "not_found");
  ExpectError(Post(c, "/api/table/task", Json{{"level", 7}}), 400, "invalid_argument");
  ExpectError(Post(c, "/api/table/task", Json{{"level", "two"}}), 400, "invalid_argument");
  // Beyond int's range, as a float or an integer (999E9 was a float-cast overflow; fuzzing).
  ExpectError(Post(c, "/api/table/task", std::string("{\"level\": 999E9}")), 400, "invalid_argument");
  ExpectError(Post(c, "/api/table/task", std::string("{\"seed\": 99999999999999}")), 400,
              "invalid_argument");
  ExpectError(Post(c, "/api/table/task", std::string("{\"level\": 2.5}")), 400, "invalid_argument");
  ExpectError(Post(c, "/api/table/task", Json{{"path", "/etc/passwd"}}), 403, "permission_denied");
  ExpectError(Post(c, "/api/table/task", Json{{"path", "../../../../etc/passwd"}}), 403,
              "permission_denied");
  ExpectError(Post(c, "/api/house/list", Json{{"path", "houses/none.jsonl.gz"}}), 404, "not_found");
  ExpectError(Post(c, "/api/table/run", Json{{"task", 3}}), 400, "invalid_argument");
  ExpectError(Post(c, "/api/table/observe", Json::object()), 400, "invalid_argument");
  ExpectError(Post(c, "/api/solvers/refine", Json{{"problem", {{"region", 1}}}}), 400,
              "invalid_argument");
  ExpectError(Get(c, "/api/jobs/j0123"), 404, "not_found");
  ExpectError(Post(c, "/api/jobs/j0123/cancel", Json::object()), 404, "not_found");
  ExpectError(Get(c, "/api/nothing"), 404, "not_found");
  ExpectError(Get(c, "/nothing.js"), 404, "not_found");
}

TEST(Studio, ASymbolicLinkOutOfTheDataFoldersIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "studio_test_links";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::create_symlink("/etc/passwd", dir / "task.json");
  StudioOptions o = Options();
  o.data_dirs.push_back(dir.string());
  Running s(o);
  httplib::Client c = s.Client();
  ExpectError(Post(c, "/api/table/task", Json{{"path", (dir / "task.json").string()}}), 403,
              "permission_denied");
  fs::remove_all(dir);
}

// The task of level 2, seed 3 as the API gives it.
Json TaskOf(httplib::Client& c) {
  const Answer task = Post(c, "/api/table/task", Json{{"level", 2}, {"seed", 3}});
  EXPECT_EQ(task.status, 200) << task.body.dump();
  return task.body["task"];
}

TEST(Studio, TheObservationShowsTheSceneGraph) {
  Running s(Options());
  httplib::Client c = s.Client();
  const Json task = TaskOf(c);
  const Answer obs = Post(c, "/api/table/observe", Json{{"task", task}});
  ASSERT_EQ(obs.status, 200) << obs.body.dump();
  EXPECT_EQ(obs.body["width"], 640);
  EXPECT_EQ(obs.body["image"].get<std::string>().rfind("data:image/png;base64,", 0), 0u);
  EXPECT_EQ(obs.body["objects"].size(), task["scene"]["objects"].size());
  for (const Json& o : obs.body["objects"]) {
    ASSERT_TRUE(o["point"].is_array());
    const double x = o["point"][0], y = o["point"][1];
    EXPECT_TRUE(x > 0.0 && x < 1.0 && y > 0.0 && y < 1.0) << o.dump();
    EXPECT_LE(o["box"][0].get<double>(), x);
    EXPECT_GE(o["box"][2].get<double>(), x);
  }
  EXPECT_GE(obs.body["table"].size(), 3u);
}

TEST(Studio, ATableEpisodeStreamsTheStepsTheLoopTakes) {
  Running s(Options());
  httplib::Client c = s.Client();
  const Json task_json = TaskOf(c);
  const Answer run = Post(c, "/api/table/run", Json{{"task", task_json}});
  ASSERT_EQ(run.status, 200) << run.body.dump();
  EventReader reader(s, run.body["events"]);
  reader.WaitClosed();
  const std::vector<EventReader::Event> events = reader.events();
  ASSERT_GE(events.size(), 3u);
  EXPECT_EQ(events.front().name, "start");
  EXPECT_EQ(events.back().name, "done");

  // The same episode run directly.
  const TabletopTask task = TaskFromJson(task_json).value();
  auto heuristic = vlm::MakeHeuristicReasoner();
  const planner::EpisodeRecord direct = planner::RunTabletopEpisode(task, *heuristic, {});
  const Json& done = events.back().data;
  EXPECT_EQ(done["success"], direct.success);
  EXPECT_EQ(done["moves"], direct.moves);
  EXPECT_EQ(done["collided"], direct.collided);
  EXPECT_EQ(done["goal"], direct.goal_summary);
  std::vector<std::string> streamed;
  for (const auto& e : events) {
    if (e.name != "step") continue;
    streamed.push_back(e.data["parsed_action"]);
    EXPECT_TRUE(e.data["scene"].is_object());
  }
  ASSERT_EQ(streamed.size(), direct.log.size());
  for (size_t i = 0; i < streamed.size(); ++i) EXPECT_EQ(streamed[i], direct.log[i].parsed_action);
  EXPECT_EQ(done["episode"]["log"].size(), direct.log.size());
  EXPECT_EQ(Get(c, "/api/jobs/" + run.body["job"].get<std::string>()).body["state"], "done");
}

TEST(Studio, AHouseEpisodeWaitsForThePageAndTakesItsSubgoal) {
  if (!fs::exists(kHouses)) GTEST_SKIP() << "no " << kHouses;
  Running s(Options());
  httplib::Client c = s.Client();
  const std::string houses = kHouses.string();
  const Answer episodes =
      Post(c, "/api/house/episodes", Json{{"path", houses}, {"index", 0}, {"count", 2}, {"seed", 1}});
  ASSERT_EQ(episodes.status, 200) << episodes.body.dump();
  ASSERT_FALSE(episodes.body["episodes"].empty());
  const Answer map = Post(c, "/api/house/map", Json{{"path", houses}, {"index", 0}});
  ASSERT_EQ(map.status, 200);
  EXPECT_GT(map.body["width"].get<int>(), 100);

  const Answer run = Post(c, "/api/house/run", Json{{"path", houses},
                                                    {"index", 0},
                                                    {"episode", episodes.body["episodes"][0]},
                                                    {"mode", "step"}});
  ASSERT_EQ(run.status, 200) << run.body.dump();
  const std::string job = run.body["job"];
  EventReader reader(s, run.body["events"]);
  ASSERT_EQ(reader.WaitFor("view", 1), 1);
  // Waiting: no step is taken until the page says so.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(reader.WaitFor("step", 1, 0.0), 0);
  EXPECT_EQ(Get(c, "/api/jobs/" + job).body["state"], "waiting");

  ASSERT_EQ(Post(c, "/api/jobs/" + job + "/control", Json{{"action", "step"}}).status, 200);
  ASSERT_EQ(reader.WaitFor("step", 1), 1);
  ASSERT_EQ(reader.WaitFor("view", 2), 2);
  const Answer go = Post(c, "/api/jobs/" + job + "/control",
                         Json{{"action", "goto"}, {"point", {0.5, 0.9}}});
  ASSERT_EQ(go.status, 200) << go.body.dump();
  ASSERT_EQ(reader.WaitFor("step", 2), 2);
  const std::vector<EventReader::Event> events = reader.events();
  const Json* second = nullptr;
  int steps = 0;
  for (const auto& e : events) {
    if (e.name == "step" && ++steps == 2) second = &e.data;
  }
  ASSERT_NE(second, nullptr);
  EXPECT_EQ((*second)["proposed"], Json::array({0.5, 0.9})) << second->dump();
  EXPECT_EQ((*second)["thought"], "(the subgoal was chosen in the studio)");
  EXPECT_TRUE((*second)["pose"].is_array());

  ExpectError(Post(c, "/api/jobs/" + job + "/control", Json{{"action", "fly"}}), 400,
              "invalid_argument");
  ExpectError(Post(c, "/api/jobs/" + job + "/control",
                   Json{{"action", "goto"}, {"point", {1.5, 0.2}}}),
              400, "invalid_argument");
  // Cancelled while it waits for the next subgoal: it stops there, no step taken, no error.
  ASSERT_EQ(reader.WaitFor("view", 3), 3);
  ASSERT_EQ(Post(c, "/api/jobs/" + job + "/cancel", Json::object()).status, 200);
  reader.WaitClosed();
  EXPECT_EQ(reader.events().back().name, "cancelled");
  EXPECT_EQ(reader.WaitFor("step", 3, 0.0), 2);
  EXPECT_EQ(reader.events().back().data["message"], "cancelled");
  EXPECT_EQ(reader.events().back().data["reasoner_errors"], 0);
  for (const auto& e : reader.events()) {
    if (e.name == "view") EXPECT_TRUE(e.data["waiting"].get<bool>());  // step mode
  }
  EXPECT_EQ(Get(c, "/api/jobs/" + job).body["state"], "cancelled");
  ExpectError(Post(c, "/api/jobs/" + job + "/control", Json{{"action", "step"}}), 409,
              "failed_precondition");
}

TEST(Studio, JobsAreIndependentAndLimited) {
  if (!fs::exists(kHouses)) GTEST_SKIP() << "no " << kHouses;
  StudioOptions o = Options();
  o.max_jobs = 2;
  Running s(o);
  httplib::Client c = s.Client();
  const std::string houses = kHouses.string();
  const Answer episodes =
      Post(c, "/api/house/episodes", Json{{"path", houses}, {"index", 1}, {"count", 2}, {"seed", 4}});
  ASSERT_EQ(episodes.status, 200) << episodes.body.dump();
  // Two stepped episodes wait side by side; a third is refused while they run.
  std::vector<std::string> jobs;
  for (int i = 0; i < 2; ++i) {
    const Answer run = Post(c, "/api/house/run", Json{{"path", houses},
                                                      {"index", 1},
                                                      {"episode", episodes.body["episodes"][i]},
                                                      {"mode", "step"}});
    ASSERT_EQ(run.status, 200) << run.body.dump();
    jobs.push_back(run.body["job"]);
  }
  EXPECT_NE(jobs[0], jobs[1]);
  ExpectError(Post(c, "/api/table/run", Json{{"task", TaskOf(c)}}), 429, "resource_exhausted");
  EventReader first(s, "/api/jobs/" + jobs[0] + "/events");
  EventReader second(s, "/api/jobs/" + jobs[1] + "/events");
  ASSERT_EQ(first.WaitFor("start", 1), 1);
  ASSERT_EQ(second.WaitFor("start", 1), 1);
  EXPECT_EQ(first.events()[0].data["episode_id"], episodes.body["episodes"][0]["episode_id"]);
  EXPECT_EQ(second.events()[0].data["episode_id"], episodes.body["episodes"][1]["episode_id"]);
  // Stepping one leaves the other waiting.
  ASSERT_EQ(first.WaitFor("view", 1), 1);
  ASSERT_EQ(Post(c, "/api/jobs/" + jobs[0] + "/control", Json{{"action", "step"}}).status, 200);
  ASSERT_EQ(first.WaitFor("step", 1), 1);
  EXPECT_EQ(second.WaitFor("step", 1, 0.2), 0);
  for (const std::string& j : jobs) Post(c, "/api/jobs/" + j + "/cancel", Json::object());
  first.WaitClosed();
  second.WaitClosed();
  EXPECT_EQ(Post(c, "/api/table/run", Json{{"task", TaskOf(c)}}).status, 200);
}

TEST(Studio, RefinesAPlacementProblemWithEachSolver) {
  Running s(Options());
  httplib::Client c = s.Client();
  const Answer example = Post(c, "/api/solvers/example", Json{{"seed", 3}, {"objects", 6}});
  ASSERT_EQ(example.status, 200) << example.body.dump();
  for (const std::string solver : {"auto", "fast", "ceres", "ipopt"}) {
    const Answer r = Post(c, "/api/solvers/refine",
                          Json{{"problem", example.body["problem"]}, {"solver", solver}});
    ASSERT_EQ(r.status, 200) << r.body.dump();
    ASSERT_TRUE(r.body["feasible"].get<bool>()) << solver << ": " << r.body.dump();
    EXPECT_TRUE(r.body["after"]["violations"].empty()) << solver;
    EXPECT_EQ(r.body["after"]["poses"].size(), example.body["problem"]["objects"].size());
  }
  ExpectError(Post(c, "/api/solvers/refine",
                   Json{{"problem", example.body["problem"]}, {"solver", "magic"}}),
              400, "invalid_argument");
  // An infeasible problem is an answer: 200 with feasible false and why.
  Json crowded = example.body["problem"];
  crowded["region"] = Json::array({{0.0, 0.0}, {0.05, 0.0}, {0.05, 0.05}, {0.0, 0.05}});
  const Answer none = Post(c, "/api/solvers/refine", Json{{"problem", crowded}});
  ASSERT_EQ(none.status, 200) << none.body.dump();
  EXPECT_FALSE(none.body["feasible"].get<bool>());
  EXPECT_FALSE(none.body["message"].get<std::string>().empty());
}

TEST(Studio, CallerErrorsInTheOptionsThrow) {
  StudioOptions o = Options();
  o.data_dirs = {"/no/such/folder"};
  EXPECT_THROW(Studio{o}, std::invalid_argument);
  o = Options();
  o.max_jobs = 0;
  EXPECT_THROW(Studio{o}, std::invalid_argument);
}

}  // namespace
}  // namespace spatialcot::studio
