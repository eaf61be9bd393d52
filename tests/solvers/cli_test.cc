#include <gtest/gtest.h>

#include "../data_files.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "spatialcot/core/io.h"
#include "spatialcot/solvers/placement.h"

namespace spatialcot::solvers {
namespace {

namespace fs = std::filesystem;

int RunCli(const std::string& args) {
  const std::string cmd =
      std::string(SPATIALCOT_BIN_DIR) + "/spatialcot " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() / ("solvers_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(Cli, PathGridAndOmpl) {
  SPATIALCOT_DATA_OR_SKIP(kMaps, "maps/movingai");
  const fs::path out = TempDir() / "path.json";
  for (const std::string planner : {"grid", "ompl"}) {
    ASSERT_EQ(RunCli("path --map " + (kMaps / "maze-32-32-4.map").string() + " --scen " +
                     (kMaps / "maze-32-32-4.scen").string() + " --limit 10 --planner " + planner +
                     " --json " + out.string()),
              0);
    const auto j = ReadJsonFile(out);
    ASSERT_TRUE(j.ok()) << j.status();
    EXPECT_EQ((*j)["summary"]["total"], 10);
    EXPECT_EQ((*j)["summary"]["solved"], 10);
    ASSERT_EQ((*j)["queries"].size(), 10u);
    const auto& q = (*j)["queries"][0];
    EXPECT_TRUE(q.contains("start") && q.contains("goal") && q.contains("optimal") &&
                q.contains("time_ms") && q.contains("status"));
    if (planner == "grid") {
      EXPECT_NEAR((*j)["summary"]["max_ratio"].get<double>(), 1.0, 1e-6);
    } else {
      EXPECT_LE((*j)["summary"]["mean_ratio"].get<double>(), 1.05);
    }
  }
  EXPECT_NE(RunCli("path --map /nonexistent.map --scen /nonexistent.scen --json " + out.string()),
            0);
}

TEST(Cli, RefineFeasibleAndInfeasible) {
  const fs::path dir = TempDir();
  PlacementProblem p;
  p.region = {{-0.5, -0.3}, {0.5, -0.3}, {0.5, 0.3}, {-0.5, 0.3}};
  p.objects = {{"a", Footprint::Box(0.2, 0.2), {}, {0.0, 0.0, 0.0}, true},
               {"b", Footprint::Disc(0.2), {}, {0.05, 0.0, 0.0}, true}};
  ASSERT_TRUE(WriteJsonFile(dir / "p.json", ToJson(p)).ok());
  for (const std::string solver : {"ceres", "ipopt", "auto"}) {
    ASSERT_EQ(RunCli("refine " + (dir / "p.json").string() + " --solver " + solver + " --json " +
                     (dir / "out.json").string()),
              0);
    const auto j = ReadJsonFile(dir / "out.json");
    ASSERT_TRUE(j.ok());
    EXPECT_TRUE((*j)["feasible"].get<bool>());
    ASSERT_EQ((*j)["poses"].size(), 2u);
    std::vector<Pose2> poses;
    for (const auto& jp : (*j)["poses"]) poses.push_back({jp["x"], jp["y"], jp["yaw_rad"]});
    EXPECT_TRUE(CheckPlacement(p, poses).empty());
  }
  p.objects[0].footprint = Footprint::Box(2.0, 0.2);
  ASSERT_TRUE(WriteJsonFile(dir / "bad.json", ToJson(p)).ok());
  EXPECT_EQ(RunCli("refine " + (dir / "bad.json").string() + " --json " +
                   (dir / "bad_out.json").string()),
            2);
  const auto j = ReadJsonFile(dir / "bad_out.json");
  ASSERT_TRUE(j.ok());
  EXPECT_FALSE((*j)["feasible"].get<bool>());
}

TEST(Cli, RefineABatchWritesOneResultPerLineAsSingleProblemsDo) {
  const fs::path dir = TempDir();
  PlacementProblem p;
  p.region = {{-0.5, -0.3}, {0.5, -0.3}, {0.5, 0.3}, {-0.5, 0.3}};
  p.objects = {{"a", Footprint::Box(0.2, 0.2), {}, {0.0, 0.0, 0.0}, true},
               {"b", Footprint::Disc(0.2), {}, {0.05, 0.0, 0.0}, true}};
  PlacementProblem too_wide = p;
  too_wide.objects[0].footprint = Footprint::Box(2.0, 0.2);
  {
    std::ofstream batch(dir / "batch.jsonl");
    batch << ToJson(p).dump() << "\n\n" << ToJson(too_wide).dump() << "\n{\"region\": 3}\n";
  }
  // A line that cannot be read fails the command (exit 2) after every line is answered.
  ASSERT_EQ(RunCli("refine " + (dir / "batch.jsonl").string() + " --json " +
                   (dir / "out.jsonl").string()),
            2);
  const Result<std::string> text = ReadTextFile(dir / "out.jsonl");
  ASSERT_TRUE(text.ok());
  std::vector<Json> lines;
  std::istringstream in(*text);
  for (std::string line; std::getline(in, line);) lines.push_back(Json::parse(line));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["line"], 1);
  EXPECT_TRUE(lines[0]["feasible"].get<bool>());
  EXPECT_EQ(lines[1]["line"], 3);  // the empty line 2 is skipped
  EXPECT_FALSE(lines[1]["feasible"].get<bool>());
  EXPECT_EQ(lines[1]["status"], std::string(StatusCodeName(StatusCode::kInfeasible)));
  EXPECT_EQ(lines[2]["line"], 4);
  EXPECT_EQ(lines[2]["status"], std::string(StatusCodeName(StatusCode::kInvalidArgument)));
  // The feasible line's poses are those of the problem refined alone.
  ASSERT_TRUE(WriteJsonFile(dir / "p.json", ToJson(p)).ok());
  ASSERT_EQ(RunCli("refine " + (dir / "p.json").string() + " --json " + (dir / "one.json").string()),
            0);
  const auto one = ReadJsonFile(dir / "one.json");
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(lines[0]["poses"], (*one)["poses"]);
}

}  // namespace
}  // namespace spatialcot::solvers
