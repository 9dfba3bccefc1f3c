// Reading and checking the knowledge-base files (yaml-cpp), and writing the learned classes back.
// A bad value deep in a file is thrown as BadKnowledge by the helpers, with the node's line, and
// turned into one Error naming file, line and key at the top.
#include "plan/knowledge.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "stereo/file_io.hpp"

namespace plan {
namespace fs = std::filesystem;
namespace {

struct BadKnowledge {
  int line = 0;  // 1-based, 0: unknown
  std::string what;
};

int LineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;  // yaml-cpp counts from 0, editors from 1
}

[[noreturn]] void Fail(const YAML::Node& at, std::string what) {
  throw BadKnowledge{LineOf(at), std::move(what)};
}

bool Present(const YAML::Node& node) { return node.IsDefined() && !node.IsNull(); }

// Every key of MAP must be one of ALLOWED: a misspelt key is refused, never ignored.
void OnlyKeys(const YAML::Node& map, const std::string& path,
              std::initializer_list<const char*> allowed) {
  if (!map.IsMap()) Fail(map, path + " must be a map");
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      Fail(it->first, path + "." + key + ": unknown key");
    }
  }
}

std::string Text(const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar() || node.Scalar().empty()) Fail(node, path + " must be a word or text");
  return node.Scalar();
}

double Number(const YAML::Node& node, const std::string& path) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    Fail(node, path + " must be a finite number");
  }
  return value;
}

double NonNegative(const YAML::Node& node, const std::string& path) {
  const double value = Number(node, path);
  if (value < 0.0) Fail(node, path + " must not be negative");
  return value;
}

bool Bool(const YAML::Node& node, const std::string& path) {
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
    Fail(node, path + " must be true or false");
  }
  return value;
}

Eigen::Vector3d Vector3(const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() != 3) Fail(node, path + " must be 3 numbers [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = Number(node[i], path + "[" + std::to_string(i) + "]");
  return v;
}

std::vector<std::string> Words(const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence()) Fail(node, path + " must be a list [a, b]");
  std::vector<std::string> words;
  for (std::size_t i = 0; i < node.size(); ++i) {
    words.push_back(Text(node[i], path + "[" + std::to_string(i) + "]"));
  }
  return words;
}

ObjectPoint Point(const YAML::Node& node, const std::string& path) {
  ObjectPoint p;
  if (Present(node["extent"])) p.extent = Vector3(node["extent"], path + ".extent");
  if (Present(node["offset"])) p.offset = Vector3(node["offset"], path + ".offset");
  return p;
}

void CheckConstraints(const std::vector<std::string>& names, const YAML::Node& at,
                      const std::string& path, const PlanBase* plans) {
  if (!plans) return;
  for (const std::string& name : names) {
    if (!plans->constraints.count(name)) Fail(at, path + ": unknown constraint '" + name + "'");
  }
}

const std::set<std::string> kPrimitives = {"move-to", "open-gripper", "close-gripper", "transport"};

Tier ParseTier(const YAML::Node& node, const std::string& path) {
  const std::string t = Text(node, path);
  if (t == "generic") return Tier::kGeneric;
  if (t == "shape") return Tier::kShape;
  if (t == "common") return Tier::kCommon;
  if (t == "specific") return Tier::kSpecific;
  Fail(node, path + " must be generic, shape, common or specific (found '" + t + "')");
}

