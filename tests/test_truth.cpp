// truth.json (ParseTruthJson, TruthJson, ReadTruth, WriteTruth): exact round trips and every
// inconsistency refused with the file and the JSON path.
#include "scene_fixtures.hpp"

namespace stereo {
namespace {

using namespace fixtures;  // NOLINT: the suites share one set of fixtures

// ---------------------------------------------------------------------------------------------
// truth.json.

// TruthJson text parses back to the same truth, bit for bit, and the text itself is stable.
TEST(SceneTruth, JsonRoundTripsBitExactly) {
  const SceneTruth truth = MakeTruth();
  const std::string text = TruthJson(truth);
  const Expected<SceneTruth> parsed = ParseTruthJson(text, "truth.json");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message << "\n" << text;
  ExpectSameTruth(*parsed, truth);
  EXPECT_EQ(TruthJson(*parsed), text);
  EXPECT_TRUE(Contains(text, R"({"id":1,"class":"box","center":[0.52,0.08,0.03],"yaw":0.31,)"));
  EXPECT_TRUE(Contains(text, R"("point":null,"left":null,"right":null,"object":-1})"));
}

// DATASET.md's example, with the segments its pair names, parses; "{}" reads as empty lists.
TEST(SceneTruth, DatasetExampleParses) {
  const std::string text =
      R"({ "objects": [ { "id": 1, "class": "box", "center": [0.52, 0.08, 0.03],
                 "yaw": 0.31, "size": [0.20, 0.13, 0.06] } ],
  "laser":   [ { "t": 0.40, "point": [0.50, 0.05, 0.06],
                 "left": [312.4, 240.1], "right": [288.0, 240.1], "object": 1 } ],
  "segments": { "left": [ { "id": 3, "stripe": 12, "object": 1, "y_first": 120, "x": [1.5] } ],
                "right": [ { "id": 5, "stripe": 12, "object": 1, "y_first": 121, "x": [] } ] },
  "pairs":   [ { "left": 3, "right": 5 } ] })";
  const Expected<SceneTruth> parsed = ParseTruthJson(text, "truth.json");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_EQ(parsed->objects[0].class_name, "box");
  EXPECT_EQ(parsed->laser[0].object, 1);
  EXPECT_EQ(parsed->pairs[0].right, 5);
  const Expected<SceneTruth> empty = ParseTruthJson("{}", "truth.json");
  ASSERT_TRUE(empty.has_value()) << empty.error().message;
  EXPECT_TRUE(empty->objects.empty());
}

