// The ridge passes of 3D segmentation (see stereo/segmentation.hpp): thin objects from the
// ambient images' triangulated ridges (AddRidgeObjects) and from the left ambient image's cross
// ridges and the stripe points on them (AddCrossRidgeObjects).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "segmentation_internal.hpp"

namespace stereo::segmentation_internal {
namespace {

// A thin object put together from pieces along one line: its members (indices into the points)
// and the blob fitted to them (ThinBlob; id 0).
struct LineObject {
  std::vector<int> members;
  Blob blob;
};

// Pieces of thin objects (indices into `points`), longest first; a piece whose points do not all
// lie within thin_line_band_m of its own line is dropped, and a piece on an object's line (every
// point within the band) whose span comes within ridge_join_gap_m of the object's joins it, and
// every other object it so fits.
std::vector<LineObject> JoinLinePieces(const std::vector<Eigen::Vector3d>& points,
                                       std::vector<std::vector<int>> pieces,
                                       const SegmentationOptions& options) {
  std::stable_sort(pieces.begin(), pieces.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  std::vector<LineObject> objects;
  for (std::vector<int>& piece : pieces) {
    const Blob line = ThinBlob(points, piece, 0, options.table_z);
    const Eigen::Vector2d axis(std::cos(line.yaw), std::sin(line.yaw));
    const Eigen::Vector2d normal(-axis.y(), axis.x());
    bool straight = true;
    for (const int i : piece) {
      straight = straight && std::abs(normal.dot(points[i].head<2>() - line.centroid.head<2>())) <=
                                 options.thin_line_band_m;
    }
    if (!straight) continue;
    // Every object the piece fits: it joins them all (a piece between two pieces of one straw,
    // farther apart than the gap, bridges them).
    std::vector<std::size_t> fits;
    for (std::size_t o = 0; o < objects.size(); ++o) {
      const Blob& f = objects[o].blob;
      const Eigen::Vector2d f_axis(std::cos(f.yaw), std::sin(f.yaw));
      const Eigen::Vector2d f_normal(-f_axis.y(), f_axis.x());
      bool on_line = true;
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const int i : piece) {
        const Eigen::Vector2d d = points[i].head<2>() - f.centroid.head<2>();
        on_line = on_line && std::abs(f_normal.dot(d)) <= options.thin_line_band_m;
        lo = std::min(lo, f_axis.dot(d)), hi = std::max(hi, f_axis.dot(d));
      }
      const double half = 0.5 * f.size.x();
      const double gap = options.ridge_join_gap_m;
      if (on_line && lo < half + gap && hi > -half - gap) fits.push_back(o);
    }
    if (fits.empty()) {
      objects.push_back({std::move(piece), line});
      continue;
    }
    std::vector<int>& members = objects[fits.front()].members;
    members.insert(members.end(), piece.begin(), piece.end());
    for (std::size_t k = fits.size(); k-- > 1;) {
      std::vector<int>& other = objects[fits[k]].members;
      members.insert(members.end(), other.begin(), other.end());
      objects.erase(objects.begin() + static_cast<std::ptrdiff_t>(fits[k]));
    }
    objects[fits.front()].blob = ThinBlob(points, members, 0, options.table_z);
  }
  return objects;
}

}  // namespace
}  // namespace stereo::segmentation_internal