ObjectClass ParseClass(const std::string& name, const YAML::Node& node, const std::string& source,
                       const PlanBase* plans) {
  const std::string path = "classes." + name;
  OnlyKeys(node, path,
           {"parent", "tier", "shape", "dimensions", "weight", "approach", "grasp_points",
            "constraints", "plan_fragments"});
  ObjectClass c;
  c.name = name;
  c.origin = {source, LineOf(node)};
  auto origin = [&](const YAML::Node& n) { return Origin{source, LineOf(n)}; };
  if (!Present(node["tier"])) Fail(node, path + ".tier is missing");
  c.tier = ParseTier(node["tier"], path + ".tier");
  if (Present(node["parent"])) c.parent = Text(node["parent"], path + ".parent");
  if (const YAML::Node n = node["shape"]; Present(n)) {
    c.shape = {Text(n, path + ".shape"), origin(n)};
  }
  if (const YAML::Node n = node["dimensions"]; Present(n)) {
    const Eigen::Vector3d d = Vector3(n, path + ".dimensions");
    if ((d.array() <= 0.0).any()) Fail(n, path + ".dimensions must be positive");
    c.dimensions = {d, origin(n)};
  }
  if (const YAML::Node n = node["weight"]; Present(n)) {
    c.weight = {NonNegative(n, path + ".weight"), origin(n)};
  }
  if (const YAML::Node n = node["approach"]; Present(n)) {
    OnlyKeys(n, path + ".approach", {"extent", "offset"});
    c.approach = {Point(n, path + ".approach"), origin(n)};
  }
  if (const YAML::Node n = node["grasp_points"]; Present(n)) {
    if (!n.IsSequence() || n.size() == 0) Fail(n, path + ".grasp_points must be a non-empty list");
    std::vector<GraspPoint> points;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string at = path + ".grasp_points[" + std::to_string(i) + "]";
      OnlyKeys(n[i], at, {"name", "extent", "offset", "width"});
      GraspPoint g;
      g.name = Present(n[i]["name"]) ? Text(n[i]["name"], at + ".name") : "grasp";
      g.at = Point(n[i], at);
      if (const YAML::Node w = n[i]["width"]; Present(w)) {
        if (w.IsScalar() && w.Scalar() == "measured") {
          g.measured = true;
        } else {
          g.width = NonNegative(w, at + ".width");
        }
      }
      points.push_back(g);
    }
    c.grasp_points = {points, origin(n)};
  }
  if (const YAML::Node n = node["constraints"]; Present(n)) {
    const auto names = Words(n, path + ".constraints");
    CheckConstraints(names, n, path + ".constraints", plans);
    c.constraints = {names, origin(n)};
  }
  if (const YAML::Node n = node["plan_fragments"]; Present(n)) {
    if (!n.IsMap()) Fail(n, path + ".plan_fragments must be a map: subaction -> steps");
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string slot = it->first.as<std::string>();
      const std::string at = path + ".plan_fragments." + slot;
      const YAML::Node steps = it->second;
      if (plans && !plans->Find(slot)) Fail(it->first, at + ": no action named '" + slot + "'");
      if (!steps.IsSequence() || steps.size() == 0) Fail(steps, at + " must be a list of steps");
      std::vector<FragmentStep> fragment;
      for (std::size_t i = 0; i < steps.size(); ++i) {
        const std::string step_at = at + "[" + std::to_string(i) + "]";
        OnlyKeys(steps[i], step_at, {"primitive", "extent", "offset", "width"});
        FragmentStep s;
        if (!Present(steps[i]["primitive"])) Fail(steps[i], step_at + ".primitive is missing");
        s.primitive = Text(steps[i]["primitive"], step_at + ".primitive");
        if (!kPrimitives.count(s.primitive)) {
          Fail(steps[i]["primitive"],
               step_at + ".primitive: unknown primitive '" + s.primitive + "'");
        }
        if (Present(steps[i]["extent"]) || Present(steps[i]["offset"])) {
          s.at = Point(steps[i], step_at);
        }
        if (Present(steps[i]["width"]))
          s.width = NonNegative(steps[i]["width"], step_at + ".width");
        s.origin = origin(steps[i]);
        fragment.push_back(s);
      }
      c.plan_fragments[slot] = {fragment, origin(steps)};
    }
  }
  return c;
}

void CheckFormat(const YAML::Node& root, const char* format) {
  if (!root.IsMap()) Fail(root, std::string("the file must be a map with format: ") + format);
  if (!Present(root["format"]) || !root["format"].IsScalar() || root["format"].Scalar() != format) {
    Fail(root, std::string("key 'format' must be ") + format);
  }
}

// Parses TEXT as YAML and runs BODY on the root; every failure becomes "SOURCE:LINE: what".
template <typename Body>
Expected<void> WithYaml(const std::string& text, const std::string& source, Body body) {
  try {
    const YAML::Node root = YAML::Load(text);
    body(root);
  } catch (const BadKnowledge& bad) {
    const std::string where = bad.line > 0 ? ":" + std::to_string(bad.line) : "";
    return stereo::Unexpected(source + where + ": " + bad.what);
  } catch (const YAML::Exception& e) {
    const std::string where = e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1);
    return stereo::Unexpected(source + where + ": YAML: " + e.msg);
  }
  return {};
}

}  // namespace

const char* TierName(Tier tier) {
  switch (tier) {
    case Tier::kGeneric:
      return "generic";
    case Tier::kShape:
      return "shape";
    case Tier::kCommon:
      return "common";
    case Tier::kSpecific:
      return "specific";
  }
  return "?";
}

void WorldBase::Put(ObjectClass object_class) {
  std::string name = object_class.name;
  classes_[name] = std::move(object_class);
}

