// The knowledge-base files: the bundled WorldBase and PlanBase, inheritance and overrides, the
// DomainBase's identification of blobs, malformed files refused with file, line and key, and
// the learned classes written atomically and read back.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "plan/domain.hpp"
#include "plan/knowledge.hpp"
#include "plan_fixtures.hpp"
#include "stereo/file_io.hpp"
#include "temp_folder.hpp"

namespace fs = std::filesystem;
using plan::testing::BundledKb;
using plan::testing::LoadBundled;
using plan::testing::TableBlobs;
using stereo::testing::Contains;
using stereo::testing::TempFolder;

namespace {

// A copy of the bundled knowledge base in TMP with FILE's text replaced: line numbers of a
// malformed file are then known to the test.
fs::path KbWith(const TempFolder& tmp, const std::string& file, const std::string& text) {
  const fs::path kb = tmp / "kb";
  fs::create_directories(kb);
  for (const char* name : {"world.yaml", "plan.yaml", "domain.yaml"}) {
    fs::copy_file(BundledKb() / name, kb / name, fs::copy_options::overwrite_existing);
  }
  std::ofstream(kb / file) << text;
  return kb;
}

// The bundled world.yaml with LINE (1-based) replaced by TEXT.
std::string WorldWithLine(int line, const std::string& text, int* found_line = nullptr,
                          const std::string& at = "") {
  std::ifstream in(BundledKb() / "world.yaml");
  std::string out, l;
  for (int n = 1; std::getline(in, l); ++n) {
    if (found_line && *found_line == 0 && !at.empty() && l.find(at) != std::string::npos) {
      *found_line = n;
      out += text + "\n";
      continue;
    }
    out += (n == line ? text : l) + "\n";
  }
  return out;
}

TEST(KnowledgeBase, BundledWorldHasTheFourTiersAndNoMug) {
  // my-cup -> cup -> cylindrical -> object, one class per tier; mug is left unknown on purpose.
  const plan::KnowledgeBase kb = LoadBundled();
  const auto chain = kb.world.Chain("my-cup");
  ASSERT_EQ(chain.size(), 4u);
  EXPECT_EQ(chain[0]->tier, plan::Tier::kSpecific);
  EXPECT_EQ(chain[1]->name, "cup");
  EXPECT_EQ(chain[1]->tier, plan::Tier::kCommon);
  EXPECT_EQ(chain[2]->name, "cylindrical");
  EXPECT_EQ(chain[2]->tier, plan::Tier::kShape);
  EXPECT_EQ(chain[3]->name, kb.world.Root());
  EXPECT_EQ(chain[3]->tier, plan::Tier::kGeneric);
  for (const char* common :
       {"cup", "can", "book", "straw", "plate", "spoon", "bottle", "box", "appliance"}) {
    ASSERT_TRUE(kb.world.Has(common)) << common;
    EXPECT_EQ(kb.world.Find(common)->tier, plan::Tier::kCommon) << common;
  }
  EXPECT_FALSE(kb.world.Has("mug"));
  for (const char* action : {"pick", "place", "put", "put-in", "move", "pour", "give", "approach",
                             "grasp", "release", "transport"}) {
    EXPECT_NE(kb.plans.Find(action), nullptr) << action;
  }
}

TEST(KnowledgeBase, AttributesInheritDownAndOverrideAtEachTier) {
  // my-cup gives its own dimensions and weight; grasp points and constraints come from cup;
  // a can gives its own constraints and keeps cylindrical's grasp.
  const plan::KnowledgeBase kb = LoadBundled();
  const plan::ObjectClass* from = nullptr;
  const auto* dims = kb.world.Lookup("my-cup", &plan::ObjectClass::dimensions, &from);
  ASSERT_NE(dims, nullptr);
  EXPECT_EQ(from->name, "my-cup");
  EXPECT_NEAR(dims->value->x(), 0.09, 1e-12);
  const auto* grasp = kb.world.Lookup("my-cup", &plan::ObjectClass::grasp_points, &from);
  ASSERT_NE(grasp, nullptr);
  EXPECT_EQ(from->name, "cup");
  EXPECT_EQ(grasp->value->front().name, "handle");
  const auto* constraints = kb.world.Lookup("my-cup", &plan::ObjectClass::constraints, &from);
  ASSERT_NE(constraints, nullptr);
  EXPECT_EQ(from->name, "cup");
  EXPECT_EQ(*constraints->value, (std::vector<std::string>{"upright", "slow"}));
  // The shape class's grasp (body) is overridden by cup's handle, but reaches can and book.
  kb.world.Lookup("can", &plan::ObjectClass::grasp_points, &from);
  EXPECT_EQ(from->name, "cylindrical");
  // Origins name the file and line the value was read from.
  EXPECT_TRUE(Contains(dims->origin.Text(), "world.yaml:"));
  EXPECT_GT(dims->origin.line, 0);
}

TEST(KnowledgeBase, MalformedWorldFileRefusedWithFileLineAndKey) {
  // A constraint nobody defined, on cup's constraints line: the message names that line.
  TempFolder tmp;
  int line = 0;
  const std::string text =
      WorldWithLine(0, "    constraints: [upright, uprite]", &line, "constraints: [upright, slow]");
  ASSERT_GT(line, 0);
  const fs::path kb = KbWith(tmp, "world.yaml", text);
  const auto loaded = plan::LoadKnowledgeBase(kb);
  ASSERT_FALSE(loaded.has_value());
  EXPECT_TRUE(Contains(loaded.error().message, "world.yaml:" + std::to_string(line) + ":"));
  EXPECT_TRUE(Contains(loaded.error().message, "classes.cup.constraints"));
  EXPECT_TRUE(Contains(loaded.error().message, "uprite"));
}

TEST(KnowledgeBase, YamlSyntaxErrorAndMisspeltKeyRefusedWithTheirLine) {
  TempFolder tmp;
  int line = 0;
  const fs::path kb =
      KbWith(tmp, "world.yaml", WorldWithLine(0, "    weight: [0.25", &line, "weight: 0.25"));
  const auto syntax = plan::LoadKnowledgeBase(kb);
  ASSERT_FALSE(syntax.has_value());
  EXPECT_TRUE(Contains(syntax.error().message, "world.yaml:"));
  EXPECT_TRUE(Contains(syntax.error().message, "YAML"));

  line = 0;
  KbWith(tmp, "world.yaml", WorldWithLine(0, "    wieght: 0.25", &line, "weight: 0.25"));
  const auto misspelt = plan::LoadKnowledgeBase(kb);
  ASSERT_FALSE(misspelt.has_value());
  EXPECT_TRUE(Contains(misspelt.error().message, "world.yaml:" + std::to_string(line) + ":"));
  EXPECT_TRUE(Contains(misspelt.error().message, "classes.cup.wieght: unknown key"));
}

TEST(KnowledgeBase, BrokenHierarchyAndUnknownSubactionRefused) {
  TempFolder tmp;
  // A specific object as a parent of a shape class: tiers never go up the hierarchy.
  fs::path kb = KbWith(tmp, "world.yaml",
                       *stereo::ReadTextFile(BundledKb() / "world.yaml") +
                           "  wobbly:\n    tier: shape\n    parent: my-cup\n");
  auto loaded = plan::LoadKnowledgeBase(kb);
  ASSERT_FALSE(loaded.has_value());
  EXPECT_TRUE(Contains(loaded.error().message, "class 'wobbly'"));
  EXPECT_TRUE(Contains(loaded.error().message, "cannot derive from the specific class"));

  // plan.yaml: pick's subaction names an action that does not exist.
  std::string plan_text = *stereo::ReadTextFile(BundledKb() / "plan.yaml");
  const auto at = plan_text.find("{ action: approach, thing: thing }");
  ASSERT_NE(at, std::string::npos);
  plan_text.replace(at, 34, "{ action: aproach, thing: thing }");
  const int line =
      1 + static_cast<int>(std::count(plan_text.begin(), plan_text.begin() + at, '\n'));
  kb = KbWith(tmp, "world.yaml", *stereo::ReadTextFile(BundledKb() / "world.yaml"));
  kb = KbWith(tmp, "plan.yaml", plan_text);
  loaded = plan::LoadKnowledgeBase(kb);
  ASSERT_FALSE(loaded.has_value());
  EXPECT_TRUE(Contains(loaded.error().message, "plan.yaml:" + std::to_string(line) + ":"));
  EXPECT_TRUE(Contains(loaded.error().message, "no action named 'aproach'"));
}

TEST(DomainBase, UnidentifiedBlobsStayAtTheMostGeneralLevelTheirShapeAllows) {
  // The thin book-sized blob is flat; the others are generic objects: no recognition.
  const plan::KnowledgeBase kb = LoadBundled();
  const auto domain = plan::DomainBase::FromBlobs(TableBlobs(), kb.world);
  ASSERT_EQ(domain.Objects().size(), 5u);
  EXPECT_EQ(domain.Objects()[0].class_name, "flat");
  for (int i = 1; i < 5; ++i) EXPECT_EQ(domain.Objects()[i].class_name, "object") << i;
  EXPECT_TRUE(domain.Named("cup", kb.world).empty());
  // "object" names nothing: every blob derives from it.
  EXPECT_TRUE(domain.Named("object", kb.world).empty());
}

TEST(DomainBase, MyCupReplacesTheBlobKeepingTheVisionPose) {
  // Pose from vision, dimensions from the WorldBase; the name finds it; a second blob named
  // my-cup takes the identity from the first (there is one my-cup).
  const plan::KnowledgeBase kb = LoadBundled();
  auto domain = plan::DomainBase::FromBlobs(TableBlobs(), kb.world);
  const std::string note = domain.Identify("blob:2", "my-cup", kb.world, "blob:2 is my-cup");
  EXPECT_TRUE(Contains(note, "replaced by my-cup"));
  const plan::DomainObject* o = domain.Find("my-cup", kb.world);
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->id, "blob:2");
  EXPECT_EQ(o->Name(kb.world), "my-cup");
  EXPECT_TRUE(o->centre.isApprox(TableBlobs()[2].centroid));
  EXPECT_DOUBLE_EQ(o->yaw, 0.5);
  std::string why;
  const Eigen::Vector3d dims = domain.Dimensions(*o, kb.world, &why);
  EXPECT_TRUE(dims.isApprox(Eigen::Vector3d(0.09, 0.085, 0.11)));
  EXPECT_TRUE(Contains(why, "my-cup"));
  EXPECT_EQ(domain.Named("cup", kb.world).size(), 1u);  // my-cup is a cup