namespace stereo {

void AddRidgeObjects(std::span<const StripePolyline> ridges, const SegmentationOptions& options,
                     Segmentation& out) {
  using segmentation_internal::BlobClearance;
  using segmentation_internal::JoinLinePieces;
  using segmentation_internal::LineObject;
  // The thin pass's blobs are the last ones; a ridge is kept clear of the others (the solid
  // blobs) here, and of the thin ones below, by its direction.
  const std::size_t solid =
      out.blobs.size() -
      std::min(out.blobs.size(), static_cast<std::size_t>(std::max(0, out.thin_objects)));
  const BlobClearance clearance(
      std::vector<Blob>(out.blobs.begin(), out.blobs.begin() + static_cast<std::ptrdiff_t>(solid)),
      options.thin_clearance_m);
  auto in_heights = [&](const Eigen::Vector3d& p) {
    const double h = p.z() - options.table_z;
    return h > options.ridge_min_height_m && h < options.ridge_max_height_m;
  };
  // Each ridge's points between the two heights, when enough of them and none near a blob. The
  // share is of the rows from its first such point to its last: a ridge that runs on beyond the
  // object's end, up a neighbour's edge, keeps the rows along the object (tuning sets: a straw
  // whose ridge climbs a can for 19 of its 63 rows).
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<int>> pieces;
  for (const StripePolyline& ridge : ridges) {
    const auto first = std::find_if(ridge.points.begin(), ridge.points.end(), in_heights);
    const auto last = std::find_if(ridge.points.rbegin(), ridge.points.rend(), in_heights);
    if (first == ridge.points.end()) continue;
    const auto span = static_cast<double>(last.base() - first);
    std::vector<int> piece;
    bool clear = true;
    for (auto p = first; p != last.base(); ++p) {
      if (!in_heights(*p)) continue;
      if (clearance.Near(*p)) {
        clear = false;
        break;
      }
      piece.push_back(static_cast<int>(points.size()));
      points.push_back(*p);
    }
    const double needed =
        std::max<double>(options.ridge_min_points, options.ridge_min_share * span);
    if (clear && static_cast<double>(piece.size()) >= needed) pieces.push_back(std::move(piece));
  }
  // Longest first; pieces of one line are one object. A thin blob it comes near along its own
  // line (within 20 degrees) is the same object found by the stripes, and the ridge is dropped; one
  // that runs across it is not a straw's crossings (those lie along it) and gives way to the
  // ridge, whose line is the stronger evidence (tuning sets: a spurious thin object at a ball's
  // foot, at right angles to a straw's ridge, hid the straw).
  const double cos_along = std::cos(20.0 * std::numbers::pi / 180.0);
  std::vector<char> dropped(out.blobs.size(), 0);
  for (LineObject& object : JoinLinePieces(points, std::move(pieces), options)) {
    if (object.blob.size.x() < options.ridge_min_length_m) continue;
    const Blob& line = object.blob;
    const BlobClearance near_line({line}, options.thin_clearance_m);
    const Eigen::Vector2d axis(std::cos(line.yaw), std::sin(line.yaw));
    bool same_object = false;
    std::vector<std::size_t> across;
    for (std::size_t b = solid; b < dropped.size(); ++b) {
      if (dropped[b]) continue;
      const Blob& thin = out.blobs[b];
      bool near = near_line.Near(thin.centroid);
      for (const Eigen::Vector2d& v : thin.footprint_hull) near = near || near_line.Near(v);
      if (!near) continue;
      const Eigen::Vector2d thin_axis(std::cos(thin.yaw), std::sin(thin.yaw));
      if (std::abs(axis.dot(thin_axis)) >= cos_along) {
        same_object = true;
      } else {
        across.push_back(b);
      }
    }
    if (same_object) continue;
    for (const std::size_t b : across) dropped[b] = 1;
    Blob blob = std::move(object.blob);
    blob.id = static_cast<int>(out.blobs.size());
    out.blobs.push_back(std::move(blob));
    ++out.thin_objects;
    ++out.ridge_objects;
  }
  // The thin blobs that gave way: their points are no blob's, and the blobs after them move up.
  if (std::find(dropped.begin(), dropped.end(), 1) == dropped.end()) return;
  std::vector<int> renumber(out.blobs.size(), -1);
  std::vector<Blob> kept;
  kept.reserve(out.blobs.size());
  for (std::size_t b = 0; b < out.blobs.size(); ++b) {
    if (b < dropped.size() && dropped[b]) {
      --out.thin_objects;
      continue;
    }
    renumber[b] = static_cast<int>(kept.size());
    kept.push_back(std::move(out.blobs[b]));
    kept.back().id = renumber[b];
  }
  for (int& label : out.labels) {
    if (label >= 0) label = renumber[static_cast<std::size_t>(label)];
  }
  out.blobs = std::move(kept);
}

}  // namespace stereo

