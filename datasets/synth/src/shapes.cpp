// Ray-primitive intersection: slab test for boxes, quadratic plus caps for cylinders, the usual
// quadratic for spheres. Every routine returns the nearest root in (t_min, t_max).
#include "synth/shapes.hpp"

#include <cmath>
#include <limits>

namespace synth {
namespace {

constexpr double kParallel = 1e-12;

// Rotation by -yaw about Z: world -> box frame.
Eigen::Vector3d ToBoxFrame(const Eigen::Vector3d& v, double cos_yaw, double sin_yaw) {
  return {cos_yaw * v.x() + sin_yaw * v.y(), -sin_yaw * v.x() + cos_yaw * v.y(), v.z()};
}
Eigen::Vector3d FromBoxFrame(const Eigen::Vector3d& v, double cos_yaw, double sin_yaw) {
  return {cos_yaw * v.x() - sin_yaw * v.y(), sin_yaw * v.x() + cos_yaw * v.y(), v.z()};
}

Hit MakeHit(const Primitive& primitive, const Ray& ray, double t, Eigen::Vector3d normal) {
  if (normal.dot(ray.direction) > 0.0) normal = -normal;
  Hit hit;
  hit.t = t;
  hit.point = ray.origin + t * ray.direction;
  hit.normal = normal;
  hit.object_id = primitive.object_id;
  return hit;
}

std::optional<Hit> IntersectTable(const Primitive& p, const Ray& ray, double t_min, double t_max) {
  if (std::abs(ray.direction.z()) < kParallel) return std::nullopt;
  const double t = (p.center.z() - ray.origin.z()) / ray.direction.z();
  if (!(t > t_min && t < t_max)) return std::nullopt;
  const Eigen::Vector3d x = ray.origin + t * ray.direction;
  if (std::abs(x.x() - p.center.x()) > p.half.x() || std::abs(x.y() - p.center.y()) > p.half.y())
    return std::nullopt;
  return MakeHit(p, ray, t, Eigen::Vector3d::UnitZ());
}

std::optional<Hit> IntersectBox(const Primitive& p, const Ray& ray, double t_min, double t_max) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const Eigen::Vector3d o = ToBoxFrame(ray.origin - p.center, c, s);
  const Eigen::Vector3d d = ToBoxFrame(ray.direction, c, s);
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  int axis_near = -1, axis_far = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < kParallel) {
      if (std::abs(o[i]) > p.half[i]) return std::nullopt;
      continue;
    }
    double t0 = (-p.half[i] - o[i]) / d[i];
    double t1 = (p.half[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) t_near = t0, axis_near = i;
    if (t1 < t_far) t_far = t1, axis_far = i;
    if (t_near > t_far) return std::nullopt;
  }
  double t = t_near;
  int axis = axis_near;
  if (!(t > t_min)) t = t_far, axis = axis_far;  // the ray starts inside the box
  if (!(t > t_min && t < t_max) || axis < 0) return std::nullopt;
  Eigen::Vector3d n_box = Eigen::Vector3d::Zero();
  n_box[axis] = 1.0;
  return MakeHit(p, ray, t, FromBoxFrame(n_box, c, s));
}

std::optional<Hit> IntersectCylinder(const Primitive& p, const Ray& ray, double t_min,
                                     double t_max) {
  const Eigen::Vector3d& a = p.axis;
  const double radius = p.half.x(), half_length = p.half.y();
  const Eigen::Vector3d w = ray.origin - p.center;
  const double w_a = w.dot(a), d_a = ray.direction.dot(a);
  const Eigen::Vector3d w_perp = w - w_a * a;
  const Eigen::Vector3d d_perp = ray.direction - d_a * a;
  double best = t_max;
  Eigen::Vector3d best_normal = Eigen::Vector3d::Zero();
  bool found = false;
  // Side: |w_perp + t d_perp|^2 = r^2, with the axial coordinate inside the caps.
  const double qa = d_perp.squaredNorm();
  if (qa > kParallel) {
    const double qb = w_perp.dot(d_perp);
    const double qc = w_perp.squaredNorm() - radius * radius;
    const double disc = qb * qb - qa * qc;
    if (disc >= 0.0) {
      const double root = std::sqrt(disc);
      for (const double t : {(-qb - root) / qa, (-qb + root) / qa}) {
        if (t > t_min && t < best && std::abs(w_a + t * d_a) <= half_length) {
          best = t;
          best_normal = (w_perp + t * d_perp) / radius;
          found = true;
          break;
        }
      }
    }
  }
  // Caps: axial coordinate = +-half_length, inside the radius.
  if (std::abs(d_a) > kParallel) {
    for (const double sign : {-1.0, 1.0}) {
      const double t = (sign * half_length - w_a) / d_a;
      if (t > t_min && t < best && (w_perp + t * d_perp).squaredNorm() <= radius * radius) {
        best = t;
        best_normal = sign * a;
        found = true;
      }
    }
  }
  if (!found) return std::nullopt;
  return MakeHit(p, ray, best, best_normal);
}

