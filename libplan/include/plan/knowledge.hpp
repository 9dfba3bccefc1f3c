// The planner's knowledge: WorldBase (object classes), PlanBase (action templates) and the
// workspace settings, read from the YAML files of a knowledge-base folder.
//
// Paper, "Reactive planner": the WorldBase is a four-tier inheritance hierarchy (a generic
// object -> shape classes such as cylindrical or flat -> common objects such as cup or can ->
// specific objects such as my-cup). Every class may give shape, dimensions, weight, approach
// point, grasp points, constraints and plan fragments; a class inherits what it does not give
// from its parent, and overrides what it gives. The PlanBase holds STRIPS-like action templates
// (slots, preconditions, add and delete effects, default constraints, subactions or an arm
// primitive). docs/knowledge-base.md documents the files; every value read keeps the file and
// line it came from, so a plan can say why it holds each parameter.
//
// Conventions: object frame = origin at the object's centre, x along its yaw, z up; metres,
// radians, kilograms. A point in a class is `extent` (fractions of the half-dimensions) plus
// `offset` (metres), so a class's grasp point fits any object measured by vision.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "stereo/expected.hpp"

namespace plan {

using stereo::Expected;

// Where a value was read: "world.yaml:34", or "taught: a mug is a cup".
struct Origin {
  std::string file;  // a file name, or what the user said
  int line = 0;      // 1-based; 0 when not from a file
  std::string Text() const { return line > 0 ? file + ":" + std::to_string(line) : file; }
};

// A point in the object frame: extent (x) half-dimensions + offset, metres.
struct ObjectPoint {
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d In(const Eigen::Vector3d& dimensions) const {
    return extent.cwiseProduct(dimensions / 2.0) + offset;
  }
};

struct GraspPoint {
  std::string name;             // "handle", "body", "centre"
  ObjectPoint at;               // where the fingers close, object frame
  std::optional<double> width;  // finger opening that holds it, metres; unset: close on force
  bool measured = false;        // width: the object's narrower horizontal extent
};

// One arm primitive of a plan fragment, with its target in the object frame.
struct FragmentStep {
  std::string primitive;          // move-to | open-gripper | close-gripper | transport
  std::optional<ObjectPoint> at;  // target, object frame
  std::optional<double> width;    // gripper opening, metres
  Origin origin;
};

template <typename T>
struct Attribute {
  std::optional<T> value;
  Origin origin;
  explicit operator bool() const { return value.has_value(); }
};

enum class Tier { kGeneric = 0, kShape = 1, kCommon = 2, kSpecific = 3 };
const char* TierName(Tier tier);

struct ObjectClass {
  std::string name;
  std::string parent;  // empty for the generic root
  Tier tier = Tier::kGeneric;
  Origin origin;
  bool learned = false;  // taught by the user or learned by the planner (saved in learned.yaml)
  Attribute<std::string> shape;
  Attribute<Eigen::Vector3d> dimensions;            // full extent along x, y, z, metres
  Attribute<double> weight;                         // kilograms
  Attribute<ObjectPoint> approach;                  // where the gripper waits before grasping
  Attribute<std::vector<GraspPoint>> grasp_points;  // preferred first
  Attribute<std::vector<std::string>> constraints;
  std::map<std::string, Attribute<std::vector<FragmentStep>>> plan_fragments;  // by subaction
};

// The object classes, each with its parent chain.
class WorldBase {
 public:
  // Adds or replaces a class; the hierarchy is checked by Validate().
  void Put(ObjectClass object_class);
  const ObjectClass* Find(const std::string& name) const;
  bool Has(const std::string& name) const { return Find(name) != nullptr; }
  // NAME, its parent, ..., the generic root: most specific first. Empty if NAME is unknown.
  std::vector<const ObjectClass*> Chain(const std::string& name) const;
  // The name of the single generic root ("object" in the bundled knowledge).
  const std::string& Root() const { return root_; }
  const std::map<std::string, ObjectClass>& Classes() const { return classes_; }
  // One generic root, every parent known, tiers never going up, no cycle; the message names
  // the class and where it was defined.
  Expected<void> Validate();

