// Stripe crossings from the geometry: sign changes of each plane's signed angle between two
// neighbouring pixel centres on one surface, refined by the Illinois variant of regula falsi on
// the exact ray, then kept only where the point is the first hit and the projector sees it.
#include "synth/stripe_truth.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace synth {
namespace {

struct PixelHit {
  bool valid = false;
  int primitive = -1;
  int object = -1;
  int nominal_stripe = 0;
  double t = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

// The point where the ray through (x, y) meets `primitive`, if it does.
std::optional<Eigen::Vector3d> PointOn(const PinholeCamera& camera, const Primitive& primitive,
                                       double x, double y) {
  const Ray ray = camera.PixelRay(x, y);
  const auto hit = IntersectPrimitive(primitive, ray, 1e-9, 1e30);
  if (!hit) return std::nullopt;
  return hit->point;
}

// Root of SignedSine(k, X(x0 + s)) for s in [0, 1], where the sign changes between the ends.
std::optional<double> RefineCrossing(const PinholeCamera& camera, const Primitive& primitive,
                                     const StripeProjector& projector, int k, int x0, int y,
                                     double f0, double f1) {
  double a = 0.0, b = 1.0, fa = f0, fb = f1;
  int side = 0;
  double s = 0.5;
  for (int iteration = 0; iteration < 30; ++iteration) {
    s = (a * fb - b * fa) / (fb - fa);
    const auto point = PointOn(camera, primitive, x0 + s, y);
    if (!point) return std::nullopt;
    const double fs = projector.SignedSine(k, *point);
    if (std::abs(fs) < 1e-13 || b - a < 1e-9) break;
    if ((fs > 0) == (fb > 0)) {
      b = s, fb = fs;
      if (side == -1) fa /= 2;  // Illinois: halve the stale end's value
      side = -1;
    } else {
      a = s, fa = fs;
      if (side == 1) fb /= 2;
      side = 1;
    }
  }
  return x0 + s;
}

}  // namespace

std::vector<StripeCrossing> FindStripeCrossings(const PinholeCamera& camera, const World& world,
                                                const StripeProjector& projector) {
  std::vector<StripeCrossing> crossings;
  std::vector<PixelHit> row(camera.width);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      PixelHit& h = row[x];
      h = PixelHit{};
      if (const auto hit = world.Intersect(camera.PixelRay(x, y))) {
        h.valid = true;
        h.primitive = hit->primitive;
        h.object = hit->object_id;
        h.t = hit->t;
        h.point = hit->point;
        h.nominal_stripe = projector.NominalStripe(hit->point);
      }
    }
    for (int x = 0; x + 1 < camera.width; ++x) {
      const PixelHit& a = row[x];
      const PixelHit& b = row[x + 1];
      // Both pixel centres on one surface, without a depth jump between them.
      if (!a.valid || !b.valid || a.primitive != b.primitive) continue;
      if (std::abs(a.t - b.t) > 0.03 * a.t) continue;
      const Primitive& primitive = world.primitives()[a.primitive];
      const int k_lo = std::max(0, std::min(a.nominal_stripe, b.nominal_stripe) - 2);
      const int k_hi =
          std::min(projector.count() - 1, std::max(a.nominal_stripe, b.nominal_stripe) + 2);
      for (int k = k_lo; k <= k_hi; ++k) {
        const double fa = projector.SignedSine(k, a.point);
        const double fb = projector.SignedSine(k, b.point);
        // A crossing in [x, x + 1): the sign changes, or the plane passes exactly through x.
        if (!(fa == 0.0 || (fa < 0.0) != (fb < 0.0)) || fb == 0.0) continue;
        const auto xs = RefineCrossing(camera, primitive, projector, k, x, y, fa, fb);
        if (!xs) continue;
        const Ray ray = camera.PixelRay(*xs, y);
        const auto on_primitive = IntersectPrimitive(primitive, ray, 1e-9, 1e30);
        if (!on_primitive) continue;
        // Visible from the camera: nothing nearer along the ray.
        const auto first = world.Intersect(ray);
        if (!first || first->t < on_primitive->t - 1e-7) continue;
        // Lit: the projector sees the point, from the front of the surface.
        const Eigen::Vector3d to_projector = projector.centre() - on_primitive->point;
        if (to_projector.dot(on_primitive->normal) <= 0.0) continue;
        if (world.Occluded(on_primitive->point, projector.centre())) continue;
        crossings.push_back({k, a.object, a.primitive, y, *xs, on_primitive->point});
      }
    }
  }
  return crossings;
}

