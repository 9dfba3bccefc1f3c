// Euclidean clustering on a sorted grid with union-find, then a footprint rectangle per cluster.
#include "stereo/segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

// A grid cell's integer coordinates packed into one sortable key (21 bits each: the points lie
// within max_range_m of the origin, a few hundred cells either way).
std::int64_t CellKey(std::int64_t x, std::int64_t y, std::int64_t z) {
  constexpr std::int64_t kOffset = 1 << 20;
  return ((x + kOffset) << 42) | ((y + kOffset) << 21) | (z + kOffset);
}

// Euclidean clustering of `points` (two points closer than r are one cluster; `previous[i]`, when
// >= 0, is a point i may also be joined to directly) on a grid of cells of side r / sqrt(3),
// whose points all lie within r of each other and so are joined without a test. Two neighbouring
// cells (within two cells, boxes closer than r) are compared point by point only while they are
// still in different clusters, so that a dense surface costs a few tests per cell rather than per
// point pair. Cells are found through a dense index over the points' bounding box (a sorted key
// list when the box is too large). Returns, for each point, its cluster's representative.
std::vector<int> Cluster(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<int>& previous, double r) {
  const int n = static_cast<int>(points.size());
  if (n == 0) return {};
  const double side = r / std::sqrt(3.0), r2 = r * r;
  std::vector<Eigen::Vector3i> at(n);
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  for (int i = 0; i < n; ++i) {
    at[i] = (points[i] / side).array().floor().cast<int>();
    lo = lo.cwiseMin(at[i]);
    hi = hi.cwiseMax(at[i]);
  }
  // Cells in key order: points sorted by packed cell coordinates.
  std::vector<std::pair<std::int64_t, int>> order(n);
  for (int i = 0; i < n; ++i) order[i] = {CellKey(at[i].x(), at[i].y(), at[i].z()), i};
  std::sort(order.begin(), order.end());
  std::vector<int> begin, cell_of(n);
  std::vector<std::int64_t> keys;
  for (int k = 0; k < n; ++k) {
    if (k == 0 || order[k].first != order[k - 1].first) {
      begin.push_back(k);
      keys.push_back(order[k].first);
    }
    cell_of[order[k].second] = static_cast<int>(keys.size()) - 1;
  }
  const int cells = static_cast<int>(keys.size());
  begin.push_back(n);
  // The dense index: 2 cells of padding on every side so that neighbours need no bounds test.
  const Eigen::Vector3i dims = (hi - lo).array() + 5;
  const std::int64_t volume = std::int64_t{dims.x()} * dims.y() * dims.z();
  std::vector<int> dense;
  if (volume <= (std::int64_t{1} << 21)) {
    dense.assign(static_cast<std::size_t>(volume), -1);
    for (int c = 0; c < cells; ++c) {
      const Eigen::Vector3i g = at[order[begin[c]].second] - lo + Eigen::Vector3i::Constant(2);
      dense[(std::int64_t{g.x()} * dims.y() + g.y()) * dims.z() + g.z()] = c;
    }
  }
  auto find_cell = [&](const Eigen::Vector3i& g) {
    if (!dense.empty()) {
      const Eigen::Vector3i d = g - lo + Eigen::Vector3i::Constant(2);
      return dense[(std::int64_t{d.x()} * dims.y() + d.y()) * dims.z() + d.z()];
    }
    const std::int64_t key = CellKey(g.x(), g.y(), g.z());
    const auto it = std::lower_bound(keys.begin(), keys.end(), key);
    return it != keys.end() && *it == key ? static_cast<int>(it - keys.begin()) : -1;
  };
  UnionFind sets(cells);
  for (int i = 0; i < n; ++i) {
    if (previous[i] >= 0 && (points[i] - points[previous[i]]).squaredNorm() < r2) {
      sets.Join(cell_of[i], cell_of[previous[i]]);
    }
  }
  // Neighbour offsets: the later half of the 5 x 5 x 5 block whose boxes come within r.
  std::vector<Eigen::Vector3i> offsets;
  for (int dx = -2; dx <= 2; ++dx) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dz = -2; dz <= 2; ++dz) {
        if (dx < 0 || (dx == 0 && (dy < 0 || (dy == 0 && dz <= 0)))) continue;
        auto gap = [side](int d) { return std::max(0, std::abs(d) - 1) * side; };
        if (gap(dx) * gap(dx) + gap(dy) * gap(dy) + gap(dz) * gap(dz) < r2) {
          offsets.emplace_back(dx, dy, dz);
        }
      }
    }
  }
  for (int c = 0; c < cells; ++c) {
    const Eigen::Vector3i& here = at[order[begin[c]].second];
    for (const Eigen::Vector3i& offset : offsets) {
      const int other = find_cell(here + offset);
      if (other < 0 || sets.Find(c) == sets.Find(other)) continue;
      bool near = false;
      for (int a = begin[c]; a < begin[c + 1] && !near; ++a) {
        const Eigen::Vector3d& p = points[order[a].second];
        for (int b = begin[other]; b < begin[other + 1]; ++b) {
          if ((p - points[order[b].second]).squaredNorm() < r2) {
            near = true;
            break;
          }
        }
      }
      if (near) sets.Join(c, other);
    }
  }
  std::vector<int> root(n);
  for (int i = 0; i < n; ++i) root[i] = sets.Find(cell_of[i]);
  return root;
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
  const std::vector<int> root = Cluster(points, previous, options.cluster_radius_m);
  std::unordered_map<int, std::vector<int>> clusters;
  for (int i = 0; i < n; ++i) clusters[root[i]].push_back(i);
  std::vector<std::vector<int>> kept;
  for (auto& [representative, members] : clusters) {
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
