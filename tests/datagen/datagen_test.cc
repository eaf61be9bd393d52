// Stage-1 training data: every written answer re-verified by the independent checker, the checker
// catches a wrong answer, byte-identical output for a seed (whatever the threads), shards merged
// into exactly one process's bytes, yes/no balance, and the caller errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "../cli_helpers.h"
#include "../data_files.h"
#include "spatialcot/core/io.h"
#include "spatialcot/datagen/alignment.h"
#include "spatialcot/datagen/cot.h"

namespace spatialcot::datagen {
namespace {

namespace fs = std::filesystem;
using test::Bytes;

fs::path Fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("spatialcot_datagen_test_" + name);
  fs::remove_all(p);
  return p;
}

// Every file of a data set folder, name -> bytes.
std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = Bytes(e.path());
  }
  return out;
}

AlignmentOptions Tabletop(int64_t n, uint64_t seed) {
  AlignmentOptions o;
  o.world = DataWorld::kTabletop;
  o.n = n;
  o.seed = seed;
  o.width_px = 320;
  o.height_px = 240;
  // At 320 x 240 an object needs fewer pixels (the same share of the image as 200 at 640 x 480).
  o.min_object_pixels = 50;
  o.threads = 1;
  return o;
}

TEST(DatagenTest, TabletopSamplesPassTheIndependentCheck) {
  const fs::path out = Fresh("table");
  const Result<DatasetSummary> s = GenerateAlignment(Tabletop(96, 5), out);
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->samples, 96);
  for (const Form& f : FormsOf(DataWorld::kTabletop)) {
    EXPECT_GT(s->by_form.count(Name(f)) ? s->by_form.at(Name(f)) : 0, 0) << Name(f);
  }
  EXPECT_TRUE(s->refused_by_form.empty());
  // Yes / no answers are balanced.
  const int64_t asked = s->by_form.at("compatibility.understanding");
  const int64_t yes = s->yes_by_form.count("compatibility.understanding")
                          ? s->yes_by_form.at("compatibility.understanding")
                          : 0;
  EXPECT_LE(std::abs(2 * yes - asked), std::max<int64_t>(2, asked / 5)) << yes << " of " << asked;
  const Result<CheckReport> r = CheckDataset(out);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->checked, 96);
  EXPECT_EQ(r->wrong, 0) << (r->errors.empty() ? "" : r->errors.front());
  for (const char* f :
       {"sharegpt.jsonl", "llava.jsonl", "truth.jsonl", "manifest.json", "dataset_info.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  fs::remove_all(out);
}

TEST(DatagenTest, TheCheckerFindsAWrongAnswer) {
  const fs::path out = Fresh("wrong");
  ASSERT_TRUE(GenerateAlignment(Tabletop(24, 6), out).ok());
  // Turn the first yes/no answer around.
  std::string chats = Bytes(out / "sharegpt.jsonl");
  const std::string yes = "\"content\":\"yes\"";
  const std::string no = "\"content\":\"no\"";
  const size_t at_yes = chats.find(yes);
  const size_t at_no = chats.find(no);
  ASSERT_TRUE(at_yes != std::string::npos || at_no != std::string::npos);
  if (at_yes != std::string::npos && (at_no == std::string::npos || at_yes < at_no)) {
    chats.replace(at_yes, yes.size(), no);
  } else {
    chats.replace(at_no, no.size(), yes);
  }
  std::ofstream(out / "sharegpt.jsonl", std::ios::binary) << chats;
  const Result<CheckReport> r = CheckDataset(out);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->wrong, 1);
  fs::remove_all(out);
}

TEST(DatagenTest, OneFormAloneStillGivesNSamples) {
  // A view without a clean pair cannot serve a relation sample: that sample gets a spare view.
  AlignmentOptions o = Tabletop(64, 9);
  o.types = {SampleType::kRelation};
  const fs::path out = Fresh("relations");
  const Result<DatasetSummary> s = GenerateAlignment(o, out);
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->samples, 64);
  EXPECT_EQ(s->by_form.size(), 2u);
  const Result<CheckReport> r = CheckDataset(out);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->wrong, 0) << (r->errors.empty() ? "" : r->errors.front());
  fs::remove_all(out);
}

