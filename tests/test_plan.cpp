// The planner on the paper's own examples: constraints of a cup kept when moved and lifted when
// poured, grasp points inherited through identification, my-cup replacing a blob, the
// appliance's plan fragment, questions instead of guesses, replanning after a failed grasp or a
// moved object, the drinking example, and the four adaptations for an unknown mug.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "plan/planner.hpp"
#include "plan_fixtures.hpp"
#include "temp_folder.hpp"

using plan::testing::HasConstraint;
using plan::testing::MakePlanner;
using plan::testing::TableBlobs;
using plan::testing::Via;
using stereo::testing::Contains;
using stereo::testing::TempFolder;

namespace {

// Object-frame point P of a blob at CENTRE turned by YAW, in the world.
Eigen::Vector3d World(const Eigen::Vector3d& centre, double yaw, const Eigen::Vector3d& p) {
  return centre + Eigen::Vector3d(std::cos(yaw) * p.x() - std::sin(yaw) * p.y(),
                                  std::sin(yaw) * p.x() + std::cos(yaw) * p.y(), p.z());
}

std::string Notes(const plan::Reply& r) {
  std::string all;
  for (const std::string& n : r.notes) all += n + " | ";
  return all;
}

// The one step of STEPS (a copy: Via returns a new vector).
plan::Step Only(const std::vector<plan::Step>& steps) {
  EXPECT_EQ(steps.size(), 1u);
  return steps.empty() ? plan::Step{} : steps.front();
}

// A plan, no question; REPLY is evaluated once.
#define ASSERT_PLAN(reply)                                                             \
  do {                                                                                 \
    const plan::Reply& plan_reply = (reply);                                           \
    ASSERT_FALSE(plan_reply.question.has_value()) << plan_reply.question.value_or(""); \
    ASSERT_FALSE(plan_reply.steps.empty());                                            \
  } while (false)

TEST(Planner, CupIsKeptUprightWhenMoved) {
  // Paper, "Constraints": cup's fixed orientation fills move's constraint slot on every
  // transport; the cup ends where it was put, standing on the table.
  plan::Planner planner = MakePlanner();
  planner.Say("blob:2 is a cup");
  const plan::Reply r = planner.Say("move blob:2 location:0.30,0.10,0.0");
  ASSERT_PLAN(r);
  EXPECT_EQ(r.task, "move");
  int transports = 0;
  for (const plan::Step& s : r.steps) {
    if (s.action != "transport") continue;
    ++transports;
    EXPECT_TRUE(HasConstraint(s, "upright")) << s.via.back();
    EXPECT_FALSE(HasConstraint(s, "tilt")) << s.via.back();
    ASSERT_TRUE(s.why.count("constraints.upright"));
    EXPECT_EQ(s.why.at("constraints.upright").from, "class");
    EXPECT_TRUE(Contains(s.why.at("constraints.upright").detail, "constraints of cup"));
  }
  EXPECT_EQ(transports, 3);  // lift, transport, lower
  const Eigen::Vector3d end = planner.Domain().Find("blob:2", planner.Knowledge().world)->centre;
  EXPECT_TRUE(end.isApprox(Eigen::Vector3d(0.30, 0.10, 0.05), 1e-9)) << end.transpose();
}

TEST(Planner, CupIsTiltedWhenPouredAndUprightOtherwise) {
  // Pouring overrides the upright constraint by design, on the pour-out step only; the cup is
  // carried upright to and from the other cup and put back where it stood.
  plan::Planner planner = MakePlanner();
  planner.Say("blob:2 is a cup");
  planner.Say("blob:1 is a cup");
  const plan::Reply r = planner.Say("pour blob:2 into blob:1");
  ASSERT_PLAN(r);
  const plan::Step pour = Only(Via(r, "pour-out"));
  EXPECT_TRUE(HasConstraint(pour, "tilt"));
  EXPECT_FALSE(HasConstraint(pour, "upright"));
  ASSERT_TRUE(pour.tilt.has_value());
  EXPECT_NEAR(*pour.tilt, 1.9, 1e-12);
  ASSERT_TRUE(pour.why.count("constraints.upright"));
  EXPECT_TRUE(Contains(pour.why.at("constraints.upright").detail, "lifted by design"));
  for (const plan::Step& s : Via(r, "transport")) EXPECT_TRUE(HasConstraint(s, "upright"));
  const Eigen::Vector3d end = planner.Domain().Find("blob:2", planner.Knowledge().world)->centre;
  EXPECT_TRUE(end.isApprox(TableBlobs()[2].centroid, 1e-9)) << end.transpose();
}

TEST(Planner, ObjectConstraintsWinOverContradictingDefaults) {
  // transport's default `fast` contradicts cup's `slow`: the object's wins; an unidentified
  // blob keeps the default.
  plan::Planner planner = MakePlanner();
  planner.Say("blob:2 is a cup");
  const plan::Reply cup = planner.Say("move blob:2 location:0.30,0.10,0.0");
  ASSERT_PLAN(cup);
  const plan::Step carry = Via(cup, "transport").at(0);
  EXPECT_TRUE(HasConstraint(carry, "slow"));
  EXPECT_FALSE(HasConstraint(carry, "fast"));
  EXPECT_TRUE(Contains(carry.why.at("constraints.fast").detail, "the object's slow wins"));
  const plan::Reply blob = planner.Say("move blob:3 location:0.30,-0.30,0.0");
  ASSERT_PLAN(blob);
  EXPECT_TRUE(HasConstraint(Via(blob, "transport").at(0), "fast"));
  EXPECT_FALSE(HasConstraint(Via(blob, "transport").at(0), "upright"));
}

TEST(Planner, BlobIdentifiedAsCupInheritsCupGraspPoints) {
  // Before: the generic grasp (centre, close on force). After "this is a cup": cup's handle at
  // the blob's measured extent, closing to the handle's width.
  const plan::Blob b = TableBlobs()[2];
  plan::Planner unknown = MakePlanner();
  const plan::Reply before = unknown.Say("pick blob:2");
  ASSERT_PLAN(before);
  EXPECT_DOUBLE_EQ(*Only(Via(before, "close-hand")).width, 0.0);

  plan::Planner planner = MakePlanner();
  planner.Say("blob:2 is a cup");
  const plan::Reply r = planner.Say("pick blob:2");
  ASSERT_PLAN(r);
  const plan::Step reach = Only(Via(r, "reach"));
  const Eigen::Vector3d handle =
      World(b.centroid, b.yaw, {b.size.x() / 2 - 0.01, 0.0, 0.2 * b.size.z() / 2});
  ASSERT_TRUE(reach.target.has_value());
  EXPECT_TRUE(reach.target->isApprox(handle, 1e-9)) << reach.target->transpose();
  EXPECT_EQ(reach.why.at("target").from, "class");
  EXPECT_TRUE(Contains(reach.why.at("target").detail, "grasp point 'handle' of cup"));
  EXPECT_TRUE(Contains(reach.why.at("target").detail, "vision: size of blob:2"));
  EXPECT_DOUBLE_EQ(*Only(Via(r, "close-hand")).width, 0.015);
}

TEST(Planner, MyCupReplacesTheBlobAndPlansWithItsOwnDimensions) {
  // The pose is vision's, the size my-cup's: the handle sits at my-cup's half-width.
  const plan::Blob b = TableBlobs()[2];
  plan::Planner planner = MakePlanner();
  planner.Say("blob:2 is my-cup");
  const plan::Reply r = planner.Say("pick my-cup");
  ASSERT_PLAN(r);
  const plan::Step reach = Only(Via(r, "reach"));
  EXPECT_EQ(reach.object, "my-cup");
  EXPECT_EQ(reach.object_id, "blob:2");
  const Eigen::Vector3d handle = World(b.centroid, b.yaw, {0.09 / 2 - 0.01, 0.0, 0.2 * 0.11 / 2});
  EXPECT_TRUE(reach.target->isApprox(handle, 1e-9)) << reach.target->transpose();
  EXPECT_TRUE(Contains(reach.why.at("target").detail, "dimensions of my-cup"));
}

TEST(Planner, AppliancePlanFragmentFillsTheApproachSubaction) {
  // Paper, "Handling exceptions": the appliance's approach path replaces pick's approach; a
  // plain box is approached through the template.
  const plan::Blob b = TableBlobs()[3];
  plan::Planner planner = MakePlanner();
  planner.Say("blob:3 is an appliance");
  const plan::Reply r = planner.Say("pick blob:3");
  ASSERT_PLAN(r);
  ASSERT_GE(r.steps.size(), 4u);
  const Eigen::Vector3d half = Eigen::Vector3d(0.22, 0.14, 0.16) / 2;
  EXPECT_TRUE(r.steps[0].target->isApprox(
      World(b.centroid, b.yaw, {0.0, half.y() + 0.12, half.z() + 0.10}), 1e-9));
  EXPECT_TRUE(r.steps[1].target->isApprox(
      World(b.centroid, b.yaw, {0.0, half.y() + 0.06, 0.5 * half.z()}), 1e-9));
  EXPECT_EQ(r.steps[2].action, "open-gripper");
  EXPECT_DOUBLE_EQ(*r.steps[2].width, 0.06);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(r.steps[i].via.back(), "approach (plan fragment of appliance)");
    EXPECT_EQ(r.steps[i].why.at(r.steps[i].target ? "target" : "width").from, "fragment");
  }
  EXPECT_TRUE(Via(r, "approach").empty());  // the template's own approach is not used
  EXPECT_FALSE(Via(r, "reach").empty());    // grasp still comes from the template