const ObjectClass* WorldBase::Find(const std::string& name) const {
  const auto it = classes_.find(name);
  return it == classes_.end() ? nullptr : &it->second;
}

std::vector<const ObjectClass*> WorldBase::Chain(const std::string& name) const {
  std::vector<const ObjectClass*> chain;
  for (const ObjectClass* c = Find(name); c && chain.size() <= classes_.size();
       c = c->parent.empty() ? nullptr : Find(c->parent)) {
    chain.push_back(c);
  }
  return chain;
}

Expected<void> WorldBase::Validate() {
  root_.clear();
  for (const auto& [name, c] : classes_) {
    const std::string at = c.origin.Text() + ": class '" + name + "'";
    if (c.tier == Tier::kGeneric) {
      if (!c.parent.empty()) return stereo::Unexpected(at + ": a generic class has no parent");
      if (!root_.empty()) {
        return stereo::Unexpected(at + ": a second generic class (the first is '" + root_ + "')");
      }
      root_ = name;
      continue;
    }
    if (c.parent.empty()) return stereo::Unexpected(at + ": key 'parent' is missing");
    const ObjectClass* parent = Find(c.parent);
    if (!parent) return stereo::Unexpected(at + ": parent '" + c.parent + "' is not a class");
    if (parent->tier > c.tier || parent->tier == Tier::kSpecific ||
        (parent->tier == c.tier && c.tier != Tier::kCommon)) {
      return stereo::Unexpected(at + ": a " + TierName(c.tier) + " class cannot derive from the " +
                                TierName(parent->tier) + " class '" + c.parent + "'");
    }
    if (Chain(name).size() > classes_.size()) {
      return stereo::Unexpected(at + ": its parents form a cycle");
    }
  }
  if (root_.empty()) return stereo::Unexpected("the world has no generic class");
  return {};
}

const ActionTemplate* PlanBase::Find(const std::string& name) const {
  const auto it = actions.find(name);
  return it == actions.end() ? nullptr : &it->second;
}

const ActionTemplate* PlanBase::ForWord(const std::string& word) const {
  if (const ActionTemplate* a = Find(word)) return a;
  for (const auto& [name, a] : actions) {
    if (std::find(a.words.begin(), a.words.end(), word) != a.words.end()) return &a;
  }
  return nullptr;
}

bool PlanBase::Contradict(const std::string& a, const std::string& b) const {
  for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
    const auto it = constraints.find(x);
    if (it != constraints.end() &&
        std::find(it->second.contradicts.begin(), it->second.contradicts.end(), y) !=
            it->second.contradicts.end()) {
      return true;
    }
  }
  return false;
}

Expected<void> ParseWorldYaml(const std::string& text, const std::string& source, WorldBase& world,
                              const PlanBase* plans, bool learned) {
  return WithYaml(text, source, [&](const YAML::Node& root) {
    CheckFormat(root, "plan-world/1");
    OnlyKeys(root, "(top)", {"format", "classes"});
    const YAML::Node classes = root["classes"];
    if (!Present(classes) || !classes.IsMap()) Fail(root, "key 'classes' (a map) is missing");
    for (auto it = classes.begin(); it != classes.end(); ++it) {
      ObjectClass c = ParseClass(it->first.as<std::string>(), it->second, source, plans);
      c.learned = learned;
      world.Put(std::move(c));
    }
  });
}