TEST(DatagenTest, SameSeedSameBytesWhateverTheThreads) {
  const fs::path a = Fresh("det_a");
  const fs::path b = Fresh("det_b");
  AlignmentOptions o = Tabletop(40, 7);
  ASSERT_TRUE(GenerateAlignment(o, a).ok());
  o.threads = 3;
  ASSERT_TRUE(GenerateAlignment(o, b).ok());
  EXPECT_EQ(Files(a), Files(b));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(DatagenTest, MergedShardsEqualOneProcess) {
  const fs::path whole = Fresh("whole");
  AlignmentOptions o = Tabletop(45, 8);
  o.image_format = ImageFormat::kJpeg;
  ASSERT_TRUE(GenerateAlignment(o, whole).ok());
  std::vector<fs::path> shards;
  for (int i = 2; i >= 0; --i) {  // any order
    AlignmentOptions s = o;
    s.shard = Shard{i, 3};
    shards.push_back(Fresh("shard" + std::to_string(i)));
    const Result<DatasetSummary> r = GenerateAlignment(s, shards.back());
    ASSERT_TRUE(r.ok()) << r.status().message();
  }
  const fs::path merged = Fresh("merged");
  const Result<DatasetSummary> m = MergeShards(shards, merged);
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_EQ(Files(merged), Files(whole));
  // JPEG images are checked too (encoded again from the rebuilt view).
  const Result<CheckReport> checked = CheckDataset(merged);
  ASSERT_TRUE(checked.ok()) << checked.status().message();
  EXPECT_EQ(checked->wrong, 0) << (checked->errors.empty() ? "" : checked->errors.front());
  // A missing shard is refused, and nothing is written.
  const fs::path partial = Fresh("partial");
  const Result<DatasetSummary> missing = MergeShards({shards[0], shards[1]}, partial);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("missing"), std::string::npos)
      << missing.status().message();
  EXPECT_FALSE(fs::exists(partial));
  for (const fs::path& p : shards) fs::remove_all(p);
  fs::remove_all(whole);
  fs::remove_all(merged);
}

TEST(DatagenTest, HouseSamplesPassTheIndependentCheck) {
  SPATIALCOT_DATA_OR_SKIP(houses, "houses/procthor/tiny-val.jsonl.gz");
  SPATIALCOT_DATA_OR_SKIP(assets, "houses/procthor/asset-database.json");
  AlignmentOptions o;
  o.world = DataWorld::kHouse;
  o.houses = houses;
  o.assets = assets;
  o.n = 32;
  o.seed = 3;
  o.width_px = 320;
  o.height_px = 240;
  o.min_object_pixels = 50;
  o.threads = 2;
  const fs::path out = Fresh("house");
  const Result<DatasetSummary> s = GenerateAlignment(o, out);
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->samples, 32);
  for (const Form& f : FormsOf(DataWorld::kHouse)) {
    EXPECT_GT(s->by_form.count(Name(f)) ? s->by_form.at(Name(f)) : 0, 0) << Name(f);
  }
  const Result<CheckReport> r = CheckDataset(out);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->checked, 32);
  EXPECT_EQ(r->wrong, 0) << (r->errors.empty() ? "" : r->errors.front());
  fs::remove_all(out);
}

TEST(DatagenTest, NavigationCotAnswersAreTheNearestCandidateByPathAndShardsMerge) {
  SPATIALCOT_DATA_OR_SKIP(houses, "houses/procthor/tiny-val.jsonl.gz");
  SPATIALCOT_DATA_OR_SKIP(assets, "houses/procthor/asset-database.json");
  CotOptions o;
  o.houses = houses;
  o.assets = assets;
  o.n = 12;
  o.seed = 4;
  o.width_px = 320;
  o.height_px = 240;
  o.min_target_pixels = 50;
  o.threads = 2;
  const fs::path whole = Fresh("cot");
  const Result<DatasetSummary> s = GenerateCot(o, whole);
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->samples, 12);
  EXPECT_EQ(s->by_form.at("navigation.cot"), 12);
  const Result<CheckReport> r = CheckDataset(whole);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->checked, 12);
  EXPECT_EQ(r->wrong, 0) << (r->errors.empty() ? "" : r->errors.front());
  // Every answer is "Thought: ...\nAction: I should go to (x, y) to find the ...", the thought
  // without the point; the annotated images are there.
  std::istringstream lines(Bytes(whole / "sharegpt.jsonl"));
  std::string line;
  while (std::getline(lines, line)) {
    const Json j = Json::parse(line);
    const std::string answer = j["messages"][1]["content"];
    ASSERT_EQ(answer.rfind("Thought: ", 0), 0u) << answer;
    const size_t action = answer.find("\nAction: I should go to (");
    ASSERT_NE(action, std::string::npos) << answer;
    EXPECT_FALSE(std::regex_search(answer.substr(0, action), std::regex(R"(\(\d\.\d+, \d\.\d+\))")))
        << answer;
  }
  std::istringstream truth(Bytes(whole / "truth.jsonl"));
  while (std::getline(truth, line)) {
    const std::string id = Json::parse(line)["id"];
    EXPECT_TRUE(fs::exists(whole / ("images/annotated/" + id + ".png"))) << id;
  }
  // Shards merge into the same bytes.
  std::vector<fs::path> shards;
  for (int i = 0; i < 2; ++i) {
    CotOptions part = o;
    part.shard = Shard{i, 2};
    shards.push_back(Fresh("cot_shard" + std::to_string(i)));
    ASSERT_TRUE(GenerateCot(part, shards.back()).ok());
  }
  const fs::path merged = Fresh("cot_merged");
  ASSERT_TRUE(MergeShards(shards, merged).ok());
  EXPECT_EQ(Files(merged), Files(whole));
  for (const fs::path& p : {whole, merged, shards[0], shards[1]}) fs::remove_all(p);
}

