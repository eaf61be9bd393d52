// The `spatialcot tabletop` commands, run as a user would.
#include <gtest/gtest.h>

#include "../cli_helpers.h"
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "spatialcot/sim/task_io.h"

namespace {

using ::spatialcot::test::RunCli;
using ::spatialcot::test::Bytes;

namespace fs = std::filesystem;

const std::string kBin = SPATIALCOT_BIN_DIR "/spatialcot";

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kBin)) GTEST_SKIP() << "spatialcot binary not built: " << kBin;
    dir_ = fs::temp_directory_path() / ("sim_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  std::string P(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(CliTest, GenerateRenderCheck) {
  ASSERT_EQ(RunCli("tabletop generate --level 3 --seed 12 --out " + P("t.json")), 0);
  ASSERT_EQ(RunCli("tabletop generate --level 3 --seed 12 --out " + P("t2.json")), 0);
  EXPECT_EQ(Bytes(P("t.json")), Bytes(P("t2.json")));
  const auto task = spatialcot::sim::ReadTaskFile(P("t.json"));
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->level, 3);
  ASSERT_EQ(
      RunCli("tabletop render " + P("t.json") + " --out " + P("o.png") + " --depth " + P("d.png") +
             " --cloud " + P("c.pcd") + " --seed 3 --labels --label-png " + P("l.png")),
      0);
  ASSERT_EQ(RunCli("tabletop render " + P("t.json") + " --out " + P("o2.png") + " --depth " +
                   P("d2.png") + " --cloud " + P("c2.pcd") + " --seed 3 --labels"),
            0);
  EXPECT_EQ(Bytes(P("o.png")), Bytes(P("o2.png")));
  EXPECT_EQ(Bytes(P("d.png")), Bytes(P("d2.png")));
  EXPECT_EQ(Bytes(P("c.pcd")), Bytes(P("c2.pcd")));
  EXPECT_TRUE(fs::exists(P("l.png")));
  EXPECT_EQ(RunCli("tabletop render " + P("t.json") + " --out " + P("top.png") + " --view top"), 0);
  EXPECT_TRUE(fs::exists(P("top.png")));
  EXPECT_EQ(RunCli("tabletop check " + P("t.json")), 1);
  EXPECT_EQ(RunCli("tabletop check " + P("t.json") + " --layout reference"), 0);
  EXPECT_EQ(RunCli("tabletop generate --level 2 --seed 1 --family put_on --out " + P("p.json")), 0);
  EXPECT_EQ(spatialcot::sim::ReadTaskFile(P("p.json"))->family, "put_on");
}

TEST_F(CliTest, BadInputFailsWithoutOverwriting) {
  ASSERT_EQ(RunCli("tabletop generate --level 1 --seed 1 --out " + P("t.json")), 0);
  const std::string before = Bytes(P("t.json"));
  EXPECT_NE(RunCli("tabletop generate --level 7 --seed 1 --out " + P("t.json")), 0);
  EXPECT_NE(RunCli("tabletop generate --level 1 --seed 1 --family stack --out " + P("t.json")), 0);
  EXPECT_NE(RunCli("tabletop generate --level 1 --seed 1 --family nope --out " + P("t.json")), 0);
  EXPECT_EQ(Bytes(P("t.json")), before);
  EXPECT_EQ(RunCli("tabletop check " + P("missing.json")), 2);
  std::ofstream(P("bad.json")) << "{\"instruction\": 3}";
  EXPECT_EQ(RunCli("tabletop check " + P("bad.json")), 2);
  EXPECT_EQ(RunCli("tabletop render " + P("bad.json") + " --out " + P("x.png")), 2);
  EXPECT_FALSE(fs::exists(P("x.png")));
  EXPECT_EQ(RunCli("tabletop render " + P("t.json") + " --out " + P("x.png") + " --view side"), 2);
  EXPECT_FALSE(fs::exists(P("x.png")));
  EXPECT_NE(RunCli("tabletop render " + P("t.json") + " --out " + P("nodir/x.png")), 0);
  EXPECT_EQ(RunCli("tabletop check " + P("t.json") + " --layout sideways"), 2);
}

}  // namespace