  plan::Planner boxes = MakePlanner();
  boxes.Say("blob:3 is a box");
  const plan::Reply box = boxes.Say("pick blob:3");
  ASSERT_PLAN(box);
  EXPECT_EQ(Only(Via(box, "approach")).why.at("target").from, "class");
}

TEST(Planner, UnknownNounProducesAQuestionAndTheAnswerResumesTheCommand) {
  plan::Planner planner = MakePlanner();
  const plan::Reply q = planner.Say("pick the kettle");
  ASSERT_TRUE(q.question.has_value());
  EXPECT_TRUE(Contains(*q.question, "'kettle'"));
  EXPECT_TRUE(q.steps.empty());
  const plan::Reply r = planner.Say("blob:1");
  ASSERT_PLAN(r);
  EXPECT_EQ(r.task, "pick");
  for (const plan::Step& s : r.steps) EXPECT_EQ(s.object, "blob:1");
  EXPECT_EQ(planner.Domain().Find("blob:1", planner.Knowledge().world)->label, "kettle");
}

TEST(Planner, MissingLocationAndAmbiguousObjectAreAskedFor) {
  plan::Planner planner = MakePlanner();
  const plan::Reply where = planner.Say("put blob:0 there");
  ASSERT_TRUE(where.question.has_value());
  EXPECT_TRUE(Contains(*where.question, "Where"));
  const plan::Reply put = planner.Say("location:0.60,0.10,0.0");
  ASSERT_PLAN(put);
  const Eigen::Vector3d book = planner.Domain().Find("blob:0", planner.Knowledge().world)->centre;
  EXPECT_NEAR(book.x(), 0.60, 1e-9);
  EXPECT_NEAR(book.y(), 0.10, 1e-9);

  planner.Say("blob:1 is a cup");
  planner.Say("blob:2 is a cup");
  const plan::Reply which = planner.Say("move cup location:0.30,-0.30,0.0");
  ASSERT_TRUE(which.question.has_value());
  EXPECT_TRUE(Contains(*which.question, "Which cup"));
  EXPECT_EQ(which.choices, (std::vector<std::string>{"blob:1", "blob:2"}));
  const plan::Reply moved = planner.Say("blob:2");
  ASSERT_PLAN(moved);
  EXPECT_EQ(moved.steps.front().object, "blob:2");
}