std::optional<Hit> IntersectSphere(const Primitive& p, const Ray& ray, double t_min, double t_max) {
  const Eigen::Vector3d oc = ray.origin - p.center;
  const double b = oc.dot(ray.direction);
  const double c = oc.squaredNorm() - p.half.x() * p.half.x();
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double root = std::sqrt(disc);
  for (const double t : {-b - root, -b + root}) {
    if (t > t_min && t < t_max) {
      return MakeHit(p, ray, t, (oc + t * ray.direction) / p.half.x());
    }
  }
  return std::nullopt;
}

// Cheap rejection: can the ray meet the primitive's bounding sphere inside (t_min, t_max)?
bool MayHit(const Primitive& p, const Ray& ray, double t_min, double t_max) {
  if (p.kind == PrimitiveKind::kTable) return true;
  const Eigen::Vector3d oc = p.center - ray.origin;
  const double t_closest = oc.dot(ray.direction);
  const double r = p.bound_radius;
  if (t_closest + r < t_min || t_closest - r > t_max) return false;
  return oc.squaredNorm() - t_closest * t_closest <= r * r;
}

}  // namespace

Primitive MakeTable(double table_z, const Eigen::Vector2d& center_xy,
                    const Eigen::Vector2d& half_extent, const Material& material) {
  Primitive p;
  p.kind = PrimitiveKind::kTable;
  p.object_id = 0;
  p.material = material;
  p.center = {center_xy.x(), center_xy.y(), table_z};
  p.half = {half_extent.x(), half_extent.y(), 0.0};
  p.bound_radius = half_extent.norm();
  return p;
}

Primitive MakeBox(int object_id, const Eigen::Vector3d& center, double yaw,
                  const Eigen::Vector3d& size, const Material& material) {
  Primitive p;
  p.kind = PrimitiveKind::kBox;
  p.object_id = object_id;
  p.material = material;
  p.center = center;
  p.half = size / 2.0;
  p.yaw = yaw;
  p.bound_radius = p.half.norm();
  return p;
}

Primitive MakeCylinder(int object_id, const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                       double radius, double length, const Material& material) {
  Primitive p;
  p.kind = PrimitiveKind::kCylinder;
  p.object_id = object_id;
  p.material = material;
  p.center = center;
  p.axis = axis.normalized();
  p.half = {radius, length / 2.0, 0.0};
  p.bound_radius = std::hypot(radius, length / 2.0);
  return p;
}

Primitive MakeSphere(int object_id, const Eigen::Vector3d& center, double radius,
                     const Material& material) {
  Primitive p;
  p.kind = PrimitiveKind::kSphere;
  p.object_id = object_id;
  p.material = material;
  p.center = center;
  p.half = {radius, 0.0, 0.0};
  p.bound_radius = radius;
  return p;
}

std::optional<Hit> IntersectPrimitive(const Primitive& primitive, const Ray& ray, double t_min,
                                      double t_max) {
  switch (primitive.kind) {
    case PrimitiveKind::kTable:
      return IntersectTable(primitive, ray, t_min, t_max);
    case PrimitiveKind::kBox:
      return IntersectBox(primitive, ray, t_min, t_max);
    case PrimitiveKind::kCylinder:
      return IntersectCylinder(primitive, ray, t_min, t_max);
    case PrimitiveKind::kSphere:
      return IntersectSphere(primitive, ray, t_min, t_max);
  }
  return std::nullopt;
}

std::optional<Hit> World::Intersect(const Ray& ray, double t_min, double t_max) const {
  std::optional<Hit> best;
  for (int i = 0; i < static_cast<int>(primitives_.size()); ++i) {
    const Primitive& p = primitives_[i];
    if (!MayHit(p, ray, t_min, t_max)) continue;
    if (auto hit = IntersectPrimitive(p, ray, t_min, t_max)) {
      t_max = hit->t;
      hit->primitive = i;
      best = hit;
    }
  }
  return best;
}

bool World::Occluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const Eigen::Vector3d delta = to - from;
  const double distance = delta.norm();
  const Ray ray{from, delta / distance};
  constexpr double kMargin = 1e-6;  // metres: a surface must not shadow itself
  for (const Primitive& p : primitives_) {
    if (!MayHit(p, ray, kMargin, distance - kMargin)) continue;
    if (IntersectPrimitive(p, ray, kMargin, distance - kMargin)) return true;
  }
  return false;
}

}  // namespace synth
