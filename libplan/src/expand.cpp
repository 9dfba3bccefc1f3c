// Template instantiation and decomposition (paper, "PlanBase" and "Handling exceptions").
#include "expand.hpp"

#include <algorithm>
#include <cmath>

namespace plan::internal {
namespace {

Why ClassWhy(const ObjectClass& c, const Origin& origin, const std::string& what) {
  return {c.learned ? "learned" : "class", what + " of " + c.name + " (" + origin.Text() + ")"};
}

Why TemplateWhy(const ActionTemplate& a, const std::string& what) {
  return {"template", what + " of " + a.name + " (" + a.origin.Text() + ")"};
}

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(' ');
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(' ') - first + 1);
}

bool IsLocation(const std::string& value) { return value.rfind("location:", 0) == 0; }

GroundAction Ground(const std::string& name, const ActionTemplate& a,
                    const std::map<std::string, std::string>& b) {
  GroundAction g{name, {}};
  for (const auto& [slot, kind] : a.slots) {
    const auto it = b.find(slot);
    g.args.push_back(it == b.end() ? "nothing" : it->second);
  }
  return g;
}

std::string Fixed(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", v);
  return buffer;
}

}  // namespace

std::string Substitute(const std::string& literal, const std::map<std::string, std::string>& b) {
  const auto open = literal.find('(');
  if (open == std::string::npos || literal.back() != ')') return literal;
  std::string out = literal.substr(0, open + 1);
  const std::string args = literal.substr(open + 1, literal.size() - open - 2);
  std::size_t start = 0;
  for (bool first = true; start <= args.size(); first = false) {
    auto comma = args.find(',', start);
    if (comma == std::string::npos) comma = args.size();
    const std::string arg = Trim(args.substr(start, comma - start));
    const auto it = b.find(arg);
    out += (first ? "" : ",") + (it == b.end() ? arg : it->second);
    start = comma + 1;
  }
  return out + ")";
}

Expander::Expander(KnowledgeBase& kb, const DomainBase& domain, const std::set<std::string>& facts,
                   const std::set<std::string>& abstract_grasp,
                   const std::map<std::string, Eigen::Vector3d>& user_grasp,
                   std::map<std::string, Why> bound_why, std::optional<Eigen::Vector3d> hand)
    : kb_(kb),
      domain_(domain),
      facts_(facts),
      abstract_grasp_(abstract_grasp),
      user_grasp_(user_grasp),
      bound_why_(std::move(bound_why)),
      hand_(hand) {
  for (const DomainObject& o : domain_.Objects()) origin_[o.id] = o.centre;
}

DomainObject& Expander::Object(const std::string& id) {
  DomainObject* o = domain_.Find(id, kb_.world);
  HMI_CHECK(o != nullptr);  // bindings hold resolved ids only
  return *o;
}

bool Expander::Expand(const ActionTemplate& action, const std::map<std::string, std::string>& b,
                      std::vector<std::string> via) {
  via.push_back(action.name);
  for (const std::string& pre : action.preconditions) {
    const std::string literal = Substitute(pre, b);
    if (facts_.count(literal)) continue;
    std::string now;
    for (const std::string& f : facts_) {
      if (f.rfind("holding(", 0) == 0) now += (now.empty() ? "" : ", ") + f;
    }
    failure_ = "cannot " + action.name + ": " + literal + " does not hold" +
               (now.empty() ? "" : " (now " + now + ")");
    return false;
  }
  if (!action.primitive.empty()) {
    if (!Leaf(action, b, via)) return false;
    ground_.push_back(Ground(action.name, action, b));
  } else {
    ground_.push_back(Ground(action.name + "-start", action, b));
    for (const SubactionCall& call : action.subactions) {
      const ActionTemplate* sub = kb_.plans.Find(call.action);
      HMI_CHECK(sub != nullptr);  // ParsePlanYaml checked every subaction's name
      std::map<std::string, std::string> sb;
      for (const auto& [sub_slot, my_slot] : call.args) {
        const auto it = b.find(my_slot);
        if (it != b.end()) sb[sub_slot] = it->second;
      }
      // An object's plan fragment fills the subaction slot it names.
      bool filled = false;
      if (const auto t = sb.find("thing"); t != sb.end() && !IsLocation(t->second)) {
        for (const ObjectClass* c : kb_.world.Chain(Object(t->second).class_name)) {
          const auto f = c->plan_fragments.find(call.action);
          if (f == c->plan_fragments.end()) continue;
          if (!Fragment(t->second, *c, *f->second.value, call.action, via)) return false;
          if (sub->primitive.empty()) {
            ground_.push_back(Ground(sub->name + "-start", *sub, sb));
            ground_.push_back(Ground(sub->name + "-end", *sub, sb));
          } else {
            ground_.push_back(Ground(sub->name, *sub, sb));
          }
          Effects(*sub, sb);
          filled = true;
          break;
        }
      }
      if (!filled && !Expand(*sub, sb, via)) return false;
    }
    ground_.push_back(Ground(action.name + "-end", action, b));
  }
  Effects(action, b);
  return true;
}