  // The first class along NAME's chain that gives the attribute `member`, or null.
  template <typename T>
  const Attribute<T>* Lookup(const std::string& name, Attribute<T> ObjectClass::*member,
                             const ObjectClass** from = nullptr) const {
    for (const ObjectClass* c : Chain(name)) {
      if (c->*member) {
        if (from) *from = c;
        return &(c->*member);
      }
    }
    return nullptr;
  }

 private:
  std::map<std::string, ObjectClass> classes_;
  std::string root_;
};

// A STRIPS-like action template.
struct SubactionCall {
  std::string action;                       // a template name; also the slot a fragment fills
  std::map<std::string, std::string> args;  // the subaction's slot -> this action's slot
  Origin origin;
};

enum class SlotKind { kObject, kLocation };

struct ActionTemplate {
  std::string name;
  Origin origin;
  std::vector<std::pair<std::string, SlotKind>> slots;  // in the order words fill them
  std::vector<std::string> preconditions;     // literals over slot names: "holding(thing)"
  std::vector<std::string> add;               // add effects
  std::vector<std::string> remove;            // delete effects
  std::vector<std::string> constraints;       // default constraints
  std::vector<std::string> overrides;         // object constraints this action lifts by design
  bool object_constraints = false;            // its constraint slot is filled from the object
  std::vector<SubactionCall> subactions;      // composite action
  std::string primitive;                      // leaf: the arm primitive
  std::map<std::string, std::string> params;  // leaf: parameter -> value source
  std::map<std::string, double> defaults;     // numbers: clearance, lift, tilt, force...
  std::vector<std::string> words;             // verbs the user may say for it
};

struct ConstraintInfo {
  std::string name;
  std::string meaning;
  std::vector<std::string> contradicts;
  Origin origin;
};

struct PlanBase {
  std::map<std::string, ActionTemplate> actions;
  std::map<std::string, ConstraintInfo> constraints;
  const ActionTemplate* Find(const std::string& name) const;
  // The template a spoken verb names ("pick", "take"), or null.
  const ActionTemplate* ForWord(const std::string& word) const;
  bool Contradict(const std::string& a, const std::string& b) const;
};

// The workspace: domain.yaml.
struct DomainSettings {
  double table_z = 0.0;
  Eigen::Vector3d user = Eigen::Vector3d(0.25, -0.45, 0.25);  // where "give" hands things over
  double gripper_max_width = 0.10;                            // metres
  double grasp_force = 5.0;                                   // newtons, closing on force
  Origin origin;
};

struct KnowledgeBase {
  WorldBase world;
  PlanBase plans;
  DomainSettings domain;
  std::filesystem::path folder;
};

// Reads FOLDER/world.yaml, FOLDER/plan.yaml and FOLDER/domain.yaml, then LEARNED (a world file
// of taught classes) when it exists. Malformed files: the Error names file, line and key.
Expected<KnowledgeBase> LoadKnowledgeBase(const std::filesystem::path& folder,
                                          const std::filesystem::path& learned = {});

// Parses a world file (format plan-world/1) into WORLD, classes replacing ones of the same name.
// `source` names the text in messages and origins. `learned` marks the classes read.
Expected<void> ParseWorldYaml(const std::string& text, const std::string& source, WorldBase& world,
                              const PlanBase* plans, bool learned = false);
Expected<PlanBase> ParsePlanYaml(const std::string& text, const std::string& source);
Expected<DomainSettings> ParseDomainYaml(const std::string& text, const std::string& source);

// The learned classes of WORLD as a plan-world/1 text that ParseWorldYaml reads back.
std::string LearnedYaml(const WorldBase& world);

// Writes the learned classes to FILE atomically (temporary file + rename).
Expected<void> SaveLearned(const WorldBase& world, const std::filesystem::path& file);

}  // namespace plan