  domain.Identify("blob:1", "my-cup", kb.world, "blob:1 is my-cup");
  EXPECT_EQ(domain.Find("my-cup", kb.world)->id, "blob:1");
  EXPECT_EQ(domain.Find("blob:2", kb.world)->class_name, "object");
}

TEST(Learned, TaughtClassesAreWrittenAtomicallyAndReadBack) {
  // learned.yaml round-trips through the world reader; a write leaves no temporary file, and
  // a write that cannot happen leaves the old file as it was.
  TempFolder tmp;
  plan::KnowledgeBase kb = LoadBundled();
  plan::ObjectClass mug;
  mug.name = "mug";
  mug.parent = "cup";
  mug.tier = plan::Tier::kCommon;
  mug.learned = true;
  mug.grasp_points = {std::vector<plan::GraspPoint>{
                          {"handle", {Eigen::Vector3d::Zero(), {-0.04, 0, 0.01}}, 0.015, false}},
                      {}};
  kb.world.Put(mug);
  const fs::path file = tmp / "learned.yaml";
  ASSERT_TRUE(plan::SaveLearned(kb.world, file).has_value());
  EXPECT_EQ(tmp.Listing(), "learned.yaml");
  const auto back = plan::LoadKnowledgeBase(BundledKb(), file);
  ASSERT_TRUE(back.has_value()) << back.error().message;
  const plan::ObjectClass* read = back->world.Find("mug");
  ASSERT_NE(read, nullptr);
  EXPECT_TRUE(read->learned);
  EXPECT_EQ(read->parent, "cup");
  ASSERT_TRUE(read->grasp_points);
  EXPECT_TRUE(
      read->grasp_points.value->front().at.offset.isApprox(Eigen::Vector3d(-0.04, 0, 0.01)));
  EXPECT_DOUBLE_EQ(*read->grasp_points.value->front().width, 0.015);
  EXPECT_TRUE(Contains(read->origin.Text(), "learned.yaml:"));

  const std::string before = *stereo::ReadTextFile(file);
  fs::create_directories(tmp / "blocked");
  const auto refused = plan::SaveLearned(kb.world, tmp / "blocked");  // a folder: rename fails
  EXPECT_FALSE(refused.has_value());
  EXPECT_EQ(*stereo::ReadTextFile(file), before);
  EXPECT_EQ(tmp.Listing(), "blocked learned.yaml");
}

}  // namespace
