// DomainBase: the objects the system sees in its domain of operation.
//
// Paper, "DomainBase": before the user says anything the DomainBase is a set of blobs from the
// vision system whose size, location and orientation are known; there is no object
// recognition. The user points at a blob and names it: "this is a cup" fills the blob's slots
// from WorldBase's cup; "this is my-cup" replaces the blob by the specific object my-cup that
// the WorldBase knows, keeping the pose that vision measured. A blob nobody named stays at the
// most general level its shape allows. Objects also keep their attachments (in another
// object, on the table). World frame, metres, radians.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "plan/blobs.hpp"
#include "plan/knowledge.hpp"

namespace plan {

struct DomainObject {
  std::string id;          // "blob:2": what a pointing gesture binds to
  int blob = -1;           // the vision blob it stands for
  std::string class_name;  // its WorldBase class
  std::string label;       // a word the user gave that is no class yet ("mug")
  Origin identified;       // who set class_name: vision's shape rule or the user
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // world, metres (vision, then plans)
  double yaw = 0.0;                                  // own x axis to world X about Z
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    // vision-measured extent, metres
  std::string attached_to;                           // "table", or the id of the object it is in
  // What the planner names it by: a specific object's name once the blob is replaced by it.
  std::string Name(const WorldBase& world) const;
  // World point of an object-frame point.
  Eigen::Vector3d ToWorld(const Eigen::Vector3d& in_object) const;
};

class DomainBase {
 public:
  // One object per blob, at the class its shape allows (flat for a thin blob, else the root).
  static DomainBase FromBlobs(const std::vector<Blob>& blobs, const WorldBase& world);

  DomainObject* Find(const std::string& id_or_name, const WorldBase& world);
  const DomainObject* Find(const std::string& id_or_name, const WorldBase& world) const;
  // The objects that NOUN names: its class or a subclass, or the user's label.
  std::vector<const DomainObject*> Named(const std::string& noun, const WorldBase& world) const;
  std::vector<DomainObject>& Objects() { return objects_; }
  const std::vector<DomainObject>& Objects() const { return objects_; }

  // "ID is NOUN": NOUN a class -> the object becomes one (a specific object replaces the blob,
  // and leaves any other blob it stood for); otherwise NOUN is kept as its label and the object
  // stays at its class. Returns a sentence for the user saying what changed.
  std::string Identify(const std::string& id, const std::string& noun, const WorldBase& world,
                       const std::string& said);

  // The object's full extent: a specific object's dimensions from its class, else vision's.
  Eigen::Vector3d Dimensions(const DomainObject& object, const WorldBase& world,
                             std::string* why = nullptr) const;

 private:
  std::vector<DomainObject> objects_;
};

// The class a blob's shape alone allows: "flat" (height under a quarter of its footprint) where
// the world has it, otherwise the generic root.
std::string ShapeClassOf(const Blob& blob, const WorldBase& world);

}  // namespace plan
