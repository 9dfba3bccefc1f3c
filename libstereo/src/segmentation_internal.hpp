// The pieces of 3D segmentation (stereo/segmentation.hpp) shared by its passes: Euclidean
// clustering, a blob from its points, the thin-object pass (segmentation_thin.cpp) and what it
// shares with the ridge passes (segmentation_ridges.cpp).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "stereo/segmentation.hpp"

namespace stereo::segmentation_internal {

// Euclidean clustering of `points` (two points closer than r are one cluster; `previous[i]`, when
// >= 0, is a point i may also be joined to directly) on a grid of cells of side r / sqrt(3),
// whose points all lie within r of each other and so are joined without a test. Two neighbouring
// cells (within two cells, boxes closer than r) are compared point by point only while they are
// still in different clusters, so that a dense surface costs a few tests per cell rather than per
// point pair. Cells come from a dense index over the points' bounding box, the points sorted
// into them by a radix sort (x, then y, then z, then point order); when the box is too large for
// that, from a sorted list of packed cell keys, which orders cells and points the same way.
// Returns, for each point, its cluster's representative. |p| / (r / sqrt(3)) < 2^20.
// With `tangents` (a unit vector per point along its stripe, or zero where it has none), two
// points closer than r are joined only when side by side: the offset from one to the other is at
// most max_along along each one's tangent (SegmentationOptions::cluster_max_along_stripe_m). A
// cell's points are then no longer joined without a test; consecutive points of one polyline are.
std::vector<int> Cluster(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<int>& previous, double r,
                         std::span<const Eigen::Vector3d> tangents = {}, double max_along = 0.0);

// A blob from its points (indices into `points`): the smallest rectangle around the footprint
// (the smallest around its convex hull) gives the yaw and size, the highest point the height.
Blob MakeBlob(const std::vector<Eigen::Vector3d>& points, std::span<const int> members, int id,
              double table_z);

// How many of the n points (x[k], y[k]) lie within `band` of the line through `point` with unit
// `normal`: |normal . (p - point)| <= band. The AVX2 version (segmentation_avx2.cpp, where the
// CPU has it) gives the portable one's count exactly; SelectCountInBand returns the one this
// CPU runs.
int CountInBandPortable(const double* x, const double* y, int n, const Eigen::Vector2d& point,
                        const Eigen::Vector2d& normal, double band);
int CountInBandAvx2(const double* x, const double* y, int n, const Eigen::Vector2d& point,
                    const Eigen::Vector2d& normal, double band);
using CountInBandFunction = int (*)(const double*, const double*, int, const Eigen::Vector2d&,
                                    const Eigen::Vector2d&, double);
CountInBandFunction SelectCountInBand();

// The second pass (see stereo/segmentation.hpp): thin objects among the points the first pass
// left (labels -1), appended to out.blobs (their points labelled) and counted in
// out.thin_objects.
void FindThinObjects(std::span<const StripePolyline> polylines, const SegmentationOptions& options,
                     Segmentation& out);

// Shared by the thin pass and the ridge passes (segmentation_thin.cpp, segmentation_ridges.cpp).

// Whether a point comes within r (in the plane) of a blob's footprint: its convex hull grown by
// r. `lo` and `hi`: the corners of the hull's box.
bool NearFootprint(const Blob& blob, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                   const Eigen::Vector2d& q, double r);

// A thin object's blob from its members (indices into `points`): the centroid is the middle of
// its least-squares line's span, the yaw that line's direction, size.x() its length and size.y()
// its width (see segmentation_thin.cpp).
Blob ThinBlob(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& members, int id,
              double table_z);

// Whether a point comes within r (in the plane) of any of the blobs' footprints.
class BlobClearance {
 public:
  BlobClearance(const std::vector<Blob>& blobs, double r) : blobs_(blobs), r_(r) {
    for (const Blob& blob : blobs_) {
      Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector2d hi = -lo;
      for (const Eigen::Vector2d& v : blob.footprint_hull) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      boxes_.emplace_back(lo, hi);
    }
  }
  bool Near(const Eigen::Vector2d& q) const {
    for (std::size_t b = 0; b < boxes_.size(); ++b) {
      if (NearFootprint(blobs_[b], boxes_[b].first, boxes_[b].second, q, r_)) return true;
    }
    return false;
  }
  bool Near(const Eigen::Vector3d& p) const { return Near(Eigen::Vector2d(p.head<2>())); }

 private:
  std::vector<Blob> blobs_;  // a copy: the caller appends to its own
  double r_;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> boxes_;  // each hull's corners
};

}  // namespace stereo::segmentation_internal
