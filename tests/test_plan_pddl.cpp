// PDDL export: the text parses as PDDL s-expressions, its domain has one action per leaf template
// and a start/end pair per composite one, and the exported plan, simulated with the exported
// actions from the exported initial state, meets every precondition and reaches the goal (what
// VAL checks). A plan with two steps swapped is caught.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "plan/pddl.hpp"
#include "plan/planner.hpp"
#include "plan_fixtures.hpp"

using plan::testing::MakePlanner;

namespace {

// An s-expression: an atom or a list.
struct Sexp {
  std::string atom;
  std::vector<Sexp> list;
  bool IsAtom() const { return !atom.empty(); }
};

// Parses every top-level s-expression of TEXT; false on unbalanced parentheses.
bool Parse(const std::string& text, std::vector<Sexp>& out) {
  std::vector<Sexp> stack(1);
  std::string token;
  auto flush = [&] {
    if (!token.empty()) stack.back().list.push_back(Sexp{token, {}});
    token.clear();
  };
  for (const char c : text) {
    if (c == '(') {
      flush();
      stack.emplace_back();
    } else if (c == ')') {
      flush();
      if (stack.size() < 2) return false;
      Sexp done = std::move(stack.back());
      stack.pop_back();
      stack.back().list.push_back(std::move(done));
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      flush();
    } else {
      token += c;
    }
  }
  flush();
  if (stack.size() != 1) return false;
  out = std::move(stack[0].list);
  return true;
}

const Sexp* Section(const Sexp& define, const std::string& key) {
  for (const Sexp& s : define.list) {
    if (!s.IsAtom() && !s.list.empty() && s.list[0].atom == key) return &s;
  }
  return nullptr;
}

std::string Ground(const Sexp& atom, const std::map<std::string, std::string>& binding) {
  std::string out = atom.list.at(0).atom;
  for (std::size_t i = 1; i < atom.list.size(); ++i) {
    const std::string& a = atom.list[i].atom;
    out += " " + (binding.count(a) ? binding.at(a) : a);
  }
  return out;
}

// The atoms of a condition or effect: (and X Y), X, (not X).
void Atoms(const Sexp& s, std::vector<std::pair<bool, const Sexp*>>& out, bool positive = true) {
  if (s.list.empty()) return;
  if (s.list[0].atom == "and") {
    for (std::size_t i = 1; i < s.list.size(); ++i) Atoms(s.list[i], out, positive);
  } else if (s.list[0].atom == "not") {
    Atoms(s.list.at(1), out, !positive);
  } else {
    out.emplace_back(positive, &s);
  }
}

struct Action {
  std::vector<std::string> parameters;
  const Sexp* precondition = nullptr;
  const Sexp* effect = nullptr;
};

struct Parsed {
  std::map<std::string, Action> actions;
  std::set<std::string> init, goal;
  std::vector<Sexp> plan;
  std::vector<Sexp> storage_domain, storage_problem;
};

::testing::AssertionResult ParseExport(const plan::PddlExport& e, Parsed& p) {
  if (!Parse(e.domain, p.storage_domain) || p.storage_domain.size() != 1) {
    return ::testing::AssertionFailure() << "domain does not parse:\n" << e.domain;
  }
  if (!Parse(e.problem, p.storage_problem) || p.storage_problem.size() != 1) {
    return ::testing::AssertionFailure() << "problem does not parse:\n" << e.problem;
  }
  if (!Parse(e.plan, p.plan)) return ::testing::AssertionFailure() << "plan does not parse";
  const Sexp& domain = p.storage_domain[0];
  if (domain.list.at(0).atom != "define" || domain.list.at(1).list.at(0).atom != "domain") {
    return ::testing::AssertionFailure() << "not a domain";
  }
  for (const Sexp& s : domain.list) {
    if (s.IsAtom() || s.list.empty() || s.list[0].atom != ":action") continue;
    Action a;
    for (std::size_t i = 2; i + 1 < s.list.size(); i += 2) {
      const std::string& key = s.list[i].atom;
      if (key == ":parameters") {
        for (const Sexp& v : s.list[i + 1].list) a.parameters.push_back(v.atom);
      } else if (key == ":precondition") {
        a.precondition = &s.list[i + 1];
      } else if (key == ":effect") {
        a.effect = &s.list[i + 1];
      }
    }
    p.actions[s.list.at(1).atom] = a;
  }
  const Sexp& problem = p.storage_problem[0];
  const Sexp* init = Section(problem, ":init");
  const Sexp* goal = Section(problem, ":goal");
  if (!init || !goal) return ::testing::AssertionFailure() << "problem lacks :init or :goal";
  for (std::size_t i = 1; i < init->list.size(); ++i) p.init.insert(Ground(init->list[i], {}));
  std::vector<std::pair<bool, const Sexp*>> goals;
  Atoms(goal->list.at(1), goals);
  for (const auto& [positive, atom] : goals) p.goal.insert(Ground(*atom, {}));
  return ::testing::AssertionSuccess();
}

// Runs the plan over the state: every precondition must hold; the goal must hold at the end.
::testing::AssertionResult Simulate(const Parsed& p) {
  std::set<std::string> state = p.init;
  for (std::size_t k = 0; k < p.plan.size(); ++k) {
    const Sexp& step = p.plan[k];
    const auto it = p.actions.find(step.list.at(0).atom);
    if (it == p.actions.end()) {
      return ::testing::AssertionFailure() << "step " << k << ": no action " << step.list[0].atom;
    }
    const Action& a = it->second;
    if (a.parameters.size() + 1 != step.list.size()) {
      return ::testing::AssertionFailure() << "step " << k << ": wrong number of arguments";
    }
    std::map<std::string, std::string> binding;
    for (std::size_t i = 0; i < a.parameters.size(); ++i) {
      binding[a.parameters[i]] = step.list[i + 1].atom;
    }
    std::vector<std::pair<bool, const Sexp*>> pre, eff;
    Atoms(*a.precondition, pre);
    Atoms(*a.effect, eff);
    for (const auto& [positive, atom] : pre) {
      if (state.count(Ground(*atom, binding)) != positive) {
        return ::testing::AssertionFailure()
               << "step " << k << " (" << step.list[0].atom << "): precondition "
               << Ground(*atom, binding) << " does not hold";
      }
    }
    for (const auto& [positive, atom] : eff) {
      if (!positive) state.erase(Ground(*atom, binding));
    }
    for (const auto& [positive, atom] : eff) {
      if (positive) state.insert(Ground(*atom, binding));
    }
  }
  for (const std::string& g : p.goal) {
    if (!state.count(g)) return ::testing::AssertionFailure() << "goal " << g << " not reached";
  }
  return ::testing::AssertionSuccess();
}

TEST(PddlExport, DomainHasEveryTemplateAndThePlanValidates) {
  // The drinking example: put the straw in the cup, then move the cup.
  plan::Planner planner = MakePlanner();
  planner.Say("blob:4 is a straw");
  planner.Say("blob:2 is a cup");
  for (const char* said : {"put blob:4 in blob:2", "move cup location:0.30,-0.30,0.0"}) {
    const plan::Reply r = planner.Say(said);
    ASSERT_FALSE(r.question.has_value()) << *r.question;
    const plan::PddlExport e = plan::ExportPddl(planner.Knowledge().plans, r);
    Parsed p;
    ASSERT_TRUE(ParseExport(e, p));
    for (const auto& [name, a] : planner.Knowledge().plans.actions) {
      if (a.primitive.empty()) {
        EXPECT_TRUE(p.actions.count(name + "-start") && p.actions.count(name + "-end")) << name;
      } else {
        EXPECT_TRUE(p.actions.count(name)) << name;
      }
    }
    EXPECT_FALSE(p.goal.empty()) << said;
    EXPECT_TRUE(Simulate(p)) << said << "\n" << e.problem << e.plan;
    // The plan's primitive actions are the steps' leaf templates, in order.
    std::vector<std::string> leaves, steps;
    for (const Sexp& s : p.plan) {
      const std::string& name = s.list[0].atom;
      if (!planner.Knowledge().plans.Find(name)) continue;  // NAME-start / NAME-end
      leaves.push_back(name);
    }
    for (const plan::Step& s : r.steps) steps.push_back(s.via.back());
    EXPECT_EQ(leaves, steps) << said;
  }
}

TEST(PddlExport, SwappedStepsFailValidation) {
  // The simulator is not a rubber stamp: releasing before closing the hand breaks the plan.
  plan::Planner planner = MakePlanner();
  const plan::Reply r = planner.Say("put blob:0 location:0.45,0.10,0.0");
  ASSERT_FALSE(r.question.has_value());
  plan::Reply swapped = r;
  auto& g = swapped.ground;
  const auto close =
      std::find_if(g.begin(), g.end(), [](auto& a) { return a.action == "close-hand"; });
  const auto release =
      std::find_if(g.begin(), g.end(), [](auto& a) { return a.action == "release"; });
  ASSERT_TRUE(close != g.end() && release != g.end());
  std::iter_swap(close, release);
  Parsed good, bad;
  ASSERT_TRUE(ParseExport(plan::ExportPddl(planner.Knowledge().plans, r), good));
  ASSERT_TRUE(ParseExport(plan::ExportPddl(planner.Knowledge().plans, swapped), bad));
  EXPECT_TRUE(Simulate(good));
  EXPECT_FALSE(Simulate(bad));
}

}  // namespace
