// Ray casting against the table and the everyday objects the renderer places on it.
//
// Primitives: an axis-aligned table rectangle at z = table_z, yawed boxes, capped cylinders with
// any axis, spheres. An object (a mug) may be several primitives sharing one object id. World
// frame, metres (docs/conventions.md). Intersection routines return the nearest hit with
// t > t_min along a unit-direction ray; the normal faces the ray's origin.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace synth {

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  // unit length
};

// Surface appearance, shared by every primitive of an object.
struct Material {
  double albedo = 0.5;      // Lambertian reflectance, 0..1
  double specular = 0.0;    // Blinn-Phong weight (0: matte)
  double shininess = 40.0;  // Blinn-Phong exponent
};

enum class PrimitiveKind { kTable, kBox, kCylinder, kSphere };

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kBox;
  int object_id = 0;  // 0: the table
  Material material;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  // Box: half extents along its own x, y, z (own x at angle yaw to world X about Z).
  // Cylinder: x = radius, y = half length along `axis`. Sphere: x = radius.
  // Table: x, y = half extents of the rectangle around center (z = table height).
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // cylinder axis, unit
  double bound_radius = 0.0;                        // bounding sphere around center
};

struct Hit {
  double t = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, facing the ray origin
  int primitive = -1;
  int object_id = -1;
};

Primitive MakeTable(double table_z, const Eigen::Vector2d& center_xy,
                    const Eigen::Vector2d& half_extent, const Material& material);
Primitive MakeBox(int object_id, const Eigen::Vector3d& center, double yaw,
                  const Eigen::Vector3d& size, const Material& material);
Primitive MakeCylinder(int object_id, const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                       double radius, double length, const Material& material);
Primitive MakeSphere(int object_id, const Eigen::Vector3d& center, double radius,
                     const Material& material);

// Nearest hit of `ray` with one primitive in (t_min, t_max).
std::optional<Hit> IntersectPrimitive(const Primitive& primitive, const Ray& ray, double t_min,
                                      double t_max);

class World {
 public:
  void Add(const Primitive& primitive) { primitives_.push_back(primitive); }
  const std::vector<Primitive>& primitives() const { return primitives_; }

  // Nearest hit over all primitives, or nothing.
  std::optional<Hit> Intersect(const Ray& ray, double t_min = 1e-9, double t_max = 1e30) const;

  // True when something blocks the open segment from `from` to `to` (a shadow ray). The ends
  // are excluded by a small margin so a surface does not shadow itself.
  bool Occluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

 private:
  std::vector<Primitive> primitives_;
};

}  // namespace synth