TEST(Planner, PreconditionsFollowTheStateAcrossCommands) {
  // pick leaves the object held; a second pick is refused by hand-empty; place takes the held
  // object when none is named.
  plan::Planner planner = MakePlanner();
  ASSERT_PLAN(planner.Say("pick blob:2"));
  EXPECT_TRUE(planner.Facts().count("holding(blob:2)"));
  const plan::Reply refused = planner.Say("pick blob:1");
  ASSERT_TRUE(refused.question.has_value());
  EXPECT_TRUE(Contains(*refused.question, "hand-empty does not hold"));
  const plan::Reply place = planner.Say("place location:0.30,0.10,0.0");
  ASSERT_PLAN(place);
  EXPECT_EQ(place.steps.front().object, "blob:2");
  EXPECT_TRUE(planner.Facts().count("hand-empty"));
  EXPECT_FALSE(planner.Facts().count("holding(blob:2)"));
}

TEST(Planner, FailedGraspAsksAndRetriesWithTheMostAbstractPick) {
  plan::Planner planner = MakePlanner();
  planner.Say("blob:2 is a cup");
  ASSERT_PLAN(planner.Say("move blob:2 location:0.30,0.10,0.0"));
  const plan::Reply q = planner.Say("grasp-failed");
  ASSERT_TRUE(q.question.has_value());
  EXPECT_TRUE(Contains(*q.question, "held nothing"));
  EXPECT_EQ(q.choices.front(), "retry");
  EXPECT_TRUE(planner.Facts().count("hand-empty"));  // back to the world before the plan
  const plan::Reply r = planner.Say("retry");
  ASSERT_PLAN(r);
  EXPECT_DOUBLE_EQ(*Only(Via(r, "open-hand")).width, 0.15);
  const plan::Step close = Only(Via(r, "close-hand"));
  EXPECT_DOUBLE_EQ(*close.width, 0.0);
  EXPECT_TRUE(Contains(close.why.at("width").detail, "closing on force"));

  // Or the user shows where to grasp.
  ASSERT_TRUE(planner.Say("grasp-failed").question.has_value());
  const plan::Reply shown = planner.Say("location:0.31,0.12,0.06");
  ASSERT_PLAN(shown);
  const plan::Step reach = Only(Via(shown, "reach"));
  EXPECT_TRUE(reach.target->isApprox(Eigen::Vector3d(0.31, 0.12, 0.06), 1e-9))
      << reach.target->transpose();
  EXPECT_EQ(reach.why.at("target").from, "user");
}

