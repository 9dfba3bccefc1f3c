// Internal: template instantiation and hierarchical decomposition of one command into arm
// primitives, on a copy of the domain that the planner commits when the plan stands.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "plan/planner.hpp"

namespace plan::internal {

struct GraspChoice {
  Eigen::Vector3d at = Eigen::Vector3d::Zero();        // object frame
  Eigen::Vector3d approach = Eigen::Vector3d::Zero();  // object frame
  std::optional<double> width;                         // unset: close on force
  Why at_why, approach_why, width_why;
};

// One command's decomposition. `bindings` map the top template's slots to object ids or
// "location:x,y,z" words; `bound_why` says how each object id was bound.
class Expander {
 public:
  Expander(KnowledgeBase& kb, const DomainBase& domain, const std::set<std::string>& facts,
           const std::set<std::string>& abstract_grasp,
           const std::map<std::string, Eigen::Vector3d>& user_grasp,
           std::map<std::string, Why> bound_why, std::optional<Eigen::Vector3d> hand);

  // False with failure() set where a precondition fails or a value cannot be had.
  bool Expand(const ActionTemplate& action, const std::map<std::string, std::string>& bindings,
              std::vector<std::string> via);

  std::vector<Step>& steps() { return steps_; }
  DomainBase& domain() { return domain_; }
  std::set<std::string>& facts() { return facts_; }
  const std::string& failure() const { return failure_; }
  const std::vector<std::string>& notes() const { return notes_; }
  bool learned() const { return learned_; }
  const std::optional<Eigen::Vector3d>& hand() const { return hand_; }
  const std::vector<GroundAction>& ground() const { return ground_; }

 private:
  struct Value {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    double number = 0.0;
    Why why;
  };
  bool Leaf(const ActionTemplate& action, const std::map<std::string, std::string>& b,
            const std::vector<std::string>& via);
  bool Fragment(const std::string& id, const ObjectClass& from,
                const std::vector<FragmentStep>& fragment, const std::string& slot,
                const std::vector<std::string>& via);
  std::optional<Value> Evaluate(const std::string& source, const ActionTemplate& action,
                                const std::map<std::string, std::string>& b,
                                const std::string& param);
  const GraspChoice* Grasp(const std::string& id);
  void Constraints(const ActionTemplate& action, const std::string& id, Step& step);
  void Effects(const ActionTemplate& action, const std::map<std::string, std::string>& b);
  void MoveHand(const Eigen::Vector3d& target, bool carrying, const std::string& id);
  double Default(const ActionTemplate& action, const std::string& key, double fallback, Why& why);
  DomainObject& Object(const std::string& id);

  KnowledgeBase& kb_;
  DomainBase domain_;
  std::set<std::string> facts_;
  const std::set<std::string>& abstract_grasp_;
  const std::map<std::string, Eigen::Vector3d>& user_grasp_;
  std::map<std::string, Why> bound_why_;
  std::map<std::string, GraspChoice> grasps_;
  std::map<std::string, Eigen::Vector3d> origin_;  // object centres before the command
  std::optional<Eigen::Vector3d> hand_;
  std::vector<Step> steps_;
  std::vector<GroundAction> ground_;
  std::vector<std::string> notes_;
  std::string failure_;
  bool learned_ = false;
};

// "holding(thing)" with thing bound to blob:2 -> "holding(blob:2)".
std::string Substitute(const std::string& literal, const std::map<std::string, std::string>& b);

}  // namespace plan::internal
