// Euclidean clustering on a hash grid with union-find, then a footprint rectangle per cluster.
#include "stereo/segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

namespace stereo {
namespace {

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void Join(int a, int b) {
    a = Find(a), b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

std::int64_t CellKey(int x, int y, int z) {
  return (static_cast<std::int64_t>(x) * 73856093) ^ (static_cast<std::int64_t>(y) * 19349663) ^
         (static_cast<std::int64_t>(z) * 83492791);
}

}  // namespace

Expected<void> SegmentationOptions::Validate() const {
  if (!std::isfinite(table_z)) return Unexpected("table_z must be finite");
  if (!(above_table_m >= 0.0 && above_table_m < 1.0))
    return Unexpected("above_table_m must be in [0, 1) metres");
  if (!(cluster_radius_m > 0.0 && cluster_radius_m < 1.0))
    return Unexpected("cluster_radius_m must be in (0, 1) metres");
  if (!(max_range_m > 0.0)) return Unexpected("max_range_m must be > 0");
  if (min_points < 1) return Unexpected("min_points must be at least 1");
  return {};
}

Expected<Segmentation> SegmentObjects(std::span<const StripePolyline> polylines,
                                      const SegmentationOptions& options) {
  if (auto valid = options.Validate(); !valid) return valid.error();
  Segmentation out;
  // The points above the table, with the polyline neighbour each may be joined to.
  std::vector<Eigen::Vector3d> points;
  std::vector<int> input_index;  // position in the flat input order
  std::vector<int> previous;     // index in `points` of the previous point of the same polyline
  int flat = 0;
  for (const StripePolyline& polyline : polylines) {
    int last = -1;
    for (const Eigen::Vector3d& p : polyline.points) {
      const int here = flat++;
      if (!p.allFinite() || p.norm() > options.max_range_m) {
        ++out.outliers;
        last = -1;
        continue;
      }
      if (p.z() < options.table_z + options.above_table_m) {
        ++out.table_points;
        last = -1;
        continue;
      }
      points.push_back(p);
      input_index.push_back(here);
      previous.push_back(last);
      last = static_cast<int>(points.size()) - 1;
    }
  }
  out.labels.assign(flat, -1);
  const int n = static_cast<int>(points.size());
  UnionFind sets(n);
  const double r = options.cluster_radius_m, r2 = r * r;
  auto cell = [r](double v) { return static_cast<int>(std::floor(v / r)); };
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  grid.reserve(n);
  for (int i = 0; i < n; ++i) {
    grid[CellKey(cell(points[i].x()), cell(points[i].y()), cell(points[i].z()))].push_back(i);
  }
  for (int i = 0; i < n; ++i) {
    if (previous[i] >= 0 && (points[i] - points[previous[i]]).squaredNorm() < r2) {
      sets.Join(i, previous[i]);
    }
    const int cx = cell(points[i].x()), cy = cell(points[i].y()), cz = cell(points[i].z());
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(CellKey(cx + dx, cy + dy, cz + dz));
          if (it == grid.end()) continue;
          for (const int j : it->second) {
            if (j > i && (points[i] - points[j]).squaredNorm() < r2) sets.Join(i, j);
          }
        }
      }
    }
  }
  std::unordered_map<int, std::vector<int>> clusters;
  for (int i = 0; i < n; ++i) clusters[sets.Find(i)].push_back(i);
  std::vector<std::vector<int>> kept;
  for (auto& [root, members] : clusters) {
    if (static_cast<int>(members.size()) >= options.min_points) kept.push_back(std::move(members));
  }
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  for (const std::vector<int>& members : kept) {
    Blob blob;
    blob.id = static_cast<int>(out.blobs.size());
    blob.points = static_cast<int>(members.size());
    std::vector<cv::Point2f> footprint;
    double top = options.table_z;
    for (const int i : members) {
      footprint.emplace_back(static_cast<float>(points[i].x()), static_cast<float>(points[i].y()));
      top = std::max(top, points[i].z());
      out.labels[input_index[i]] = blob.id;
    }
    const cv::RotatedRect rect = cv::minAreaRect(footprint);
    // OpenCV's angle is in degrees; the rectangle's own x runs along `width`. Bring the yaw into
    // (-pi/2, pi/2] (a box looks the same turned by pi).
    double yaw = rect.angle * std::numbers::pi / 180.0;
    double sx = rect.size.width, sy = rect.size.height;
    while (yaw > std::numbers::pi / 2) yaw -= std::numbers::pi;
    while (yaw <= -std::numbers::pi / 2) yaw += std::numbers::pi;
    blob.height = top - options.table_z;
    blob.yaw = yaw;
    blob.size = {sx, sy, blob.height};
    blob.centroid = {rect.center.x, rect.center.y, options.table_z + blob.height / 2};
    std::vector<cv::Point2f> hull;
    cv::convexHull(footprint, hull);
    for (const auto& h : hull) blob.footprint_hull.emplace_back(h.x, h.y);
    out.blobs.push_back(std::move(blob));
  }
  return out;
}

}  // namespace stereo