TEST(Planner, MovedObjectIsReplanned) {
  // The cup was moved by 5 cm in x and 10 cm in y before the arm got there: the last command
  // is planned again from where it now stands.
  plan::Planner planner = MakePlanner();
  planner.Say("blob:2 is a cup");
  const plan::Reply first = planner.Say("move blob:2 location:0.30,0.10,0.0");
  ASSERT_PLAN(first);
  const plan::Reply again = planner.Say("blob:2 moved to location:0.60,-0.10,0.0");
  ASSERT_PLAN(again);
  EXPECT_TRUE(Contains(Notes(again), "replanned"));
  const Eigen::Vector3d shift =
      *Only(Via(again, "reach")).target - *Only(Via(first, "reach")).target;
  EXPECT_TRUE(shift.isApprox(Eigen::Vector3d(0.05, 0.10, 0.0), 1e-9)) << shift.transpose();
}

TEST(Planner, DrinkingStrawPutInTheCupMovesWithTheCup) {
  // Paper, "Experiments": put this straw in this cup; move cup here.
  plan::Planner planner = MakePlanner();
  planner.Say("blob:4 is a straw");
  planner.Say("blob:2 is a cup");
  const plan::Reply in = planner.Say("put blob:4 in blob:2");
  ASSERT_PLAN(in);
  EXPECT_EQ(in.task, "put-in");
  EXPECT_TRUE(planner.Facts().count("in(blob:4,blob:2)"));
  const auto& world = planner.Knowledge().world;
  const Eigen::Vector3d straw_in = planner.Domain().Find("blob:4", world)->centre;
  EXPECT_NEAR(straw_in.x(), 0.55, 1e-9);
  EXPECT_NEAR(straw_in.y(), -0.20, 1e-9);
  const Eigen::Vector3d cup_before = planner.Domain().Find("blob:2", world)->centre;
  ASSERT_PLAN(planner.Say("move cup location:0.30,-0.30,0.0"));
  const Eigen::Vector3d cup_delta = planner.Domain().Find("blob:2", world)->centre - cup_before;
  const Eigen::Vector3d straw_delta = planner.Domain().Find("blob:4", world)->centre - straw_in;
  EXPECT_TRUE(cup_delta.isApprox(straw_delta, 1e-9));
  EXPECT_GT(cup_delta.norm(), 0.2);
}

