// The reactive planner with the user in the loop.
//
// Paper, "Reactive planner" and "Plan adaptation": a command instantiates a PlanBase template
// from the objects it names (slot values from the DomainBase object, then its WorldBase class
// chain, then the template's defaults; the object's constraints are added to the action's and
// win where they contradict, except where the action lifts them by design, as pouring tilts a
// cup kept upright) and decomposes it down to arm primitives; an object's plan fragment fills
// the subaction slot it names. Where information is missing, ambiguous or a step failed, the
// planner asks instead of guessing and resumes from the answer. Every primitive parameter says
// where it came from (the "why" trace). For an unknown "mug" it supports the paper's four
// adaptations: loaded knowledge ("load FILE"), "a mug is a cup" (cup's pick generalised, the
// handle found from the blob, the instantiated grasp remembered), vision geometry alone
// (gripper wide open, closing on force) and a Cartesian target ("go location:x,y,z").
// Taught and learned classes are written to the learned file atomically.
//
// Conventions: world frame, metres, radians; gripper widths in metres, forces in newtons.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "plan/command.hpp"
#include "plan/domain.hpp"
#include "plan/knowledge.hpp"
#include "plan/pddl.hpp"

namespace plan {

// Where one parameter's value came from.
struct Why {
  std::string from;    // user | vision | domain | class | learned | template | fragment | workspace
  std::string detail;  // names the object, class, file:line or words
};

// One arm primitive.
struct Step {
  std::string action;     // move-to | open-gripper | close-gripper | transport
  std::string object;     // the object acted on as the planner names it ("blob:2", "my-cup")
  std::string object_id;  // its DomainBase id ("blob:2"), or ""
  std::optional<Eigen::Vector3d> target;  // gripper position, world metres
  std::optional<double> width;            // gripper opening, metres
  std::optional<double> force;            // close-gripper: stop at this force, newtons
  std::optional<double> tilt;             // transport: tilt about a horizontal axis, radians
  std::vector<std::string> constraints;   // transport / move constraints
  std::vector<std::string> via;           // the templates it came from: put > pick > grasp
  std::map<std::string, Why> why;         // parameter -> where it came from
};

struct Reply {
  std::string task;                     // the template run, or identify/teach/load/...
  std::vector<Step> steps;              // empty when a question is asked
  std::optional<std::string> question;  // what the planner needs from the user
  std::vector<std::string> choices;     // answers it can take, when it offers a choice
  std::vector<std::string> notes;       // what changed in the knowledge or the domain
  // The plan as ground template actions (composites as NAME-start ... NAME-end) and the facts
  // before and after it: ExportPddl's input.
  std::vector<GroundAction> ground;
  std::set<std::string> facts_before, facts_after;
};

// REPLY's plan as PDDL: the goal is the facts it added.
PddlExport ExportPddl(const PlanBase& plans, const Reply& reply);

class Planner {
 public:
  // LEARNED: where taught and learned classes are saved (empty: not saved).
  Planner(KnowledgeBase knowledge, DomainBase domain, std::filesystem::path learned = {});

  // One line from the user: a command, an identification, teaching, feedback from the arm
  // ("grasp-failed"), or the answer to the last question.
  Reply Say(const std::string& text);

  const DomainBase& Domain() const { return domain_; }
  const KnowledgeBase& Knowledge() const { return kb_; }
  const std::set<std::string>& Facts() const { return facts_; }

 private:
  Reply Run(const Command& command, const std::map<std::string, std::string>& filled);
  Reply Act(const ActionTemplate& action, const Command& command,
            std::map<std::string, std::string> filled);
  Reply Identify(const Command& command);
  Reply Teach(const std::string& noun, const std::string& parent, const std::string& said);
  Reply Load(const std::filesystem::path& file);
  Reply Answer(const Command& answer);
  Reply GraspFailed();
  Reply Moved(const std::string& id, const Eigen::Vector3d& point, const std::string& said);
  Reply Ask(std::string question, std::vector<std::string> choices = {});
  std::optional<Reply> Resolve(const Reference& ref, const std::string& slot,
                               const Command& command,
                               const std::map<std::string, std::string>& filled, std::string& id);
  void Save(Reply& reply);

  KnowledgeBase kb_;
  DomainBase domain_;
  std::filesystem::path learned_;
  std::set<std::string> facts_;
  // The last plan, so feedback can replan it.
  std::optional<Command> last_command_;
  std::map<std::string, std::string> last_filled_;
  std::string last_grasped_;  // the object of the last plan's close-gripper step
  DomainBase before_last_;
  std::optional<Eigen::Vector3d> hand_, hand_before_last_;  // where the last plan left the gripper
  std::set<std::string> facts_before_last_;
  // Asked by the user or forced by a failure: per object id.
  std::set<std::string> abstract_grasp_;
  std::map<std::string, Eigen::Vector3d> user_grasp_;
  // The open question.
  std::optional<Command> pending_command_;
  std::map<std::string, std::string> pending_filled_;
  std::string pending_question_;
  std::vector<std::string> pending_choices_;
  std::string pending_slot_;  // slot the answer fills, or "noun:WORD", "identify:NOUN", "grasp"
};

// Prints REPLY as a person reads it: each primitive with its parameters, then where each came
// from (the "why" trace), or the question.
std::string WhyTrace(const Reply& reply);

}  // namespace plan
