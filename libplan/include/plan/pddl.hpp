// Export of a plan as PDDL, so that an external planner and plan validator (Fast Downward, VAL)
// can check it: the PlanBase as a STRIPS domain, the facts before a command as the problem's
// initial state and the facts it added as its goal, and the plan as the sequence of ground
// actions the decomposition ran.
//
// A composite template is split in two actions, NAME-start (its preconditions, checked before
// its subactions run) and NAME-end (its effects, applied after them): the planner's own
// semantics, flattened. A leaf template is one action. Objects are the domain's ids and the
// locations said, renamed to PDDL names (blob:2 -> blob-2, location:... -> loc-N).
#pragma once

#include <set>
#include <string>
#include <vector>

#include "plan/knowledge.hpp"

namespace plan {

// One action of a plan as the decomposition ran it: a template (or NAME-start / NAME-end) and
// its slot values in the template's slot order.
struct GroundAction {
  std::string action;
  std::vector<std::string> args;  // object ids or location:x,y,z words
};

struct PddlExport {
  std::string domain;   // (define (domain hmi) ...)
  std::string problem;  // (define (problem ...) ...)
  std::string plan;     // one "(action arg ...)" per line, as VAL reads a plan
};

// DOMAIN: every template of PLANS; PROBLEM: INIT and GOAL facts ("holding(blob:2)"); PLAN: ACTIONS.
PddlExport ExportPddl(const PlanBase& plans, const std::set<std::string>& init,
                      const std::set<std::string>& goal, const std::vector<GroundAction>& actions);

}  // namespace plan