TEST(MugAdaptation, OneUserLoadsKnowledgeForTheMug) {
  TempFolder tmp;
  std::ofstream(tmp / "mug.yaml") << "format: plan-world/1\nclasses:\n  mug:\n    tier: common\n"
                                     "    parent: cylindrical\n    grasp_points:\n"
                                     "      - { name: rim, extent: [0, 0, 1], width: 0.07 }\n";
  const auto learned = tmp / "learned.yaml";
  {
    plan::Planner planner = MakePlanner(learned);
    const plan::Reply load = planner.Say("load " + (tmp / "mug.yaml").string());
    ASSERT_FALSE(load.question.has_value()) << *load.question;
    planner.Say("blob:1 is a mug");
    const plan::Reply r = planner.Say("pick blob:1");
    ASSERT_PLAN(r);
    EXPECT_DOUBLE_EQ(*Only(Via(r, "close-hand")).width, 0.07);
    EXPECT_TRUE(Contains(Only(Via(r, "reach")).why.at("target").detail, "mug.yaml:"));
  }
  plan::Planner restarted = MakePlanner(learned);  // the loaded knowledge was kept
  ASSERT_TRUE(restarted.Knowledge().world.Has("mug"));
  restarted.Say("blob:1 is a mug");
  EXPECT_DOUBLE_EQ(*Only(Via(restarted.Say("pick blob:1"), "close-hand")).width, 0.07);
}

TEST(MugAdaptation, TwoMugIsACupGeneralisesCupsPickAndRemembersIt) {
  // blob 1 is 0.11 m long and 0.08 m wide: a 0.08 m body with a 0.03 m handle along x; its -x
  // end faces the robot base, so the handle is grasped at x = -0.04 in its frame. After a
  // restart the remembered grasp is used as it is, with no generalisation.
  TempFolder tmp;
  const auto learned = tmp / "learned.yaml";
  const plan::Blob b = TableBlobs()[1];
  const Eigen::Vector3d handle = World(b.centroid, b.yaw, {-0.04, 0.0, 0.2 * 0.05});
  {
    plan::Planner planner = MakePlanner(learned);
    planner.Say("a mug is a cup");
    planner.Say("blob:1 is a mug");
    const plan::Reply r = planner.Say("pick blob:1");
    ASSERT_PLAN(r);
    EXPECT_TRUE(Contains(Notes(r), "learned mug's grasp point"));
    const plan::Step reach = Only(Via(r, "reach"));
    EXPECT_TRUE(reach.target->isApprox(handle, 1e-9)) << reach.target->transpose();
    EXPECT_EQ(reach.why.at("target").from, "vision");
    EXPECT_TRUE(Contains(reach.why.at("target").detail, "generalising cup's pick"));
    EXPECT_DOUBLE_EQ(*Only(Via(r, "close-hand")).width, 0.015);  // cup's handle width
  }
  EXPECT_EQ(tmp.Listing(), "learned.yaml");
  plan::Planner restarted = MakePlanner(learned);
  restarted.Say("blob:1 is a mug");
  const plan::Reply r = restarted.Say("pick blob:1");
  ASSERT_PLAN(r);
  EXPECT_FALSE(Contains(Notes(r), "learned mug's grasp point"));
  const plan::Step reach = Only(Via(r, "reach"));
  EXPECT_TRUE(reach.target->isApprox(handle, 1e-9)) << reach.target->transpose();
  EXPECT_EQ(reach.why.at("target").from, "learned");
  EXPECT_TRUE(Contains(reach.why.at("target").detail, "learned.yaml:"));
}

TEST(MugAdaptation, ThreeOnlyThisIsAMugUsesVisionGeometryAndForce) {
  // mug stays unknown: the most abstract pick, gripper wide open, closing on force, at the
  // generic grasp point of the blob's box.
  const plan::Blob b = TableBlobs()[1];
  plan::Planner planner = MakePlanner();
  const plan::Reply named = planner.Say("blob:1 is a mug");
  EXPECT_TRUE(Contains(Notes(named), "not in the WorldBase"));
  const plan::Reply r = planner.Say("pick mug");
  ASSERT_PLAN(r);
  EXPECT_DOUBLE_EQ(*Only(Via(r, "open-hand")).width, 0.15);
  const plan::Step close = Only(Via(r, "close-hand"));
  EXPECT_DOUBLE_EQ(*close.width, 0.0);
  EXPECT_DOUBLE_EQ(*close.force, 5.0);
  EXPECT_TRUE(
      Only(Via(r, "reach")).target->isApprox(b.centroid + Eigen::Vector3d(0, 0, 0.02), 1e-9));
}