std::vector<SegmentWithPoints> LinkCrossings(const std::vector<StripeCrossing>& crossings,
                                             const SegmentLinking& linking, int first_id) {
  std::vector<SegmentWithPoints> segments;
  std::vector<int> open;  // segments that ended on the previous row
  std::vector<int> next_open;
  std::size_t i = 0;
  while (i < crossings.size()) {
    const int y = crossings[i].y;
    next_open.clear();
    for (; i < crossings.size() && crossings[i].y == y; ++i) {
      const StripeCrossing& c = crossings[i];
      int best = -1;
      double best_dx = linking.max_dx_px;
      for (const int s : open) {
        const SegmentWithPoints& seg = segments[s];
        const double last_x = seg.segment.x.back();
        const int last_y = seg.segment.y_first + static_cast<int>(seg.segment.x.size()) - 1;
        if (seg.segment.stripe != c.stripe || seg.segment.object != c.object || last_y != y - 1)
          continue;
        const double dx = std::abs(c.x - last_x);
        if (dx <= best_dx && (c.point - seg.points.back()).norm() <= linking.max_step_m) {
          best = s;
          best_dx = dx;
        }
      }
      if (best >= 0) {
        segments[best].segment.x.push_back(c.x);
        segments[best].points.push_back(c.point);
        open.erase(std::find(open.begin(), open.end(), best));  // one crossing per row
        next_open.push_back(best);
      } else {
        SegmentWithPoints seg;
        seg.segment.stripe = c.stripe;
        seg.segment.object = c.object;
        seg.segment.y_first = y;
        seg.segment.x = {c.x};
        seg.points = {c.point};
        segments.push_back(std::move(seg));
        next_open.push_back(static_cast<int>(segments.size()) - 1);
      }
    }
    open.swap(next_open);
  }
  std::vector<SegmentWithPoints> kept;
  for (SegmentWithPoints& seg : segments) {
    if (static_cast<int>(seg.segment.x.size()) < linking.min_rows) continue;
    seg.segment.id = first_id + static_cast<int>(kept.size());
    kept.push_back(std::move(seg));
  }
  return kept;
}

std::vector<stereo::TruthPair> TruePairs(const std::vector<SegmentWithPoints>& left,
                                         const std::vector<SegmentWithPoints>& right,
                                         const StripeProjector& projector, double min_overlap) {
  // A segment's stretch along its stripe: the range of along . (X - projector centre).
  auto stretch = [&projector](const SegmentWithPoints& s) {
    const Eigen::Vector3d& along = projector.plane(s.segment.stripe).along;
    double lo = 1e30, hi = -1e30;
    for (const Eigen::Vector3d& p : s.points) {
      const double v = along.dot(p - projector.centre());
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    return std::pair{lo, hi};
  };
  std::vector<stereo::TruthPair> pairs;
  for (const SegmentWithPoints& l : left) {
    const auto [l_lo, l_hi] = stretch(l);
    for (const SegmentWithPoints& r : right) {
      if (r.segment.stripe != l.segment.stripe || r.segment.object != l.segment.object) continue;
      const auto [r_lo, r_hi] = stretch(r);
      const double overlap = std::min(l_hi, r_hi) - std::max(l_lo, r_lo);
      const double shorter = std::min(l_hi - l_lo, r_hi - r_lo);
      if (overlap > 0.0 && overlap >= min_overlap * shorter) {
        pairs.push_back({l.segment.id, r.segment.id});
      }
    }
  }
  return pairs;
}

}  // namespace synth