// Each inconsistency gives one line naming the file and the JSON path of the bad value.
TEST(SceneTruth, RefusesBadTruthNamingFileAndPath) {
  using Json = nlohmann::json;
  const Json good = Json::parse(TruthJson(MakeTruth()));
  struct Case {
    std::function<void(Json&)> spoil;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {[](Json& j) { j["segments"]["left"][4]["x"][2] = nullptr; },
       "segments.left[4].x[2] is not a finite number"},
      {[](Json& j) { j["segments"]["right"][0]["id"] = 3; },
       "segments.right[0].id 3 is also used by segments.left[0]"},
      {[](Json& j) { j["segments"]["left"][1]["id"] = 3; },
       "segments.left[1].id 3 is also used by segments.left[0]"},
      {[](Json& j) { j["pairs"][0]["left"] = 10; },
       "pairs[0].left names segment 10, which is not in segments.left"},
      {[](Json& j) { j["pairs"][2]["right"] = 42; },
       "pairs[2].right names segment 42, which is not in segments.right"},
      {[](Json& j) { j["objects"][1]["id"] = 1; }, "objects[1].id 1 is also used by objects[0]"},
      {[](Json& j) { j["objects"][0]["id"] = 0; }, "objects[0].id must be >= 1"},
      {[](Json& j) { j["objects"][0]["id"] = 1.5; }, "objects[0].id is not an integer"},
      {[](Json& j) { j["objects"][0]["id"] = 1e12; }, "objects[0].id is not an integer"},
      {[](Json& j) { j["objects"][1]["size"][1] = -0.01; }, "objects[1].size[1] is negative"},
      {[](Json& j) {
         j["objects"][0]["center"] = {1, 2};
       },
       "objects[0].center must be a list of 3"},
      {[](Json& j) { j["objects"][0]["center"][0] = "x"; },
       "objects[0].center[0] is not a finite number"},
      {[](Json& j) { j["objects"][0].erase("class"); }, "objects[0].class is missing"},
      {[](Json& j) { j["objects"][0]["class"] = 7; }, "objects[0].class must be a string"},
      {[](Json& j) {
         j["objects"] = {{"id", 1}};
       },
       "objects must be a list"},
      {[](Json& j) { j["objects"][0] = 5; }, "objects[0] must be an object"},
      {[](Json& j) {
         j["laser"][0]["left"] = {1, 2, 3};
       },
       "laser[0].left must be a list of 2"},
      {[](Json& j) { j["laser"][1].erase("t"); }, "laser[1].t is missing"},
      {[](Json& j) { j["laser"][0]["object"] = -2; }, "laser[0].object must be -1"},
      {[](Json& j) { j["segments"]["right"][2]["y_first"] = -1; },
       "segments.right[2].y_first is negative"},
      {[](Json& j) { j["segments"]["right"][2]["x"] = 1.0; }, "segments.right[2].x must be a list"},
      {[](Json& j) { j["segments"] = Json::array(); }, "segments must be an object"},
      {[](Json& j) { j = Json::array(); }, "the top level must be an object"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Json spoiled = good;
    cases[i].spoil(spoiled);
    SCOPED_TRACE(cases[i].expected);
    const Expected<SceneTruth> parsed = ParseTruthJson(spoiled.dump(), "scene_0007/truth.json");
    ASSERT_FALSE(parsed.has_value());
    const std::string& message = parsed.error().message;
    EXPECT_TRUE(Contains(message, "scene_0007/truth.json: " + std::string(cases[i].expected)));
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

// A number too large for a double (1e999) and a syntax error are refused, without the library's
// bracketed exception id.
TEST(SceneTruth, RefusesOverflowAndSyntaxErrors) {
  const Expected<SceneTruth> overflow = ParseTruthJson(
      R"({"objects": [{"id": 1, "class": "box", "center": [1e999, 0, 0], "yaw": 0,
          "size": [0, 0, 0]}]})",
      "truth.json");
  ASSERT_FALSE(overflow.has_value());
  EXPECT_TRUE(
      Contains(overflow.error().message, "truth.json: invalid JSON: number overflow parsing"));
  const Expected<SceneTruth> syntax = ParseTruthJson("{\"objects\": [}", "truth.json");
  ASSERT_FALSE(syntax.has_value());
  EXPECT_TRUE(
      Contains(syntax.error().message, "truth.json: JSON syntax error: parse error at line 1"));
  EXPECT_EQ(syntax.error().message.find("[json.exception"), std::string::npos);
}

// WriteTruth refuses an inconsistent truth and creates no file; ReadTruth names a missing file.
TEST(SceneTruth, WriteRefusesInvalidTruthAndReadNamesMissingFile) {
  const TempFolder temp;
  SceneTruth truth = MakeTruth();
  truth.segments_left[2].x[0] = std::numeric_limits<double>::infinity();
  const Expected<void> written = WriteTruth(temp / "truth.json", truth);
  ASSERT_FALSE(written.has_value());
  EXPECT_TRUE(
      Contains(written.error().message, "truth.json: segments.left[2].x[0] is not a finite"));
  EXPECT_EQ(temp.Listing(), "");
  const Expected<SceneTruth> read = ReadTruth(temp / "truth.json");
  ASSERT_FALSE(read.has_value());
  EXPECT_TRUE(Contains(read.error().message, "truth.json: no such file"));
}

}  // namespace
}  // namespace stereo
