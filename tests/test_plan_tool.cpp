// The plan tool end to end, as a user runs it: DATASET.md's command line and JSON, several
// --say in order, commands and answers on stdin, what is learned surviving a restart, and bad
// input refused with exit code 2, one line on stderr and no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "plan_fixtures.hpp"
#include "stereo/file_io.hpp"
#include "temp_folder.hpp"
#include "tool_run.hpp"

namespace fs = std::filesystem;
using stereo::testing::Contains;
using stereo::testing::RunTool;
using stereo::testing::TempFolder;
using stereo::testing::ToolRun;

namespace {

std::string Text(const fs::path& file) {
  auto read = stereo::ReadTextFile(file);
  return read.has_value() ? *read : std::string();
}

// Runs the plan tool with ARGS (and STDIN, when given) in SCRATCH.
ToolRun Plan(const std::string& args, const fs::path& scratch, const std::string& stdin_text = "") {
  return RunTool(PLAN_TOOL, args, scratch, stdin_text);
}

int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

fs::path Blobs(const TempFolder& tmp) {
  std::ofstream(tmp / "blobs.json") << plan::testing::TableBlobsJson();
  return tmp / "blobs.json";
}

TEST(PlanTool, PutThatThereWithTheBundledKnowledgeWritesDatasetJson) {
  // No --kb: the bundled knowledge base. "put [that] [there]" with both words bound by hand.
  TempFolder tmp;
  const std::string blobs = Blobs(tmp).string();
  const ToolRun run = Plan("--blobs '" + blobs + "' --learned '" + (tmp / "l.yaml").string() +
                               "' --say 'put blob:0 location:0.45,0.10,0.0' --json '" +
                               (tmp / "plan.json").string() + "'",
                           tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(Contains(run.out, "why target"));
  const auto j = nlohmann::json::parse(Text(tmp / "plan.json"));
  EXPECT_EQ(j["task"], "put");
  EXPECT_TRUE(j["question"].is_null());
  ASSERT_TRUE(j["steps"].is_array());
  ASSERT_FALSE(j["steps"].empty());
  bool transport = false;
  for (const auto& s : j["steps"]) {
    ASSERT_TRUE(s.contains("action") && s.contains("constraints") && s.contains("why"));
    if (s["action"] == "transport") {
      transport = true;
      EXPECT_EQ(s["object"], "blob:0");
      ASSERT_EQ(s["target"].size(), 3u);
    }
  }
  EXPECT_TRUE(transport);
  // The book ends at the location said.
  EXPECT_NEAR(j["objects"][0]["center"][0].get<double>(), 0.45, 1e-9);
}

TEST(PlanTool, SeveralSayInOrderAndTheJsonDescribesTheLast) {
  TempFolder tmp;
  const std::string blobs = Blobs(tmp).string(), json = (tmp / "plan.json").string();
  const ToolRun run = Plan("--kb '" + plan::testing::BundledKb().string() + "' --learned '" +
                               (tmp / "l.yaml").string() + "' --blobs '" + blobs +
                               "' --say 'blob:2 is a cup' --say 'move cup location:0.3,0.1,0'"
                               " --json '" +
                               json + "'",
                           tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = nlohmann::json::parse(Text(json));
  EXPECT_EQ(j["task"], "move");
  EXPECT_EQ(j["said"].size(), 2u);
  int upright = 0;
  for (const auto& s : j["steps"]) {
    if (s["action"] != "transport") continue;
    const auto& c = s["constraints"];
    upright += std::find(c.begin(), c.end(), "upright") != c.end();
    EXPECT_EQ(s["why"]["constraints.upright"]["from"], "class");
  }
  EXPECT_EQ(upright, 3);
}

TEST(PlanTool, ReadsCommandsAndAnswersFromStdin) {
  // The question is printed, the answer on the next line resumes the command.
  TempFolder tmp;
  const std::string json = (tmp / "plan.json").string();
  const ToolRun run = Plan("--blobs '" + Blobs(tmp).string() + "' --learned '" +
                               (tmp / "l.yaml").string() + "' --json '" + json + "'",
                           tmp.path(), "pick the kettle\nblob:1\n");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(Contains(run.out, "question: I do not know what a 'kettle' is"));
  const auto j = nlohmann::json::parse(Text(json));
  EXPECT_EQ(j["task"], "pick");
  EXPECT_FALSE(j["steps"].empty());
  EXPECT_EQ(j["objects"][1]["label"], "kettle");

  const ToolRun asks = Plan("--blobs '" + Blobs(tmp).string() + "' --learned '" +
                                (tmp / "l.yaml").string() + "' --json '" + json + "'",
                            tmp.path(), "pick the kettle\n");
  ASSERT_EQ(asks.code, 0) << asks.err;
  const auto q = nlohmann::json::parse(Text(json));
  EXPECT_TRUE(q["steps"].empty());
  EXPECT_TRUE(q["question"].is_string());
}

TEST(PlanTool, WhatIsTaughtSurvivesARestart) {
  // Run 1 teaches "a mug is a cup" and learns its grasp; run 2 (a new process, same --kb)
  // plans the mug from the learned file.
  TempFolder tmp;
  const fs::path kb = tmp / "kb";
  fs::create_directories(kb);
  for (const char* name : {"world.yaml", "plan.yaml", "domain.yaml"}) {
    fs::copy_file(plan::testing::BundledKb() / name, kb / name);
  }
  const std::string base = "--kb '" + kb.string() + "' --blobs '" + Blobs(tmp).string() + "'";
  ToolRun run = Plan(base + " --say 'a mug is a cup' --say 'blob:1 is a mug' --say 'pick blob:1'",
                     tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(Contains(run.out, "learned mug's grasp point"));
  EXPECT_TRUE(fs::exists(kb / "learned.yaml"));
  run = Plan(base + " --say 'blob:1 is a mug' --say 'pick blob:1' --json '" +
                 (tmp / "p.json").string() + "'",
             tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = nlohmann::json::parse(Text(tmp / "p.json"));
  bool from_learned = false;
  for (const auto& s : j["steps"]) {
    if (s["via"].back() == "reach") from_learned = s["why"]["target"]["from"] == "learned";
  }
  EXPECT_TRUE(from_learned);
  EXPECT_EQ(TempFolder::Listing(kb), "domain.yaml learned.yaml plan.yaml world.yaml");
}

TEST(PlanTool, BadInputExitsTwoWithOneLineAndNoOutput) {
  TempFolder tmp;
  const std::string blobs = Blobs(tmp).string(), json = (tmp / "out.json").string();
  std::ofstream(tmp / "broken.json") << "{\"blobs\": [ {\"id\": 1} ]}";
  const fs::path kb = tmp / "kb";
  fs::create_directories(kb);
  for (const char* name : {"world.yaml", "plan.yaml", "domain.yaml"}) {
    fs::copy_file(plan::testing::BundledKb() / name, kb / name);
  }
  std::ofstream(kb / "domain.yaml")
      << "format: plan-domain/1\ntable_z: 0.0\ngripper: { max_width: wide }\n";
  const std::string say = " --say 'put blob:0 location:0.45,0.10,0.0'";
  struct Case {
    std::string args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"--blobs '" + (tmp / "missing.json").string() + "'" + say, "missing.json"},
      {"--blobs '" + (tmp / "broken.json").string() + "'" + say, "blobs[0].centroid is missing"},
      {"--kb '" + kb.string() + "' --blobs '" + blobs + "'" + say,
       "domain.yaml:3: gripper.max_width must be a finite number"},
      {"--kb '" + (tmp / "nokb").string() + "' --blobs '" + blobs + "'" + say, "no such folder"},
      {"--blobs '" + blobs + "' --say 'put blob:0 location:0.45,zero,0'", "location wants three"},
      {"--blobs '" + blobs + "' --say 'put blob:9 location:0.45,0.1,0'", "has no blob 9"},
      {"--blobs '" + blobs + "'" + say + " --json '" + (tmp / "nofolder/out.json").string() + "'",
       "does not exist"},
      {"--say 'put blob:0 there'", "--blobs is required"},
  };
  for (const Case& c : cases) {
    const bool has_json = c.args.find("--json") != std::string::npos;
    const ToolRun run = Plan(c.args + (has_json ? "" : " --json '" + json + "'"), tmp.path());
    EXPECT_EQ(run.code, 2) << c.args << "\n" << run.err;
    EXPECT_EQ(Lines(run.err), 1) << run.err;
    EXPECT_TRUE(Contains(run.err, c.message)) << c.args;
    EXPECT_FALSE(fs::exists(json)) << c.args;
  }
  EXPECT_EQ(tmp.Listing(), "blobs.json broken.json kb");
}

}  // namespace