Expected<PlanBase> ParsePlanYaml(const std::string& text, const std::string& source) {
  PlanBase plans;
  const auto parsed = WithYaml(text, source, [&](const YAML::Node& root) {
    CheckFormat(root, "plan-actions/1");
    OnlyKeys(root, "(top)", {"format", "constraints", "actions"});
    const YAML::Node constraints = root["constraints"];
    if (!Present(constraints) || !constraints.IsMap()) {
      Fail(root, "key 'constraints' (a map) is missing");
    }
    for (auto it = constraints.begin(); it != constraints.end(); ++it) {
      ConstraintInfo info;
      info.name = it->first.as<std::string>();
      const std::string path = "constraints." + info.name;
      OnlyKeys(it->second, path, {"meaning", "contradicts"});
      if (Present(it->second["meaning"])) info.meaning = Text(it->second["meaning"], path);
      if (Present(it->second["contradicts"])) {
        info.contradicts = Words(it->second["contradicts"], path + ".contradicts");
      }
      info.origin = {source, LineOf(it->second)};
      plans.constraints[info.name] = info;
    }
    for (const auto& [name, info] : plans.constraints) {
      for (const std::string& other : info.contradicts) {
        if (!plans.constraints.count(other)) {
          throw BadKnowledge{
              info.origin.line,
              "constraints." + name + ".contradicts: unknown constraint '" + other + "'"};
        }
      }
    }
    const YAML::Node actions = root["actions"];
    if (!Present(actions) || !actions.IsMap()) Fail(root, "key 'actions' (a map) is missing");
    std::map<std::string, YAML::Node> nodes;
    for (auto it = actions.begin(); it != actions.end(); ++it) {
      ActionTemplate a;
      a.name = it->first.as<std::string>();
      const YAML::Node n = it->second;
      const std::string path = "actions." + a.name;
      OnlyKeys(n, path,
               {"words", "slots", "preconditions", "add", "delete", "constraints", "overrides",
                "object_constraints", "subactions", "primitive", "params", "defaults"});
      a.origin = {source, LineOf(n)};
      if (Present(n["words"])) a.words = Words(n["words"], path + ".words");
      if (Present(n["slots"])) {
        if (!n["slots"].IsMap()) Fail(n["slots"], path + ".slots must be a map: slot -> kind");
        for (auto s = n["slots"].begin(); s != n["slots"].end(); ++s) {
          const std::string kind = Text(s->second, path + ".slots");
          if (kind != "object" && kind != "location") {
            Fail(s->second,
                 path + ".slots." + s->first.as<std::string>() + " must be object or location");
          }
          a.slots.emplace_back(s->first.as<std::string>(),
                               kind == "object" ? SlotKind::kObject : SlotKind::kLocation);
        }
      }
      for (const auto& [key, list] : {std::pair{"preconditions", &a.preconditions},
                                      {"add", &a.add},
                                      {"delete", &a.remove},
                                      {"constraints", &a.constraints},
                                      {"overrides", &a.overrides}}) {
        if (Present(n[key])) *list = Words(n[key], path + "." + key);
      }
      // Literals: NAME or NAME(slot, ...) over this action's slots.
      for (const char* key : {"preconditions", "add", "delete"}) {
        if (!Present(n[key])) continue;
        for (const std::string& literal : Words(n[key], path + "." + key)) {
          const auto open = literal.find('(');
          if (open == std::string::npos) continue;
          if (literal.back() != ')' || open == 0) {
            Fail(n[key], path + "." + key + ": '" + literal +
                             "' is not NAME(slot, ...) (quote a literal with a comma)");
          }
          std::string args = literal.substr(open + 1, literal.size() - open - 2) + ",";
          for (std::size_t start = 0, comma; (comma = args.find(',', start)) != std::string::npos;
               start = comma + 1) {
            std::string arg = args.substr(start, comma - start);
            arg.erase(0, arg.find_first_not_of(' '));
            arg.erase(arg.find_last_not_of(' ') + 1);
            if (std::none_of(a.slots.begin(), a.slots.end(),
                             [&](const auto& s) { return s.first == arg; })) {
              Fail(n[key], path + "." + key + ": '" + literal + "' names no slot '" + arg + "'");
            }
          }
        }
      }
      for (const char* key : {"constraints", "overrides"}) {
        if (Present(n[key])) {
          CheckConstraints(Words(n[key], path), n[key], path + "." + key, &plans);
        }
      }
      if (Present(n["object_constraints"])) {
        a.object_constraints = Bool(n["object_constraints"], path + ".object_constraints");
      }
      if (Present(n["defaults"])) {
        if (!n["defaults"].IsMap()) Fail(n["defaults"], path + ".defaults must be a map");
        for (auto d = n["defaults"].begin(); d != n["defaults"].end(); ++d) {
          const std::string key = d->first.as<std::string>();
          a.defaults[key] = Number(d->second, path + ".defaults." + key);
        }
      }
      const bool composite = Present(n["subactions"]), leaf = Present(n["primitive"]);
      if (composite == leaf) Fail(n, path + " needs exactly one of 'subactions' and 'primitive'");
      if (leaf) {
        a.primitive = Text(n["primitive"], path + ".primitive");
        if (!kPrimitives.count(a.primitive)) {
          Fail(n["primitive"], path + ".primitive: unknown primitive '" + a.primitive + "'");
        }
        if (Present(n["params"])) {
          if (!n["params"].IsMap()) Fail(n["params"], path + ".params must be a map");
          for (auto p = n["params"].begin(); p != n["params"].end(); ++p) {
            a.params[p->first.as<std::string>()] =
                Text(p->second, path + ".params." + p->first.as<std::string>());
          }
        }
      }
      nodes[a.name] = n;
      plans.actions[a.name] = a;
    }
    // Subactions name templates and slots that exist: checked once every template is read.
    for (auto& [name, a] : plans.actions) {
      const YAML::Node subs = nodes[name]["subactions"];
      if (!Present(subs)) continue;
      const std::string path = "actions." + name + ".subactions";
      if (!subs.IsSequence() || subs.size() == 0) Fail(subs, path + " must be a non-empty list");
      for (std::size_t i = 0; i < subs.size(); ++i) {
        const std::string at = path + "[" + std::to_string(i) + "]";
        if (!subs[i].IsMap() || !Present(subs[i]["action"]))
          Fail(subs[i], at + ".action is missing");
        SubactionCall call;
        call.action = Text(subs[i]["action"], at + ".action");
        call.origin = {source, LineOf(subs[i])};
        const ActionTemplate* sub = plans.Find(call.action);
        if (!sub) Fail(subs[i]["action"], at + ": no action named '" + call.action + "'");
        for (auto kv = subs[i].begin(); kv != subs[i].end(); ++kv) {
          const std::string key = kv->first.as<std::string>();
          if (key == "action") continue;
          const std::string value = Text(kv->second, at + "." + key);
          const auto has = [](const ActionTemplate& t, const std::string& slot) {
            return std::any_of(t.slots.begin(), t.slots.end(),
                               [&](const auto& s) { return s.first == slot; });
          };
          if (!has(*sub, key))
            Fail(kv->first, at + "." + key + ": '" + call.action + "' has no such slot");
          if (!has(a, value))
            Fail(kv->second, at + "." + key + ": '" + name + "' has no slot '" + value + "'");
          call.args[key] = value;
        }
        a.subactions.push_back(call);
      }
    }
  });
  if (!parsed) return parsed.error();
  return plans;
}

