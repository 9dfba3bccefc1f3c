// The dialogue around the decomposition (expand.cpp): what a line means, which object a word
// names, the questions asked and how an answer resumes the command that asked it.
#include "plan/planner.hpp"

#include <algorithm>
#include <cstdio>

#include "expand.hpp"
#include "stereo/file_io.hpp"

namespace plan {
namespace {

bool Has(const std::vector<std::string>& words, const std::string& w) {
  return std::find(words.begin(), words.end(), w) != words.end();
}

bool IsArticle(const std::string& w) { return w == "a" || w == "an" || w == "the"; }

std::string Fixed(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", v);
  return buffer;
}

std::string Point(const Eigen::Vector3d& p) {
  return "(" + Fixed(p.x()) + ", " + Fixed(p.y()) + ", " + Fixed(p.z()) + ")";
}

// The original spelling of the word after the first (a path keeps its case).
std::string SecondWord(const std::string& text) {
  const auto first = text.find_first_not_of(' ');
  const auto gap = text.find(' ', first);
  if (gap == std::string::npos) return "";
  const auto start = text.find_first_not_of(' ', gap);
  if (start == std::string::npos) return "";
  const auto end = text.find(' ', start);
  return text.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

}  // namespace

Planner::Planner(KnowledgeBase knowledge, DomainBase domain, std::filesystem::path learned)
    : kb_(std::move(knowledge)), domain_(std::move(domain)), learned_(std::move(learned)) {
  facts_.insert("hand-empty");
  for (const DomainObject& o : domain_.Objects()) {
    facts_.insert("clear(" + o.id + ")");
    facts_.insert("on-table(" + o.id + ")");
  }
}

Reply Planner::Ask(std::string question, std::vector<std::string> choices) {
  Reply r;
  r.task = pending_command_ ? pending_command_->verb : "";
  r.question = std::move(question);
  r.choices = std::move(choices);
  if (pending_command_) {
    pending_question_ = *r.question;
    pending_choices_ = r.choices;
  }
  return r;
}

void Planner::Save(Reply& reply) {
  if (learned_.empty()) {
    reply.notes.push_back("not saved: no learned file given");
    return;
  }
  if (auto saved = SaveLearned(kb_.world, learned_); !saved) {
    reply.notes.push_back("could not save what was learned: " + saved.error().message);
  } else {
    reply.notes.push_back("saved to " + learned_.string());
  }
}

Reply Planner::Say(const std::string& text) {
  auto command = ParseCommand(text);
  if (!command) {
    pending_command_.reset();
    Reply r = Ask("I did not understand '" + text + "': " + command.error().message);
    return r;
  }
  if (pending_command_) return Answer(*command);
  return Run(*command, {});
}

Reply Planner::Run(const Command& c, const std::map<std::string, std::string>& filled) {
  const auto& w = c.words;
  if (c.verb == "load" && w.size() == 2) return Load(SecondWord(c.text));
  if (c.verb == "grasp-failed" || (Has(w, "nothing") && Has(w, "held"))) return GraspFailed();
  // "blob:2 moved to location:..." / "blob:2 is at location:...": the world changed.
  if ((Has(w, "moved") || (w.size() >= 2 && (w[1] == "at" || w[1] == "is") && Has(w, "at"))) &&
      domain_.Find(c.verb, kb_.world)) {
    for (const Reference& r : c.arguments) {
      if (r.kind == Reference::Kind::kLocation) {
        return Moved(domain_.Find(c.verb, kb_.world)->id, r.point, c.text);
      }
    }
    return Ask("Where is " + c.verb + " now? Give location:x,y,z.");
  }
  if (const auto is = std::find(w.begin(), w.end(), "is"); is != w.end() && is != w.begin()) {
    return Identify(c);
  }
  if (c.verb == "go" || c.verb == "crosshair") {
    // Paper, adaptation 4: the user drives the gripper to a 3D crosshair.
    if (c.arguments.empty() || c.arguments[0].kind != Reference::Kind::kLocation) {
      return Ask("Where should the gripper go? Give location:x,y,z.");
    }
    Reply r;
    r.task = "go";
    Step s;
    s.action = "move-to";
    s.target = c.arguments[0].point;
    s.via = {"go"};
    s.why["target"] = {"user", "crosshair: " + c.arguments[0].word};
    r.steps.push_back(s);
    return r;
  }
  if (c.verb == "open" || c.verb == "close") {
    Reply r;
    r.task = c.verb;
    Step s;
    s.action = c.verb == "open" ? "open-gripper" : "close-gripper";
    s.via = {c.verb};
    if (c.verb == "open") {
      s.width = kb_.domain.gripper_max_width;
      s.why["width"] = {"workspace", "gripper max_width (" + kb_.domain.origin.Text() + ")"};
    } else {
      s.width = 0.0;
      s.force = kb_.domain.grasp_force;
      s.why["width"] = {"user", "close: until the fingers feel the grasp force"};
      s.why["force"] = {"workspace", "gripper grasp_force (" + kb_.domain.origin.Text() + ")"};
    }
    r.steps.push_back(s);
    return r;
  }
  const ActionTemplate* action = kb_.plans.ForWord(c.verb);
  if (action && c.into) {
    if (const ActionTemplate* in = kb_.plans.Find(action->name + "-in")) action = in;
  }
  if (!action || action->slots.empty()) {
    std::vector<std::string> verbs;
    for (const auto& [name, a] : kb_.plans.actions) {
      if (!a.words.empty() || name == "put-in" || name == "pour") verbs.push_back(name);
    }
    return Ask("I do not know how to '" + c.verb + "'. What should I do?", verbs);
  }
  return Act(*action, c, filled);
}

std::optional<Reply> Planner::Resolve(const Reference& ref, const std::string& slot,
                                      const Command& command,
                                      const std::map<std::string, std::string>& filled,
                                      std::string& id) {
  auto ask = [&](std::string question, std::string pending, std::vector<std::string> choices) {
    pending_command_ = command;
    pending_filled_ = filled;
    pending_slot_ = std::move(pending);
    return Ask(std::move(question), std::move(choices));
  };
  if (ref.kind == Reference::Kind::kUnbound) {
    return ask("Which object do you mean by '" + ref.word + "'? Point at it (blob:N).", slot, {});
  }
  if (ref.kind == Reference::Kind::kBlob || domain_.Find(ref.word, kb_.world)) {
    if (const DomainObject* o = domain_.Find(ref.word, kb_.world)) {
      id = o->id;
      return std::nullopt;
    }
    std::vector<std::string> ids;
    for (const DomainObject& o : domain_.Objects()) ids.push_back(o.id);
    return ask("I see no " + ref.word + ". Which object do you mean?", slot, ids);
  }
  const auto named = domain_.Named(ref.word, kb_.world);
  if (named.size() == 1) {
    id = named[0]->id;
    return std::nullopt;
  }
  if (named.size() > 1) {
    std::vector<std::string> ids;
    for (const DomainObject* o : named) ids.push_back(o->Name(kb_.world));
    std::string list;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      list += (i == 0 ? "" : i + 1 == ids.size() ? " or " : ", ") + ids[i];
    }
    return ask("Which " + ref.word + " do you mean: " + list + "?", slot, ids);
  }
  if (kb_.world.Has(ref.word)) {
    return ask("Which object is the " + ref.word + "? Point at it (blob:N).", slot, {});
  }
  return ask("I do not know what a '" + ref.word +
                 "' is. Point at it (blob:N), tell me what it is like ('a " + ref.word +
                 " is a cup'), or load knowledge for it (load FILE).",
             "noun:" + ref.word + ":" + slot, {});
}

Reply Planner::Act(const ActionTemplate& action, const Command& c,
                   std::map<std::string, std::string> filled) {
  std::vector<bool> used(c.arguments.size(), false);
  std::map<std::string, Why> bound_why;
  for (const auto& [slot, kind] : action.slots) {
    if (filled.count(slot)) continue;
    int pick = -1;
    for (int pass = 0; pass < 3 && pick < 0; ++pass) {
      for (std::size_t i = 0; i < c.arguments.size() && pick < 0; ++i) {
        if (used[i]) continue;
        const Reference& r = c.arguments[i];
        const bool fits = kind == SlotKind::kObject
                              ? r.kind != Reference::Kind::kLocation
                              : (pass == 0   ? r.kind == Reference::Kind::kLocation
                                 : pass == 1 ? r.kind == Reference::Kind::kUnbound
                                             : r.IsObject());
        if (fits) pick = static_cast<int>(i);
      }
      if (kind == SlotKind::kObject) break;
    }
    // A deictic word no gesture bound ("that", "there") leaves its slot to be asked for, in
    // slot order: the thing first, then where.
    if (pick >= 0 && c.arguments[pick].kind == Reference::Kind::kUnbound) {
      used[pick] = true;
      pick = -1;
    }
    if (pick >= 0) {
      used[pick] = true;
      filled[slot] = c.arguments[pick].kind == Reference::Kind::kLocation
                         ? c.arguments[pick].word
                         : "ref:" + c.arguments[pick].word;
      continue;
    }
    // Nothing said for the slot: an action on what is held takes the held object.
    if (kind == SlotKind::kObject && Has(action.preconditions, "holding(" + slot + ")")) {
      for (const std::string& f : facts_) {
        if (f.rfind("holding(", 0) == 0) filled[slot] = "held:" + f.substr(8, f.size() - 9);
      }
      if (filled.count(slot)) continue;
    }
    pending_command_ = c;
    pending_filled_ = filled;
    pending_slot_ = slot;
    if (kind == SlotKind::kObject) {
      return Ask("What should I " + c.verb + "? Point at it (blob:N).");
    }
    return Ask("Where should I " + c.verb +
               " it? Point at the place (location:x,y,z) or an object.");
  }
  // Resolve words to object ids.
  std::map<std::string, std::string> bindings;
  for (auto& [slot, value] : filled) {
    if (value.rfind("ref:", 0) == 0 || value.rfind("held:", 0) == 0) {
      const bool held = value.rfind("held:", 0) == 0;
      const std::string word = value.substr(held ? 5 : 4);
      const auto ref = ParseReference(word);
      if (!ref) return Ask("I did not understand '" + word + "': " + ref.error().message);
      std::string id;
      if (auto question = Resolve(*ref, slot, c, filled, id)) return *question;
      bindings[slot] = id;
      const DomainObject* o = domain_.Find(id, kb_.world);
      bound_why[id] = {
          held                                  ? "domain"
          : ref->kind == Reference::Kind::kBlob ? "user"
                                                : "domain",
          held ? "the object in the gripper"
          : ref->kind == Reference::Kind::kBlob
              ? "pointed at: " + word
              : "'" + word + "' names " + o->Name(kb_.world) + " (" + o->identified.Text() + ")"};
      bound_why[id].detail += "; class " + o->class_name;
    } else {
      bindings[slot] = value;
    }
  }
  internal::Expander expander(kb_, domain_, facts_, abstract_grasp_, user_grasp_, bound_why, hand_);
  const DomainBase before = domain_;
  const std::set<std::string> facts_before = facts_;
  if (!expander.Expand(action, bindings, {})) {
    pending_command_.reset();
    Reply r = Ask("I cannot plan '" + c.text + "': " + expander.failure() + ". What should I do?");
    r.task = action.name;
    return r;
  }
  Reply r;
  r.task = action.name;
  r.steps = std::move(expander.steps());
  r.notes = expander.notes();
  r.ground = expander.ground();
  r.facts_before = facts_;
  r.facts_after = expander.facts();
  domain_ = expander.domain();
  facts_ = expander.facts();
  hand_before_last_ = hand_;
  hand_ = expander.hand();
  last_grasped_.clear();
  for (const Step& s : r.steps) {
    if (s.action != "close-gripper" || s.object.empty()) continue;
    if (const DomainObject* o = domain_.Find(s.object, kb_.world)) last_grasped_ = o->id;
  }
  before_last_ = before;
  facts_before_last_ = facts_before;
  last_command_ = c;
  last_filled_ = filled;
  pending_command_.reset();
  if (expander.learned()) Save(r);
  return r;
}

Reply Planner::Identify(const Command& c) {
  const auto& w = c.words;
  const auto is = std::find(w.begin(), w.end(), "is");
  std::vector<std::string> subject(w.begin(), is), object(is + 1, w.end());
  std::erase_if(subject, IsArticle);
  std::erase_if(object, IsArticle);
  if (subject.size() != 1 || object.size() != 1) {
    return Ask("I did not understand '" + c.text + "': say 'blob:N is a cup' or 'a mug is a cup'.");
  }
  const std::string& who = subject[0];
  const std::string& noun = object[0];
  auto ref = ParseReference(who);
  if (!ref) return Ask("I did not understand '" + who + "': " + ref.error().message);
  const DomainObject* o = domain_.Find(who, kb_.world);
  if (ref->kind == Reference::Kind::kUnbound) {
    pending_command_ = c;
    pending_slot_ = "identify:" + noun;
    return Ask("Which object is the " + noun + "? Point at it (blob:N).");
  }
  if (!o && ref->kind == Reference::Kind::kNoun) return Teach(who, noun, c.text);
  if (!o) return Ask("I see no " + who + ". Which object is the " + noun + "?");
  Reply r;
  r.task = "identify";
  r.notes.push_back(domain_.Identify(o->id, noun, kb_.world, c.text));
  return r;
}

Reply Planner::Teach(const std::string& noun, const std::string& parent, const std::string& said) {
  const ObjectClass* base = kb_.world.Find(parent);
  if (!base) {
    return Ask("I do not know what a '" + parent + "' is either. What is a " + noun + " like?");
  }
  if (kb_.world.Has(noun)) {
    Reply r;
    r.task = "teach";
    r.notes.push_back(noun + " is already known (a " + kb_.world.Find(noun)->parent + ")");
    return r;
  }
  ObjectClass c;
  c.name = noun;
  c.parent = parent;
  c.tier = base->tier == Tier::kGeneric    ? Tier::kShape
           : base->tier == Tier::kSpecific ? Tier::kSpecific
                                           : Tier::kCommon;
  if (base->tier == Tier::kSpecific) {
    return Ask(parent + " is one specific object; a " + noun +
               " cannot be a kind of it. What is a " + noun + " like?");
  }
  c.origin = {"taught: " + said, 0};
  c.learned = true;
  kb_.world.Put(c);
  Reply r;
  r.task = "teach";
  r.notes.push_back("a " + noun + " is now a kind of " + parent);
  Save(r);
  return r;
}

Reply Planner::Load(const std::filesystem::path& file) {
  // Paper, adaptation 1: the user loads knowledge for a new object.
  Reply r;
  r.task = "load";
  WorldBase world = kb_.world;
  auto text = stereo::ReadTextFile(file);
  if (!text) return Ask(text.error().message + ". Which file should I load?");
  if (auto parsed = ParseWorldYaml(*text, file.string(), world, &kb_.plans, /*learned=*/true);
      !parsed) {
    return Ask("I cannot load it: " + parsed.error().message);
  }
  if (auto valid = world.Validate(); !valid)
    return Ask("I cannot load it: " + valid.error().message);
  std::size_t added = world.Classes().size() - kb_.world.Classes().size();
  kb_.world = std::move(world);
  r.notes.push_back("loaded " + file.string() + " (" + std::to_string(added) + " new classes)");
  Save(r);
  return r;
}

Reply Planner::GraspFailed() {
  const std::string id = last_grasped_;
  if (!last_command_ || id.empty()) {
    return Ask("Which grasp failed? The last plan grasped nothing.");
  }
  // The plan stopped at the grasp: the world is as it was before it.
  domain_ = before_last_;
  facts_ = facts_before_last_;
  hand_ = hand_before_last_;
  pending_command_ = *last_command_;
  pending_filled_ = last_filled_;
  pending_slot_ = "grasp:" + id;
  const std::string name = domain_.Find(id, kb_.world)->Name(kb_.world);
  return Ask("The grasp on " + name +
                 " held nothing. Say 'retry' to try again with the gripper "
                 "wide open and closing on force, point where to grasp it (location:x,y,z), or "
                 "say 'cancel'.",
             {"retry", "location:x,y,z", "cancel"});
}

Reply Planner::Moved(const std::string& id, const Eigen::Vector3d& point, const std::string& said) {
  const bool replan = last_command_.has_value() &&
                      std::any_of(last_filled_.begin(), last_filled_.end(), [&](const auto& kv) {
                        const DomainObject* o =
                            domain_.Find(kv.second.substr(kv.second.find(':') + 1), kb_.world);
                        return o && o->id == id;
                      });
  if (replan) {
    domain_ = before_last_;
    facts_ = facts_before_last_;
    hand_ = hand_before_last_;
  }
  DomainObject* o = domain_.Find(id, kb_.world);
  o->centre.x() = point.x();
  o->centre.y() = point.y();
  if (!replan) {
    Reply r;
    r.task = "update";
    r.notes.push_back(o->Name(kb_.world) + " is now at " + Point(o->centre) + " (" + said + ")");
    return r;
  }
  const Command again = *last_command_;
  const auto filled = last_filled_;
  Reply r = Run(again, filled);
  r.notes.insert(r.notes.begin(), "replanned '" + again.text + "': " + o->Name(kb_.world) +
                                      " moved to " + Point(o->centre));
  return r;
}

Reply Planner::Answer(const Command& a) {
  const Command pending = *pending_command_;
  auto filled = pending_filled_;
  const std::string slot = pending_slot_;
  pending_command_.reset();
  std::vector<Reference> refs;
  if (auto first = ParseReference(a.verb)) refs.push_back(*first);
  refs.insert(refs.end(), a.arguments.begin(), a.arguments.end());
  const auto first_of = [&](auto pred) -> const Reference* {
    for (const Reference& r : refs) {
      if (pred(r)) return &r;
    }
    return nullptr;
  };
  const auto is_blob = [&](const Reference& r) {
    return r.kind == Reference::Kind::kBlob ||
           (r.kind == Reference::Kind::kNoun && domain_.Find(r.word, kb_.world));
  };
  // A new command (a verb with its words) is never taken for an answer.
  if (!a.arguments.empty() && kb_.plans.ForWord(a.verb)) return Run(a, {});
  if (a.verb == "cancel") {
    Reply r;
    r.task = "cancel";
    r.notes.push_back("'" + pending.text + "' cancelled");
    return r;
  }
  if (slot.rfind("grasp:", 0) == 0) {
    const std::string id = slot.substr(6);
    if (a.verb == "retry") {
      abstract_grasp_.insert(id);
      return Run(pending, filled);
    }
    if (const Reference* p =
            first_of([](const Reference& r) { return r.kind == Reference::Kind::kLocation; })) {
      user_grasp_[id] = p->point;
      return Run(pending, filled);
    }
  } else if (slot.rfind("identify:", 0) == 0) {
    if (const Reference* b = first_of(is_blob)) {
      Reply r;
      r.task = "identify";
      const DomainObject* o = domain_.Find(b->word, kb_.world);
      if (!o) return Ask("I see no " + b->word + ". Which object is it?");
      r.notes.push_back(
          domain_.Identify(o->id, slot.substr(9), kb_.world, pending.text + " / " + a.text));
      return r;
    }
  } else if (slot.rfind("noun:", 0) == 0) {
    // "noun:WORD:SLOT": the user points at the thing, or says what it is like.
    const auto colon = slot.find(':', 5);
    const std::string noun = slot.substr(5, colon - 5), for_slot = slot.substr(colon + 1);
    if (const Reference* b = first_of(is_blob)) {
      const DomainObject* o = domain_.Find(b->word, kb_.world);
      if (o) {
        const std::string note = domain_.Identify(o->id, noun, kb_.world, a.text);
        filled[for_slot] = "ref:" + o->id;
        Reply r = Run(pending, filled);
        r.notes.insert(r.notes.begin(), note);
        return r;
      }
    }
    if (const Reference* kind = first_of([&](const Reference& r) {
          return r.kind == Reference::Kind::kNoun && r.word != noun && kb_.world.Has(r.word);
        })) {
      Reply taught = Teach(noun, kind->word, a.text);
      if (taught.question) return taught;
      Reply r = Run(pending, filled);
      r.notes.insert(r.notes.begin(), taught.notes.begin(), taught.notes.end());
      return r;
    }
  } else {
    const Reference* r = nullptr;
    const bool wants_location =
        std::any_of(kb_.plans.actions.begin(), kb_.plans.actions.end(), [&](const auto& kv) {
          for (const auto& [s, kind] : kv.second.slots) {
            if (s == slot && kind == SlotKind::kLocation) return true;
          }
          return false;
        });
    r = wants_location
            ? first_of([](const Reference& x) { return x.kind == Reference::Kind::kLocation; })
            : nullptr;
    if (!r) r = first_of(is_blob);
    if (!r) {
      r = first_of([&](const Reference& x) {
        return x.kind == Reference::Kind::kNoun && !kb_.plans.ForWord(x.word);
      });
    }
    if (r && !(refs.size() > 1 && kb_.plans.ForWord(a.verb))) {
      filled[slot] = r->kind == Reference::Kind::kLocation ? r->word : "ref:" + r->word;
      return Run(pending, filled);
    }
  }
  // Not an answer. A command verb starts a new command; anything else repeats the question.
  if (kb_.plans.ForWord(a.verb) || a.verb == "go" || a.verb == "load" || Has(a.words, "is")) {
    return Run(a, {});
  }
  pending_command_ = pending;
  pending_filled_ = filled;
  pending_slot_ = slot;
  return Ask("'" + a.text + "' does not answer my question. " + pending_question_,
             pending_choices_);
}

PddlExport ExportPddl(const PlanBase& plans, const Reply& reply) {
  std::set<std::string> goal;
  for (const std::string& f : reply.facts_after) {
    if (!reply.facts_before.count(f)) goal.insert(f);
  }
  return ExportPddl(plans, reply.facts_before, goal, reply.ground);
}

std::string WhyTrace(const Reply& reply) {
  std::string out;
  if (reply.question) {
    out += "question: " + *reply.question + "\n";
    for (const std::string& c : reply.choices) out += "  choice: " + c + "\n";
  }
  for (const std::string& n : reply.notes) out += "note: " + n + "\n";
  for (std::size_t i = 0; i < reply.steps.size(); ++i) {
    const Step& s = reply.steps[i];
    out += std::to_string(i + 1) + ". " + s.action;
    if (!s.object.empty()) out += " " + s.object;
    if (s.target) out += " to " + Point(*s.target);
    if (s.width) out += " width " + Fixed(*s.width);
    if (s.force) out += " force " + Fixed(*s.force);
    if (s.tilt) out += " tilt " + Fixed(*s.tilt);
    if (!s.constraints.empty()) {
      out += " {";
      for (std::size_t k = 0; k < s.constraints.size(); ++k) {
        out += (k ? ", " : "") + s.constraints[k];
      }
      out += "}";
    }
    std::string via;
    for (const std::string& v : s.via) via += (via.empty() ? "" : " > ") + v;
    out += "   [" + via + "]\n";
    for (const auto& [param, why] : s.why) {
      out += "     why " + param + ": " + why.from + ": " + why.detail + "\n";
    }
  }
  return out;
}

}  // namespace plan