namespace stereo {

Expected<void> CrossRidgeOptions::Validate() const {
  if (!(min_contrast_dn >= 0.0 && min_contrast_dn < 255.0)) {
    return Error{"cross ridges: min_contrast_dn must be in [0, 255) DN, got " +
                 std::to_string(min_contrast_dn)};
  }
  if (!(max_rows > 0.0 && max_rows <= 20.0)) {
    return Error{"cross ridges: max_rows must be in (0, 20], got " + std::to_string(max_rows)};
  }
  if (min_crossings < 2) {
    return Error{"cross ridges: min_crossings must be at least 2, got " +
                 std::to_string(min_crossings)};
  }
  if (!(min_height_m >= 0.0 && min_height_m < 0.1)) {
    return Error{"cross ridges: min_height_m must be in [0, 0.1) metres, got " +
                 std::to_string(min_height_m)};
  }
  return {};
}

void AddCrossRidgeObjects(std::span<const StripeSegment> cross_ridges,
                          std::span<const StripeSegment> left,
                          std::span<const StripePolyline> polylines, const CrossRidgeOptions& cross,
                          const SegmentationOptions& options, Segmentation& out) {
  using segmentation_internal::BlobClearance;
  using segmentation_internal::JoinLinePieces;
  using segmentation_internal::LineObject;
  if (cross_ridges.empty() || polylines.empty()) return;
  const BlobClearance clearance(out.blobs, options.thin_clearance_m);
  std::vector<std::size_t> first_point(polylines.size() + 1, 0);
  for (std::size_t l = 0; l < polylines.size(); ++l) {
    first_point[l + 1] = first_point[l] + polylines[l].points.size();
  }
  // Per ridge, per polyline crossing it: the stripe points on it in no blob (flat indices) and the
  // one on the row nearest the ridge's centre there, which lies on the object's axis as the left
  // camera sees it (the highest of them strays up to 2.5 rows to either side: 5 to 7 mm off the
  // axis far from the cameras, which broke the line test).
  std::vector<Eigen::Vector3d> axis_points;
  std::vector<std::vector<int>> on_ridge;  // for each axis point, its crossing's points
  std::vector<std::vector<int>> pieces;
  for (const StripeSegment& ridge : cross_ridges) {
    if (ridge.length() == 0) continue;
    const auto [lowest, highest] = std::minmax_element(ridge.x.begin(), ridge.x.end());
    const double y_lo = *lowest - cross.max_rows, y_hi = *highest + cross.max_rows;
    std::vector<Eigen::Vector3d> ridge_axis;
    std::vector<std::vector<int>> ridge_points;
    std::vector<double> heights;
    bool clear = true;
    for (std::size_t l = 0; l < polylines.size() && clear; ++l) {
      const StripePolyline& line = polylines[l];
      const int n = static_cast<int>(line.points.size());
      if (n == 0 || line.y_first > y_hi || line.y_first + n - 1 < y_lo) continue;
      const StripeSegment& segment = left[static_cast<std::size_t>(line.left)];
      std::vector<int> points;
      int axis = -1;
      double axis_rows = 0.0;
      for (int k = std::max(0, static_cast<int>(std::ceil(y_lo)) - line.y_first);
           k < n && line.y_first + k <= y_hi; ++k) {
        const int row = line.y_first + k;
        if (!segment.covers(row)) continue;
        const int column = static_cast<int>(std::lround(segment.x_at(row)));
        if (!ridge.covers(column)) continue;
        const double off = std::abs(row - ridge.x_at(column));
        if (off > cross.max_rows) continue;
        const int flat = static_cast<int>(first_point[l]) + k;
        if (out.labels[static_cast<std::size_t>(flat)] >= 0) continue;
        points.push_back(flat);
        if (axis < 0 || off < axis_rows) axis = k, axis_rows = off;
      }
      if (points.empty()) continue;
      const Eigen::Vector3d& p = line.points[axis];
      clear = !clearance.Near(p);
      ridge_axis.push_back(p);
      ridge_points.push_back(std::move(points));
      heights.push_back(p.z() - options.table_z);
    }
    if (!clear || static_cast<int>(ridge_axis.size()) < cross.min_crossings) continue;
    std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
    const double median = heights[heights.size() / 2];
    if (!(median >= cross.min_height_m && median <= options.ridge_max_height_m)) continue;
    std::vector<int> piece;
    for (std::size_t c = 0; c < ridge_axis.size(); ++c) {
      piece.push_back(static_cast<int>(axis_points.size()));
      axis_points.push_back(ridge_axis[c]);
      on_ridge.push_back(std::move(ridge_points[c]));
    }
    pieces.push_back(std::move(piece));
  }
  for (LineObject& object : JoinLinePieces(axis_points, std::move(pieces), options)) {
    if (object.blob.size.x() < options.ridge_min_length_m) continue;
    Blob blob = std::move(object.blob);
    blob.id = static_cast<int>(out.blobs.size());
    blob.points = 0;
    for (const int t : object.members) {
      for (const int flat : on_ridge[static_cast<std::size_t>(t)]) {
        out.labels[static_cast<std::size_t>(flat)] = blob.id;
        ++blob.points;
      }
    }
    out.blobs.push_back(std::move(blob));
    ++out.thin_objects;
    ++out.cross_ridge_objects;
  }
}

}  // namespace stereo