Expected<DomainSettings> ParseDomainYaml(const std::string& text, const std::string& source) {
  DomainSettings d;
  const auto parsed = WithYaml(text, source, [&](const YAML::Node& root) {
    CheckFormat(root, "plan-domain/1");
    OnlyKeys(root, "(top)", {"format", "table_z", "user", "gripper"});
    d.origin = {source, LineOf(root)};
    if (Present(root["table_z"])) d.table_z = Number(root["table_z"], "table_z");
    if (Present(root["user"])) d.user = Vector3(root["user"], "user");
    if (const YAML::Node g = root["gripper"]; Present(g)) {
      OnlyKeys(g, "gripper", {"max_width", "grasp_force"});
      if (Present(g["max_width"])) {
        d.gripper_max_width = NonNegative(g["max_width"], "gripper.max_width");
        if (d.gripper_max_width <= 0.0) Fail(g["max_width"], "gripper.max_width must be positive");
      }
      if (Present(g["grasp_force"]))
        d.grasp_force = NonNegative(g["grasp_force"], "gripper.grasp_force");
    }
  });
  if (!parsed) return parsed.error();
  return d;
}

Expected<KnowledgeBase> LoadKnowledgeBase(const fs::path& folder, const fs::path& learned) {
  KnowledgeBase kb;
  kb.folder = folder;
  auto read = [&](const char* name) { return stereo::ReadTextFile(folder / name); };
  const auto plan_text = read("plan.yaml");
  if (!plan_text) return plan_text.error();
  auto plans = ParsePlanYaml(*plan_text, (folder / "plan.yaml").string());
  if (!plans) return plans.error();
  kb.plans = std::move(*plans);
  const auto world_text = read("world.yaml");
  if (!world_text) return world_text.error();
  if (auto w = ParseWorldYaml(*world_text, (folder / "world.yaml").string(), kb.world, &kb.plans);
      !w) {
    return w.error();
  }
  if (fs::exists(folder / "domain.yaml")) {
    const auto domain_text = read("domain.yaml");
    if (!domain_text) return domain_text.error();
    auto domain = ParseDomainYaml(*domain_text, (folder / "domain.yaml").string());
    if (!domain) return domain.error();
    kb.domain = *domain;
  }
  if (!learned.empty() && fs::exists(learned)) {
    const auto learned_text = stereo::ReadTextFile(learned);
    if (!learned_text) return learned_text.error();
    if (auto w = ParseWorldYaml(*learned_text, learned.string(), kb.world, &kb.plans, true); !w) {
      return w.error();
    }
  }
  if (auto v = kb.world.Validate(); !v) return v.error();
  return kb;
}

}  // namespace plan
