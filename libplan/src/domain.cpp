#include "plan/domain.hpp"

#include <algorithm>
#include <cmath>

namespace plan {

std::string DomainObject::Name(const WorldBase& world) const {
  const ObjectClass* c = world.Find(class_name);
  return c && c->tier == Tier::kSpecific ? class_name : id;
}

Eigen::Vector3d DomainObject::ToWorld(const Eigen::Vector3d& p) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return centre + Eigen::Vector3d(c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z());
}

std::string ShapeClassOf(const Blob& blob, const WorldBase& world) {
  const double footprint = std::max(blob.size.x(), blob.size.y());
  if (footprint > 0.0 && blob.size.z() < 0.25 * footprint && world.Has("flat")) return "flat";
  return world.Root();
}

DomainBase DomainBase::FromBlobs(const std::vector<Blob>& blobs, const WorldBase& world) {
  DomainBase domain;
  for (const Blob& b : blobs) {
    DomainObject o;
    o.id = "blob:" + std::to_string(b.id);
    o.blob = b.id;
    o.class_name = ShapeClassOf(b, world);
    o.identified = {o.class_name == world.Root() ? "vision: no shape class fits its extent"
                                                 : "vision: its extent is " + o.class_name,
                    0};
    o.centre = b.centroid;
    o.yaw = b.yaw;
    o.size = b.size;
    o.attached_to = "table";
    domain.objects_.push_back(o);
  }
  return domain;
}

DomainObject* DomainBase::Find(const std::string& key, const WorldBase& world) {
  for (DomainObject& o : objects_) {
    if (o.id == key || o.Name(world) == key) return &o;
  }
  return nullptr;
}

const DomainObject* DomainBase::Find(const std::string& key, const WorldBase& world) const {
  return const_cast<DomainBase*>(this)->Find(key, world);
}

std::vector<const DomainObject*> DomainBase::Named(const std::string& noun,
                                                   const WorldBase& world) const {
  std::vector<const DomainObject*> named;
  for (const DomainObject& o : objects_) {
    bool match = o.label == noun;
    for (const ObjectClass* c : world.Chain(o.class_name)) {
      // "cup" names a cup and my-cup, never the generic object every blob derives from.
      if (c->name == noun && c->tier != Tier::kGeneric) match = true;
    }
    if (match) named.push_back(&o);
  }
  return named;
}

std::string DomainBase::Identify(const std::string& id, const std::string& noun,
                                 const WorldBase& world, const std::string& said) {
  DomainObject* o = Find(id, world);
  HMI_CHECK(o != nullptr);  // the caller resolved the id
  const ObjectClass* c = world.Find(noun);
  if (!c) {
    o->label = noun;
    return o->id + " is called " + noun + "; " + noun + " is not in the WorldBase, so it stays " +
           (o->class_name == world.Root() ? "a generic " + o->class_name
                                          : "at class " + o->class_name);
  }
  std::string note;
  if (c->tier == Tier::kSpecific) {
    for (DomainObject& other : objects_) {
      if (&other != o && other.class_name == noun) {
        other.class_name =
            ShapeClassOf({other.blob, other.centre, other.yaw, other.size, 0}, world);
        other.identified = {"vision (it was " + noun + " until: " + said + ")", 0};
        note = "; " + other.id + " is no longer " + noun;
      }
    }
  }
  o->class_name = noun;
  o->label.clear();
  o->identified = {"user: " + said, 0};
  if (c->tier == Tier::kSpecific) {
    return o->id + " is replaced by " + noun + " (pose from vision, the rest from the WorldBase)" +
           note;
  }
  const bool vowel = std::string("aeiou").find(noun[0]) != std::string::npos;
  return o->id + (vowel ? " is an " : " is a ") + noun + note;
}

Eigen::Vector3d DomainBase::Dimensions(const DomainObject& o, const WorldBase& world,
                                       std::string* why) const {
  const ObjectClass* c = world.Find(o.class_name);
  if (c && c->tier == Tier::kSpecific) {
    const ObjectClass* from = nullptr;
    if (const auto* d = world.Lookup(o.class_name, &ObjectClass::dimensions, &from)) {
      if (why) *why = "dimensions of " + from->name + " (" + d->origin.Text() + ")";
      return *d->value;
    }
  }
  if (why) *why = "vision: size of blob:" + std::to_string(o.blob);
  return o.size;
}

}  // namespace plan
