#include "plan/pddl.hpp"

#include <algorithm>
#include <cctype>
#include <map>

namespace plan {
namespace {

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(' ');
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(' ') - first + 1);
}

// "holding(thing)" -> name "holding", args {"thing"}.
std::pair<std::string, std::vector<std::string>> Split(const std::string& literal) {
  const auto open = literal.find('(');
  if (open == std::string::npos) return {literal, {}};
  std::vector<std::string> args;
  const std::string inside = literal.substr(open + 1, literal.size() - open - 2) + ",";
  int location_parts = 0;  // "location:x,y,z" holds two commas of its own
  for (std::size_t start = 0, comma; (comma = inside.find(',', start)) != std::string::npos;
       start = comma + 1) {
    const std::string part = Trim(inside.substr(start, comma - start));
    if (location_parts > 0) {
      args.back() += "," + part;
      --location_parts;
      continue;
    }
    if (part.rfind("location:", 0) == 0) location_parts = 2;
    args.push_back(part);
  }
  return {literal.substr(0, open), args};
}

// PDDL names: letters, digits, '-' and '_'; ids and locations get stable names.
class Names {
 public:
  std::string operator()(const std::string& value) {
    if (const auto it = names_.find(value); it != names_.end()) return it->second;
    std::string name;
    if (value.rfind("location:", 0) == 0) {
      name = "loc-" + std::to_string(locations_++);
    } else {
      for (const char c : value) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
    }
    names_[value] = name;
    return name;
  }
  std::vector<std::string> All() const {
    std::vector<std::string> all;
    for (const auto& [value, name] : names_) all.push_back(name);
    std::sort(all.begin(), all.end());
    return all;
  }

 private:
  std::map<std::string, std::string> names_;
  int locations_ = 0;
};

std::string Atom(const std::string& literal, const std::vector<std::string>& slots, Names* names) {
  const auto [name, args] = Split(literal);
  std::string out = "(" + name;
  for (const std::string& a : args) {
    const bool is_slot = std::find(slots.begin(), slots.end(), a) != slots.end();
    out += " " + (names ? (*names)(a) : is_slot ? "?" + a : a);
  }
  return out + ")";
}

std::string Conjunction(const std::vector<std::string>& atoms) {
  if (atoms.empty()) return "(and)";
  if (atoms.size() == 1) return atoms[0];
  std::string out = "(and";
  for (const std::string& a : atoms) out += " " + a;
  return out + ")";
}

}  // namespace

PddlExport ExportPddl(const PlanBase& plans, const std::set<std::string>& init,
                      const std::set<std::string>& goal, const std::vector<GroundAction>& actions) {
  // Predicates and their arities, from every literal of every template.
  std::map<std::string, std::size_t> predicates;
  for (const auto& [name, a] : plans.actions) {
    for (const auto* list : {&a.preconditions, &a.add, &a.remove}) {
      for (const std::string& l : *list) predicates[Split(l).first] = Split(l).second.size();
    }
  }
  PddlExport out;
  out.domain = "(define (domain hmi)\n  (:requirements :strips)\n  (:predicates";
  for (const auto& [name, arity] : predicates) {
    out.domain += " (" + name;
    for (std::size_t i = 0; i < arity; ++i) out.domain += " ?a" + std::to_string(i);
    out.domain += ")";
  }
  out.domain += ")\n";
  auto action = [&](const std::string& name, const ActionTemplate& a, bool pre, bool effects) {
    std::vector<std::string> slots;
    for (const auto& [slot, kind] : a.slots) slots.push_back(slot);
    std::string text = "  (:action " + name + "\n    :parameters (";
    for (std::size_t i = 0; i < slots.size(); ++i) text += (i ? " ?" : "?") + slots[i];
    text += ")\n";
    std::vector<std::string> conditions, changes;
    if (pre) {
      for (const std::string& l : a.preconditions) conditions.push_back(Atom(l, slots, nullptr));
    }
    if (effects) {
      for (const std::string& l : a.add) changes.push_back(Atom(l, slots, nullptr));
      for (const std::string& l : a.remove)
        changes.push_back("(not " + Atom(l, slots, nullptr) + ")");
    }
    text += "    :precondition " + Conjunction(conditions) + "\n";
    text += "    :effect " + Conjunction(changes) + ")\n";
    return text;
  };
  for (const auto& [name, a] : plans.actions) {
    if (a.primitive.empty()) {
      out.domain += action(name + "-start", a, true, false);
      out.domain += action(name + "-end", a, false, true);
    } else {
      out.domain += action(name, a, true, true);
    }
  }
  out.domain += ")\n";

  Names names;
  std::vector<std::string> init_atoms, goal_atoms;
  for (const std::string& f : init) init_atoms.push_back(Atom(f, {}, &names));
  for (const std::string& f : goal) goal_atoms.push_back(Atom(f, {}, &names));
  for (const GroundAction& g : actions) {
    std::string line = "(" + g.action;
    for (const std::string& a : g.args) line += " " + names(a);
    out.plan += line + ")\n";
  }
  out.problem = "(define (problem hmi-command)\n  (:domain hmi)\n  (:objects";
  for (const std::string& n : names.All()) out.problem += " " + n;
  out.problem += ")\n  (:init";
  for (const std::string& a : init_atoms) out.problem += " " + a;
  out.problem += ")\n  (:goal " + Conjunction(goal_atoms) + "))\n";
  return out;
}

}  // namespace plan