TEST(MugAdaptation, FourUserDrivesTheGripperToACrosshair) {
  plan::Planner planner = MakePlanner();
  const plan::Reply go = planner.Say("go location:0.41,-0.12,0.09");
  ASSERT_PLAN(go);
  const plan::Step move = Only(go.steps);
  EXPECT_EQ(move.action, "move-to");
  EXPECT_TRUE(move.target->isApprox(Eigen::Vector3d(0.41, -0.12, 0.09)));
  EXPECT_EQ(move.why.at("target").from, "user");
  const plan::Reply close = planner.Say("close");
  ASSERT_PLAN(close);
  EXPECT_EQ(close.steps.front().action, "close-gripper");
  EXPECT_DOUBLE_EQ(*close.steps.front().force, 5.0);
}

TEST(Planner, WhyTracePrintsEveryParameterSource) {
  plan::Planner planner = MakePlanner();
  planner.Say("blob:2 is a cup");
  const plan::Reply r = planner.Say("move blob:2 location:0.30,0.10,0.0");
  const std::string trace = plan::WhyTrace(r);
  std::size_t parameters = 0;
  for (const plan::Step& s : r.steps) parameters += s.why.size();
  std::size_t lines = 0;
  for (std::size_t at = trace.find("     why "); at != std::string::npos;
       at = trace.find("     why ", at + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, parameters);
  EXPECT_TRUE(Contains(trace, "why constraints.upright: class: constraints of cup"));
  // Every primitive has a why for each value it carries.
  for (const plan::Step& s : r.steps) {
    EXPECT_TRUE(!s.target || s.why.count("target")) << s.via.back();
    EXPECT_TRUE(!s.width || s.why.count("width")) << s.via.back();
    for (const std::string& c : s.constraints) EXPECT_TRUE(s.why.count("constraints." + c));
  }
}

}  // namespace

namespace {

TEST(Planner, ANewCommandIsNotTakenForTheAnswerToAQuestion) {
  // An open question about a kettle; the user changes her mind and gives a command instead.
  plan::Planner planner = MakePlanner();
  ASSERT_TRUE(planner.Say("pick the kettle").question.has_value());
  const plan::Reply r = planner.Say("move blob:3 location:0.30,-0.30,0.0");
  ASSERT_PLAN(r);
  EXPECT_EQ(r.task, "move");
  EXPECT_TRUE(planner.Domain().Find("blob:3", planner.Knowledge().world)->label.empty());
}

TEST(DomainBase, BlobsComeStraightFromLibstereoSegmentation) {
  stereo::Blob b;
  b.id = 7;
  b.centroid = {0.5, 0.1, 0.03};
  b.yaw = 0.2;
  b.size = {0.1, 0.05, 0.06};
  b.points = 99;
  const auto blobs = plan::BlobsFromSegmentation({b});
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].id, 7);
  EXPECT_TRUE(blobs[0].centroid.isApprox(b.centroid));
  EXPECT_TRUE(blobs[0].size.isApprox(b.size));
  EXPECT_DOUBLE_EQ(blobs[0].yaw, 0.2);
}

}  // namespace

namespace {

TEST(Planner, PutThatThereUnboundAsksForTheThingThenThePlace) {
  // Paper, "Experiments": put [that] [there] with neither gesture bound; an answer that does
  // not fit the question repeats it.
  plan::Planner planner = MakePlanner();
  const plan::Reply what = planner.Say("put that there");
  ASSERT_TRUE(what.question.has_value());
  EXPECT_TRUE(Contains(*what.question, "What should I put"));
  const plan::Reply again = planner.Say("location:0.30,0.10,0.0");
  ASSERT_TRUE(again.question.has_value());
  EXPECT_TRUE(Contains(*again.question, "does not answer my question. What should I put"));
  const plan::Reply where = planner.Say("blob:0");
  ASSERT_TRUE(where.question.has_value());
  EXPECT_TRUE(Contains(*where.question, "Where should I put it"));
  const plan::Reply put = planner.Say("location:0.30,0.10,0.0");
  ASSERT_PLAN(put);
  EXPECT_EQ(put.task, "put");
  EXPECT_EQ(put.steps.front().object, "blob:0");
}

}  // namespace