TEST(DatagenTest, TableCotAnswersAreMovesTheWorldExecutesOrDoneWhenTheGoalHolds) {
  CotOptions o;
  o.world = DataWorld::kTabletop;
  o.n = 24;
  o.seed = 6;
  o.width_px = 320;
  o.height_px = 240;
  o.threads = 2;
  for (const bool rationale : {true, false}) {
    o.rationale = rationale;
    const fs::path out = Fresh(rationale ? "table_cot" : "table_direct");
    const Result<DatasetSummary> s = GenerateCot(o, out);
    ASSERT_TRUE(s.ok()) << s.status().message();
    EXPECT_EQ(s->samples, 24);
    EXPECT_EQ(s->by_form.at(rationale ? "manipulation.cot" : "manipulation.direct"), 24);
    const Result<CheckReport> r = CheckDataset(out);
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(r->wrong, 0) << (r->errors.empty() ? "" : r->errors.front());
    std::istringstream lines(Bytes(out / "sharegpt.jsonl"));
    std::string line;
    while (std::getline(lines, line)) {
      const std::string answer = Json::parse(line)["messages"][1]["content"];
      EXPECT_EQ(answer.rfind(rationale ? "Thought: " : "Action: ", 0), 0u) << answer;
    }
    fs::remove_all(out);
  }
}

TEST(DatagenTest, CotSameSeedSameBytesWhateverTheThreads) {
  // Stage 2 shares work between the samples of a view (fields, encoded images) and between the
  // views of a house: none of it may depend on which thread made what.
  SPATIALCOT_DATA_OR_SKIP(houses, "houses/procthor/tiny-val.jsonl.gz");
  SPATIALCOT_DATA_OR_SKIP(assets, "houses/procthor/asset-database.json");
  for (const DataWorld world : {DataWorld::kHouse, DataWorld::kTabletop}) {
    CotOptions o;
    o.world = world;
    o.houses = houses;
    o.assets = assets;
    o.n = 16;
    o.seed = 11;
    o.width_px = 320;
    o.height_px = 240;
    o.min_target_pixels = 50;
    o.threads = 1;
    const fs::path a = Fresh("cot_det_a");
    const fs::path b = Fresh("cot_det_b");
    ASSERT_TRUE(GenerateCot(o, a).ok());
    o.threads = 3;
    ASSERT_TRUE(GenerateCot(o, b).ok());
    EXPECT_EQ(Files(a), Files(b)) << Name(world);
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

TEST(DatagenTest, TheLeakageFilterRejectsRationalesThatGiveTheAnswer) {
  const Vector2 answer(0.35, 0.85);
  EXPECT_FALSE(
      RationaleLeak("The mug is usually in a kitchen; the door on the left leads there.", answer));
  EXPECT_EQ(RationaleLeak("The red dot at (0.35, 0.85) is the goal.", answer), "coordinates");
  EXPECT_EQ(RationaleLeak("Head for x = 0.35 near the door.", answer), "the answer's numbers");
  EXPECT_EQ(RationaleLeak("So I should go to the kitchen door.", answer), "the action");
  EXPECT_EQ(RationaleLeak("  ", answer), "empty");
  CotOptions o;
  o.world = DataWorld::kHouse;  // no houses given
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(DatagenTest, CallerErrors) {
  AlignmentOptions o = Tabletop(10, 1);
  o.types = {SampleType::kAffordance};  // the table has no navigable floor to ask about
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = Tabletop(0, 1);
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = Tabletop(10, 1);
  o.world = DataWorld::kHouse;  // no houses given
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  // A folder with something in it is never written into.
  const fs::path busy = Fresh("busy");
  fs::create_directories(busy);
  std::ofstream(busy / "keep.txt") << "earlier output";
  const Result<DatasetSummary> r = GenerateAlignment(Tabletop(8, 1), busy);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(Bytes(busy / "keep.txt"), "earlier output");
  fs::remove_all(busy);
}

TEST(DatagenTest, CommandLine) {
  const fs::path out = Fresh("cli");
  const fs::path log = Fresh("cli.log");
  EXPECT_EQ(test::RunCli("datagen alignment --world tabletop --n 16 --seed 2 --width 320 --height "
                         "240 --threads 1 --out " +
                             out.string(),
                         log),
            0)
      << Bytes(log);
  EXPECT_NE(Bytes(log).find("wrote 16 samples"), std::string::npos) << Bytes(log);
  EXPECT_EQ(test::RunCli("datagen check " + out.string(), log), 0) << Bytes(log);
  EXPECT_NE(Bytes(log).find("0 wrong"), std::string::npos) << Bytes(log);
  EXPECT_EQ(
      test::RunCli("datagen alignment --n 16 --shard 3/2 --out " + Fresh("cli2").string(), log), 2);
  EXPECT_NE(Bytes(log).find("shard '3/2'"), std::string::npos) << Bytes(log);
  EXPECT_EQ(
      test::RunCli("datagen alignment --world kitchen --n 16 --out " + Fresh("cli3").string(), log),
      2);
  EXPECT_NE(Bytes(log).find("unknown world"), std::string::npos) << Bytes(log);
  fs::remove_all(out);
  fs::remove(log);
}

}  // namespace
}  // namespace spatialcot::datagen