bool Expander::Fragment(const std::string& id, const ObjectClass& from,
                        const std::vector<FragmentStep>& fragment, const std::string& slot,
                        const std::vector<std::string>& via) {
  DomainObject& o = Object(id);
  const Eigen::Vector3d dims = domain_.Dimensions(o, kb_.world);
  for (const FragmentStep& f : fragment) {
    Step s;
    s.action = f.primitive;
    s.object = o.Name(kb_.world);
    s.object_id = id;
    s.via = via;
    s.via.push_back(slot + " (plan fragment of " + from.name + ")");
    if (bound_why_.count(id)) s.why["object"] = bound_why_[id];
    const Why why{"fragment", "plan fragment '" + slot + "' of " + from.name + " (" +
                                  f.origin.Text() + "), in " + s.object + "'s frame"};
    if (f.at) {
      s.target = o.ToWorld(f.at->In(dims));
      s.why["target"] = why;
    }
    if (f.width) {
      s.width = *f.width;
      s.why["width"] = why;
    }
    if (s.target) MoveHand(*s.target, false, id);
    steps_.push_back(s);
  }
  return true;
}

const GraspChoice* Expander::Grasp(const std::string& id) {
  if (const auto it = grasps_.find(id); it != grasps_.end()) return &it->second;
  DomainObject& o = Object(id);
  WorldBase& world = kb_.world;
  std::string dims_why;
  const Eigen::Vector3d dims = domain_.Dimensions(o, world, &dims_why);
  GraspChoice g;
  if (const auto u = user_grasp_.find(id); u != user_grasp_.end()) {
    const double c = std::cos(o.yaw), s = std::sin(o.yaw);
    const Eigen::Vector3d d = u->second - o.centre;
    g.at = Eigen::Vector3d(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
    g.approach = g.at + Eigen::Vector3d(0, 0, 0.08);
    g.at_why = {"user", "grasp point the user showed after a failed grasp"};
    g.approach_why = {"user", "8 cm above the grasp point the user showed"};
    g.width_why = {"user", "no width known: gripper wide open, closing on force"};
    return &(grasps_[id] = g);
  }
  const bool abstract = abstract_grasp_.count(id) > 0;
  const std::string chain_start = abstract ? world.Root() : o.class_name;
  const ObjectClass* from = nullptr;
  const auto* points = world.Lookup(chain_start, &ObjectClass::grasp_points, &from);
  if (!points) {
    failure_ = "no grasp point is known for " + o.Name(world) + " (class " + o.class_name + ")";
    return nullptr;
  }
  const GraspPoint p = points->value->front();
  const ObjectClass* own = world.Find(o.class_name);
  // Paper, adaptation 2: a class told to be "cup-like" has no grasp of its own: cup's pick is
  // generalised, the handle is found from the blob's extent and the result remembered.
  const bool generalise = !abstract && own && own != from && own->tier == Tier::kCommon &&
                          from->tier == Tier::kCommon && p.name == "handle";
  bool located = false;
  if (generalise) {
    const bool along_x = o.size.x() >= o.size.y();
    const double length = std::max(o.size.x(), o.size.y());
    const double body = std::min(o.size.x(), o.size.y());
    const double handle = length - body;  // how far the handle stands out of the round body
    if (handle >= 0.01) {
      const Eigen::Vector3d axis = along_x ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      const double along = length / 2 - handle / 2;
      // The handle's end of the long axis: the one nearer the robot base (its end of the table).
      const double sign =
          o.ToWorld(axis * along).head<2>().norm() <= o.ToWorld(-axis * along).head<2>().norm()
              ? 1.0
              : -1.0;
      const double z = p.at.extent.z() * o.size.z() / 2 + p.at.offset.z();
      g.at = sign * along * axis + Eigen::Vector3d(0, 0, z);
      g.approach = sign * (length / 2 + 0.08) * axis + Eigen::Vector3d(0, 0, z);
      const std::string how = "handle found from " + o.id + "'s extent (" + Fixed(handle) +
                              " m out of a " + Fixed(body) + " m body), generalising " +
                              from->name + "'s pick (" + points->origin.Text() + ")";
      g.at_why = {"vision", how};
      g.approach_why = {"vision", "8 cm out from the " + how};
      ObjectClass learned = *own;
      const Origin origin{"learned from " + o.id + " by generalising " + from->name + "'s pick", 0};
      GraspPoint remembered{p.name, ObjectPoint{Eigen::Vector3d::Zero(), g.at}, p.width, false};
      learned.grasp_points = {std::vector<GraspPoint>{remembered}, origin};
      learned.approach = {ObjectPoint{Eigen::Vector3d::Zero(), g.approach}, origin};
      learned.learned = true;
      world.Put(learned);
      learned_ = true;
      notes_.push_back("learned " + own->name + "'s grasp point (" + p.name +
                       ") and approach: next time no generalisation is needed");
      located = true;
    } else {
      notes_.push_back("no handle stands out of " + o.id + "'s extent: " + from->name +
                       "'s handle point is used as it is");
    }
  }
  if (!located) {
    g.at = p.at.In(dims);
    g.at_why = ClassWhy(*from, points->origin, "grasp point '" + p.name + "'");
    g.at_why.detail += ", scaled by " + dims_why;
    if (abstract) g.at_why.detail = "most abstract pick: " + g.at_why.detail;
    const ObjectClass* approach_from = nullptr;
    const auto* approach = world.Lookup(chain_start, &ObjectClass::approach, &approach_from);
    if (approach) {
      g.approach = approach->value->In(dims);
      g.approach_why = ClassWhy(*approach_from, approach->origin, "approach point");
    } else {
      g.approach = g.at + Eigen::Vector3d(0, 0, 0.08);
      g.approach_why = {"template", "no approach point known: 8 cm above the grasp point"};
    }
  }
  const Why class_width = ClassWhy(*from, points->origin, "grasp width at '" + p.name + "'");
  if (p.width && !abstract) {
    g.width = *p.width;
    g.width_why = class_width;
  } else if (p.measured && !abstract) {
    g.width = std::min(dims.x(), dims.y());
    g.width_why = {
        dims_why.rfind("vision", 0) == 0 ? "vision" : "class",
        "narrower horizontal extent, from " + dims_why + " (" + class_width.detail + ")"};
  } else {
    g.width_why = {abstract ? "template" : class_width.from,
                   "no grasp width known for " + o.Name(world) +
                       ": gripper wide open, closing on force (most abstract pick)"};
  }
  return &(grasps_[id] = g);
}

double Expander::Default(const ActionTemplate& action, const std::string& key, double fallback,
                         Why& why) {
  const auto it = action.defaults.find(key);
  if (it == action.defaults.end()) {
    why = {"template", key + " " + Fixed(fallback) + " (built-in)"};
    return fallback;
  }
  why = TemplateWhy(action, key + " " + Fixed(it->second));
  return it->second;
}

std::optional<Expander::Value> Expander::Evaluate(const std::string& source,
                                                  const ActionTemplate& action,
                                                  const std::map<std::string, std::string>& b,
                                                  const std::string& param) {
  Value v;
  const auto open = source.find('(');
  const std::string fn = source.substr(0, open);
  std::string arg;
  if (open != std::string::npos) {
    const std::string slot = Trim(source.substr(open + 1, source.size() - open - 2));
    const auto it = b.find(slot);
    if (it == b.end()) {
      failure_ = action.name + ": slot '" + slot + "' of " + param + " is not bound";
      return std::nullopt;
    }
    arg = it->second;
  }
  const double max_width = kb_.domain.gripper_max_width;
  const Why max_why{
      "workspace", "gripper max_width " + Fixed(max_width) + " (" + kb_.domain.origin.Text() + ")"};
  if (fn == "approach-point" || fn == "grasp-point" || fn == "open-width" || fn == "grasp-width" ||
      fn == "release-width") {
    if (IsLocation(arg)) {
      failure_ = action.name + ": " + fn + " wants an object, not " + arg;
      return std::nullopt;
    }
    const GraspChoice* g = Grasp(arg);
    if (!g) return std::nullopt;
    DomainObject& o = Object(arg);
    if (fn == "approach-point") return Value{o.ToWorld(g->approach), 0.0, g->approach_why};
    if (fn == "grasp-point") return Value{o.ToWorld(g->at), 0.0, g->at_why};
    if (fn == "grasp-width") return Value{{}, g->width.value_or(0.0), g->width_why};
    if (!g->width)
      return Value{{}, max_width, {max_why.from, max_why.detail + "; " + g->width_why.detail}};
    Why clearance_why;
    const double clearance = Default(action, "clearance", 0.02, clearance_why);
    if (*g->width > max_width) {
      failure_ = o.Name(kb_.world) + " needs " + Fixed(*g->width) +
                 " m between the fingers, more than the gripper's " + Fixed(max_width) + " m";
      return std::nullopt;
    }
    const double width = std::min(*g->width + clearance, max_width);
    return Value{
        {}, width, {g->width_why.from, g->width_why.detail + " + " + clearance_why.detail}};
  }
  if (fn == "lift" || fn == "retreat") {
    Why lift_why;
    const double lift = Default(action, "lift", 0.10, lift_why);
    const Eigen::Vector3d from = hand_ ? *hand_ : Object(arg).centre;
    return Value{from + Eigen::Vector3d(0, 0, lift), 0.0, lift_why};
  }
  if (fn == "above" || fn == "place" || fn == "into" || fn == "origin") {
    const auto t = b.find("thing");
    if (t == b.end() || IsLocation(t->second) || !hand_) {
      failure_ = action.name + ": " + fn + " wants an object held in the gripper";
      return std::nullopt;
    }
    DomainObject& thing = Object(t->second);
    const Eigen::Vector3d thing_dims = domain_.Dimensions(thing, kb_.world);
    const Eigen::Vector3d offset = *hand_ - thing.centre;
    const double grip_height = offset.z() + thing_dims.z() / 2;  // hand above the object's bottom
    Eigen::Vector3d p;
    if (fn == "origin") {
      p = origin_.at(thing.id) - Eigen::Vector3d(0, 0, thing_dims.z() / 2);
      v.why = {"domain", "where " + thing.Name(kb_.world) + " stood before this command"};
    } else if (IsLocation(arg)) {
      auto r = ParseReference(arg);
      HMI_CHECK(r.has_value());  // bound from a parsed word
      p = r->point;
      v.why = {"user", "the location said: " + arg};
    } else {
      DomainObject& d = Object(arg);
      std::string dims_why;
      const Eigen::Vector3d d_dims = domain_.Dimensions(d, kb_.world, &dims_why);
      const double top = d.centre.z() + d_dims.z() / 2, bottom = d.centre.z() - d_dims.z() / 2;
      p = Eigen::Vector3d(d.centre.x(), d.centre.y(), fn == "into" ? bottom + 0.01 : top);
      v.why = {"domain", (fn == "into" ? "inside " : "on top of ") + d.Name(kb_.world) +
                             " (vision centre, " + dims_why + ")"};
    }
    double clearance = 0.0;
    if (fn == "above") {
      Why clearance_why;
      clearance = Default(action, "clearance", 0.05, clearance_why);
      v.why.detail += ", " + clearance_why.detail + " above";
    }
    v.point =
        Eigen::Vector3d(p.x() + offset.x(), p.y() + offset.y(), p.z() + grip_height + clearance);
    if (fn == "into") {
      // The held part of the thing stays above the container's rim.
      v.point.z() = std::max(v.point.z(), p.z() + grip_height);
    }
    return v;
  }
  if (fn == "user") {
    return Value{kb_.domain.user,
                 0.0,
                 {"workspace", "where the user takes things (" + kb_.domain.origin.Text() + ")"}};
  }
  if (fn == "grasp-force") {
    return Value{{},
                 kb_.domain.grasp_force,
                 {"workspace", "gripper grasp_force (" + kb_.domain.origin.Text() + ")"}};
  }
  if (const auto it = action.defaults.find(fn); it != action.defaults.end()) {
    return Value{{}, it->second, TemplateWhy(action, fn + " " + Fixed(it->second))};
  }
  failure_ = action.name + ": unknown value source '" + source + "' for " + param;
  return std::nullopt;
}

void Expander::Constraints(const ActionTemplate& action, const std::string& id, Step& step) {
  std::vector<std::string> object_constraints;
  Why object_why;
  if (action.object_constraints && !id.empty()) {
    const ObjectClass* from = nullptr;
    if (const auto* c = kb_.world.Lookup(Object(id).class_name, &ObjectClass::constraints, &from)) {
      object_constraints = *c->value;
      object_why = ClassWhy(*from, c->origin, "constraints");
    }
  }
  const auto lifted = [&](const std::string& c) {
    return std::find(action.overrides.begin(), action.overrides.end(), c) != action.overrides.end();
  };
  for (const std::string& d : action.constraints) {
    const auto winner = std::find_if(
        object_constraints.begin(), object_constraints.end(),
        [&](const std::string& o) { return !lifted(o) && kb_.plans.Contradict(o, d); });
    if (winner != object_constraints.end()) {
      step.why["constraints." + d] = {object_why.from, "default " + d + " of " + action.name +
                                                           " dropped: the object's " + *winner +
                                                           " wins (" + object_why.detail + ")"};
      continue;
    }
    step.constraints.push_back(d);
    step.why["constraints." + d] = TemplateWhy(action, "default constraint");
  }
  for (const std::string& o : object_constraints) {
    if (lifted(o)) {
      step.why["constraints." + o] =
          TemplateWhy(action, o + " (" + object_why.detail + ") lifted by design: overrides");
      continue;
    }
    if (std::find(step.constraints.begin(), step.constraints.end(), o) != step.constraints.end()) {
      continue;
    }
    step.constraints.push_back(o);
    step.why["constraints." + o] = object_why;
  }
}

bool Expander::Leaf(const ActionTemplate& action, const std::map<std::string, std::string>& b,
                    const std::vector<std::string>& via) {
  Step s;
  s.action = action.primitive;
  s.via = via;
  std::string id;
  if (const auto t = b.find("thing"); t != b.end() && !IsLocation(t->second)) {
    id = t->second;
    s.object = Object(id).Name(kb_.world);
    s.object_id = id;
    if (bound_why_.count(id)) s.why["object"] = bound_why_[id];
  }
  for (const auto& [param, source] : action.params) {
    const auto v = Evaluate(source, action, b, param);
    if (!v) return false;
    if (param == "target") {
      s.target = v->point;
    } else if (param == "width") {
      s.width = v->number;
    } else if (param == "force") {
      s.force = v->number;
    } else if (param == "tilt") {
      s.tilt = v->number;
    } else {
      failure_ = action.name + ": unknown parameter '" + param + "'";
      return false;
    }
    s.why[param] = v->why;
  }
  if (action.primitive == "transport" || action.object_constraints || !action.constraints.empty()) {
    Constraints(action, id, s);
  }
  if (s.target) {
    MoveHand(*s.target, action.primitive == "transport" && facts_.count("holding(" + id + ")"), id);
  }
  steps_.push_back(s);
  return true;
}

void Expander::MoveHand(const Eigen::Vector3d& target, bool carrying, const std::string& id) {
  if (carrying && hand_) {
    const Eigen::Vector3d delta = target - *hand_;
    for (DomainObject& o : domain_.Objects()) {
      if (o.id == id || o.attached_to == id) o.centre += delta;  // what is in it comes along
    }
  }
  hand_ = target;
}

void Expander::Effects(const ActionTemplate& action, const std::map<std::string, std::string>& b) {
  for (const std::string& d : action.remove) facts_.erase(Substitute(d, b));
  for (const std::string& a : action.add) {
    const std::string literal = Substitute(a, b);
    facts_.insert(literal);
    const auto open = literal.find('(');
    if (open == std::string::npos) continue;
    const std::string name = literal.substr(0, open);
    const std::string args = literal.substr(open + 1, literal.size() - open - 2);
    if (name == "in") {
      const auto comma = args.find(',');
      DomainObject* thing = domain_.Find(args.substr(0, comma), kb_.world);
      if (thing && comma != std::string::npos) thing->attached_to = args.substr(comma + 1);
    } else if (name == "on-table") {
      if (DomainObject* thing = domain_.Find(args, kb_.world)) thing->attached_to = "table";
    }
  }
}

}  // namespace plan::internal
