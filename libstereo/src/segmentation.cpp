// Euclidean clustering on a sorted grid with union-find, then a footprint rectangle per cluster.
#include "stereo/segmentation.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "segmentation_internal.hpp"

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

// Neighbour offsets: the later half of the 5 x 5 x 5 block of cells of side `side` whose boxes
// come within r (58 of them for side r / sqrt(3)).
std::vector<Eigen::Vector3i> NeighbourOffsets(double side, double r2) {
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
  return offsets;
}

}  // namespace

namespace segmentation_internal {

// See segmentation_internal.hpp.
std::vector<int> Cluster(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<int>& previous, double r,
                         std::span<const Eigen::Vector3d> tangents, double max_along) {
  const int n = static_cast<int>(points.size());
  if (n == 0) return {};
  const double side = r / std::sqrt(3.0), r2 = r * r;
  std::vector<Eigen::Vector3i> at(n);
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  for (int i = 0; i < n; ++i) {
    // floor(p / side) without a call per coordinate: |p / side| < 2^20 (Validate).
    for (int k = 0; k < 3; ++k) {
      const double v = points[i][k] / side;
      const int truncated = static_cast<int>(v);
      at[i][k] = truncated - (v < truncated ? 1 : 0);
    }
    lo = lo.cwiseMin(at[i]);
    hi = hi.cwiseMax(at[i]);
  }
  // The dense index: 2 cells of padding on every side so that neighbours need no bounds test.
  const Eigen::Vector3i dims = (hi - lo).array() + 5;
  const std::int64_t volume = std::int64_t{dims.x()} * dims.y() * dims.z();
  const bool use_dense = volume <= (std::int64_t{1} << 21);
  auto dense_index = [&](const Eigen::Vector3i& g) {
    const Eigen::Vector3i d = g - lo + Eigen::Vector3i::Constant(2);
    return (std::int64_t{d.x()} * dims.y() + d.y()) * dims.z() + d.z();
  };

  std::vector<int> sorted(n);  // point indices in cell order
  std::vector<int> begin;      // cell c holds sorted[begin[c] .. begin[c + 1])
  std::vector<int> cell_of(n);
  std::vector<std::int64_t> cell_index;  // each cell's dense index or packed key
  begin.reserve(n);
  cell_index.reserve(n);  // each cell's dense index or packed key
  // Dense path: which cells of the box hold points (one bit each, small enough to stay in the
  // first-level cache), and for those only, the cell number (the rest is never read).
  std::vector<std::uint64_t> occupied;
  std::unique_ptr<int[]> dense;
  if (use_dense) {
    // Points sorted by dense index with two passes of a stable 11-bit radix sort (the index
    // has at most 21 bits), so that points keep their order within a cell.
    std::vector<std::uint32_t> index(n);
    for (int i = 0; i < n; ++i) index[i] = static_cast<std::uint32_t>(dense_index(at[i]));
    std::vector<int> buffer(n);
    for (int i = 0; i < n; ++i) buffer[i] = i;
    for (const int shift : {0, 11}) {
      std::array<int, 2049> bucket{};
      for (int i = 0; i < n; ++i) ++bucket[((index[i] >> shift) & 2047u) + 1];
      for (int b = 0; b < 2048; ++b) bucket[b + 1] += bucket[b];
      for (const int i : buffer) sorted[bucket[(index[i] >> shift) & 2047u]++] = i;
      buffer.swap(sorted);
    }
    sorted.swap(buffer);
    occupied.assign(static_cast<std::size_t>(volume + 63) / 64 + 1, 0);  // + 1: a run's 2nd word
    dense.reset(new int[static_cast<std::size_t>(volume)]);
    for (int k = 0; k < n; ++k) {
      const std::uint32_t v = index[sorted[k]];
      if (k == 0 || v != index[sorted[k - 1]]) {
        dense[v] = static_cast<int>(begin.size());
        occupied[v >> 6] |= std::uint64_t{1} << (v & 63);
        begin.push_back(k);
        cell_index.push_back(v);
      }
      cell_of[sorted[k]] = static_cast<int>(begin.size()) - 1;
    }
  } else {
    std::vector<std::pair<std::int64_t, int>> order(n);
    for (int i = 0; i < n; ++i) order[i] = {CellKey(at[i].x(), at[i].y(), at[i].z()), i};
    std::sort(order.begin(), order.end());
    for (int k = 0; k < n; ++k) {
      if (k == 0 || order[k].first != order[k - 1].first) {
        begin.push_back(k);
        cell_index.push_back(order[k].first);
      }
      sorted[k] = order[k].second;
      cell_of[order[k].second] = static_cast<int>(begin.size()) - 1;
    }
  }
  const int cells = static_cast<int>(begin.size());
  begin.push_back(n);
  const std::vector<Eigen::Vector3i> offsets = NeighbourOffsets(side, r2);
  // The offsets as runs along z (the dense index's fastest axis): for each (dx, dy), the step
  // to its lowest dz and how many consecutive dz follow (at most 5), in the offsets' order.
  struct Run {
    std::int64_t step;
    int length;
  };
  std::vector<Run> runs;
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    const Eigen::Vector3i& o = offsets[k];
    if (k > 0 && o.x() == offsets[k - 1].x() && o.y() == offsets[k - 1].y()) {
      ++runs.back().length;
    } else {
      runs.push_back({(std::int64_t{o.x()} * dims.y() + o.y()) * dims.z() + o.z(), 1});
    }
  }
  auto near = [&](int c, int other) {
    for (int a = begin[c]; a < begin[c + 1]; ++a) {
      const Eigen::Vector3d& p = points[sorted[a]];
      for (int b = begin[other]; b < begin[other + 1]; ++b) {
        if ((p - points[sorted[b]]).squaredNorm() < r2) return true;
      }
    }
    return false;
  };
  // The occupied neighbour cells of a cell, listed without a branch per offset.
  std::vector<int> neighbours(offsets.size());
  auto list_neighbours = [&](int c) {
    int count = 0;
    if (use_dense) {
      for (const Run& run : runs) {
        // The run's occupancy bits, read from the (one or two) words that hold them.
        const std::int64_t v = cell_index[c] + run.step;
        const int shift = static_cast<int>(v & 63);
        std::uint64_t bits = occupied[v >> 6] >> shift;
        if (shift > 64 - run.length) bits |= occupied[(v >> 6) + 1] << (64 - shift);
        for (bits &= (std::uint64_t{1} << run.length) - 1; bits != 0; bits &= bits - 1) {
          neighbours[count++] = dense[v + std::countr_zero(bits)];
        }
      }
      return count;
    }
    for (const Eigen::Vector3i& offset : offsets) {
      const Eigen::Vector3i g = at[sorted[begin[c]]] + offset;
      const std::int64_t key = CellKey(g.x(), g.y(), g.z());
      const auto it = std::lower_bound(cell_index.begin(), cell_index.end(), key);
      if (it != cell_index.end() && *it == key) {
        neighbours[count++] = static_cast<int>(it - cell_index.begin());
      }
    }
    return count;
  };
  if (!tangents.empty()) {
    // Point by point (see the header). A cell's points are in point order, so that a chain of
    // one polyline's consecutive points, all joined already (a cell is narrower than r), is a
    // range of it: a group. Groups are compared while they are apart, and one pair side by side
    // joins them.
    UnionFind joined(n);
    for (int i = 0; i < n; ++i) {
      if (previous[i] >= 0 && (points[i] - points[previous[i]]).squaredNorm() < r2) {
        joined.Join(i, previous[i]);
      }
    }
    // Cell c's groups start at group_begin[cell_group[c]] .. group_begin[cell_group[c + 1] - 1].
    std::vector<int> group_begin;
    std::vector<int> cell_group(static_cast<std::size_t>(cells) + 1);
    group_begin.reserve(static_cast<std::size_t>(cells) + 1);
    for (int c = 0; c < cells; ++c) {
      cell_group[c] = static_cast<int>(group_begin.size());
      for (int k = begin[c]; k < begin[c + 1]; ++k) {
        if (k == begin[c] || previous[sorted[k]] != sorted[k - 1]) group_begin.push_back(k);
      }
    }
    cell_group[cells] = static_cast<int>(group_begin.size());
    group_begin.push_back(n);
    auto side_by_side = [&](int a, int b) {
      const Eigen::Vector3d d = points[b] - points[a];
      return d.squaredNorm() < r2 && std::abs(d.dot(tangents[a])) <= max_along &&
             std::abs(d.dot(tangents[b])) <= max_along;
    };
    auto compare = [&](int g, int h) {
      if (joined.Find(sorted[group_begin[g]]) == joined.Find(sorted[group_begin[h]])) return;
      for (int a = group_begin[g]; a < group_begin[g + 1]; ++a) {
        for (int b = group_begin[h]; b < group_begin[h + 1]; ++b) {
          if (side_by_side(sorted[a], sorted[b])) {
            joined.Join(sorted[a], sorted[b]);
            return;
          }
        }
      }
    };
    for (int c = 0; c < cells; ++c) {
      const int count = list_neighbours(c);
      for (int g = cell_group[c]; g < cell_group[c + 1]; ++g) {
        for (int h = g + 1; h < cell_group[c + 1]; ++h) compare(g, h);
        for (int k = 0; k < count; ++k) {
          const int other = neighbours[k];
          for (int h = cell_group[other]; h < cell_group[other + 1]; ++h) compare(g, h);
        }
      }
    }
    std::vector<int> representative(n);
    for (int i = 0; i < n; ++i) representative[i] = joined.Find(i);
    return representative;
  }
  UnionFind sets(cells);
  for (int i = 0; i < n; ++i) {
    if (previous[i] >= 0 && (points[i] - points[previous[i]]).squaredNorm() < r2) {
      sets.Join(cell_of[i], cell_of[previous[i]]);
    }
  }
  for (int c = 0; c < cells; ++c) {
    int root = sets.Find(c);
    const int count = list_neighbours(c);
    for (int k = 0; k < count; ++k) {
      const int other = neighbours[k];
      if (sets.Find(other) == root) continue;
      if (near(c, other)) {
        sets.Join(c, other);
        root = sets.Find(c);
      }
    }
  }
  std::vector<int> representative(n);
  for (int i = 0; i < n; ++i) representative[i] = sets.Find(cell_of[i]);
  return representative;
}

}  // namespace segmentation_internal

namespace {

// The points that can be vertices of the convex hull (Akl and Toussaint's heuristic): the
// extreme points in eight directions span a convex octagon inside the hull, and no point strictly
// inside it is a vertex. On a blob's footprint that drops most points before the hull's sort.
std::vector<cv::Point2f> HullCandidates(const std::vector<cv::Point2f>& points) {
  if (points.size() < 16) return points;
  // Extremes, counter-clockwise from the lowest: min y, max x - y, max x, max x + y, max y,
  // min x - y, min x, min x + y (scores to maximise).
  std::array<std::size_t, 8> extreme{};
  std::array<float, 8> best;
  best.fill(-std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float x = points[i].x, y = points[i].y;
    const std::array<float, 8> score = {-y, x - y, x, x + y, y, y - x, -x, -x - y};
    for (int k = 0; k < 8; ++k) {
      if (score[k] > best[k]) best[k] = score[k], extreme[k] = i;
    }
  }
  std::vector<cv::Point2d> octagon;
  for (const std::size_t i : extreme) {
    const cv::Point2d p(points[i].x, points[i].y);
    if (octagon.empty() || p != octagon.back()) octagon.push_back(p);
  }
  while (octagon.size() > 1 && octagon.back() == octagon.front()) octagon.pop_back();
  if (octagon.size() < 3) return points;
  // Edge k runs from a_k by (dx_k, dy_k); q is strictly inside when it is left of every edge.
  struct Edge {
    double ax, ay, dx, dy;
  };
  std::array<Edge, 8> edges{};
  const std::size_t sides = octagon.size();
  for (std::size_t k = 0; k < sides; ++k) {
    const cv::Point2d& a = octagon[k];
    const cv::Point2d& b = octagon[(k + 1) % sides];
    edges[k] = {a.x, a.y, b.x - a.x, b.y - a.y};
  }
  auto strictly_inside = [&](const cv::Point2f& q) {
    for (std::size_t k = 0; k < sides; ++k) {
      const Edge& e = edges[k];
      if (e.dx * (q.y - e.ay) - e.dy * (q.x - e.ax) <= 0.0) return false;
    }
    return true;
  };
  std::vector<cv::Point2f> kept;
  for (const cv::Point2f& q : points) {
    if (!strictly_inside(q)) kept.push_back(q);
  }
  return kept;
}

}  // namespace

namespace segmentation_internal {

Blob MakeBlob(const std::vector<Eigen::Vector3d>& points, std::span<const int> members, int id,
              double table_z) {
  Blob blob;
  blob.id = id;
  blob.points = static_cast<int>(members.size());
  std::vector<cv::Point2f> footprint;
  footprint.reserve(members.size());
  double top = table_z;
  for (const int i : members) {
    footprint.emplace_back(static_cast<float>(points[i].x()), static_cast<float>(points[i].y()));
    top = std::max(top, points[i].z());
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(HullCandidates(footprint), hull);
  const cv::RotatedRect rect = cv::minAreaRect(hull);
  // OpenCV's angle is in degrees; the rectangle's own x runs along `width`. Bring the yaw into
  // (-pi/2, pi/2] (a box looks the same turned by pi).
  double yaw = rect.angle * std::numbers::pi / 180.0;
  while (yaw > std::numbers::pi / 2) yaw -= std::numbers::pi;
  while (yaw <= -std::numbers::pi / 2) yaw += std::numbers::pi;
  blob.height = top - table_z;
  blob.yaw = yaw;
  blob.size = {rect.size.width, rect.size.height, blob.height};
  blob.centroid = {rect.center.x, rect.center.y, table_z + blob.height / 2};
  for (const auto& h : hull) blob.footprint_hull.emplace_back(h.x, h.y);
  return blob;
}

}  // namespace segmentation_internal

Expected<void> SegmentationOptions::Validate() const {
  if (!std::isfinite(table_z)) return Unexpected("table_z must be finite");
  if (!(above_table_m >= 0.0 && above_table_m < 1.0))
    return Unexpected("above_table_m must be in [0, 1) metres");
  if (!(cluster_radius_m > 0.0 && cluster_radius_m < 1.0))
    return Unexpected("cluster_radius_m must be in (0, 1) metres");
  if (!(cluster_max_along_stripe_m >= 0.0 && cluster_max_along_stripe_m < 1.0))
    return Unexpected("cluster_max_along_stripe_m must be in [0, 1) metres (0: Euclidean)");
  if (!(max_range_m > 0.0)) return Unexpected("max_range_m must be > 0");
  // Grid cells (side cluster_radius_m / sqrt(3)) are numbered in 21 bits per axis.
  if (!(max_range_m * std::sqrt(3.0) / cluster_radius_m < (1 << 20))) {
    return Unexpected("max_range_m must be less than 2^20 grid cells (cluster_radius_m / sqrt(3))");
  }
  if (min_points < 1) return Unexpected("min_points must be at least 1");
  if (min_points_wide < 1) return Unexpected("min_points_wide must be at least 1");
  if (min_polylines < 1) return Unexpected("min_polylines must be at least 1");
  if (!(min_width_m >= 0.0 && min_width_m < 1.0))
    return Unexpected("min_width_m must be in [0, 1) metres");
  if (!(max_row_step_m >= 0.0 && max_row_step_m < 1.0))
    return Unexpected("max_row_step_m must be in [0, 1) metres (0: keep every point)");
  if (viewpoint && !viewpoint->allFinite()) return Unexpected("viewpoint must be finite");
  if (!(thin_noise_k >= 0.0)) return Unexpected("thin_noise_k must be >= 0");
  if (!(thin_min_height_m >= 0.0 && thin_max_height_m > thin_min_height_m &&
        thin_max_height_m < 1.0)) {
    return Unexpected("thin heights must satisfy 0 <= thin_min_height_m < thin_max_height_m < 1");
  }
  if (thin_end_rows < 0) return Unexpected("thin_end_rows must be >= 0");
  if (!(thin_clearance_m > 0.0 && thin_clearance_m < 1.0))
    return Unexpected("thin_clearance_m must be in (0, 1) metres");
  if (!(thin_cluster_radius_m > 0.0 && thin_cluster_radius_m < 1.0))
    return Unexpected("thin_cluster_radius_m must be in (0, 1) metres");
  if (!(max_range_m * std::sqrt(3.0) / thin_cluster_radius_m < (1 << 20))) {
    return Unexpected("max_range_m must be less than 2^20 grid cells (thin_cluster_radius_m)");
  }
  if (thin_min_points < 1) return Unexpected("thin_min_points must be at least 1");
  if (thin_min_polylines < 1) return Unexpected("thin_min_polylines must be at least 1");
  if (!(thin_max_polyline_share > 0.0 && thin_max_polyline_share <= 1.0))
    return Unexpected("thin_max_polyline_share must be in (0, 1]");
  if (!(thin_min_length_m >= 0.0)) return Unexpected("thin_min_length_m must be >= 0");
  if (!(thin_whole_polyline_share > 0.0 && thin_whole_polyline_share <= 1.0))
    return Unexpected("thin_whole_polyline_share must be in (0, 1]");
  if (!(thin_line_band_m > 0.0 && thin_line_band_m < 1.0))
    return Unexpected("thin_line_band_m must be in (0, 1) metres");
  if (!(thin_max_typical_height_m > 0.0 && thin_max_typical_height_m < 1.0))
    return Unexpected("thin_max_typical_height_m must be in (0, 1) metres");
  if (!(ridge_min_height_m >= 0.0 && ridge_max_height_m > ridge_min_height_m &&
        ridge_max_height_m < 1.0)) {
    return Unexpected(
        "ridge heights must satisfy 0 <= ridge_min_height_m < ridge_max_height_m < 1");
  }
  if (ridge_min_points < 2) return Unexpected("ridge_min_points must be at least 2");
  if (!(ridge_min_share >= 0.0 && ridge_min_share <= 1.0))
    return Unexpected("ridge_min_share must be in [0, 1]");
  if (!(ridge_min_length_m >= 0.0)) return Unexpected("ridge_min_length_m must be >= 0");
  if (!(ridge_join_gap_m >= 0.0 && ridge_join_gap_m < 1.0))
    return Unexpected("ridge_join_gap_m must be in [0, 1) metres");
  return {};
}

Expected<Segmentation> SegmentObjects(std::span<const StripePolyline> polylines,
                                      const SegmentationOptions& options) {
  using segmentation_internal::Cluster;
  using segmentation_internal::MakeBlob;
  if (auto valid = options.Validate(); !valid) return valid.error();
  Segmentation out;
  // The points above the table, with the polyline neighbour each may be joined to.
  std::vector<Eigen::Vector3d> points;
  std::vector<int> input_index;  // position in the flat input order
  std::vector<int> polyline_of;  // the polyline it comes from
  std::vector<int> previous;     // index in `points` of the previous point of the same polyline
  std::size_t total = 0;
  for (const StripePolyline& polyline : polylines) total += polyline.points.size();
  points.reserve(total);
  input_index.reserve(total);
  previous.reserve(total);
  // A point is an outlier unless |p|^2 <= max_range^2 (which NaN and infinity fail).
  const double range2 = options.max_range_m * options.max_range_m;
  const double table_top = options.table_z + options.above_table_m;
  const double step2 = options.max_row_step_m * options.max_row_step_m;
  int flat = 0;
  for (const StripePolyline& polyline : polylines) {
    int last = -1;
    const std::span<const Eigen::Vector3d> row = polyline.points;
    for (std::size_t j = 0; j < row.size(); ++j) {
      const Eigen::Vector3d& p = row[j];
      const int here = flat++;
      if (!(p.squaredNorm() <= range2)) {
        ++out.outliers;
        last = -1;
        continue;
      }
      // A jump: far from the rows on both sides (or the one side there is).
      if (step2 > 0.0 && row.size() > 1 && (j == 0 || (p - row[j - 1]).squaredNorm() > step2) &&
          (j + 1 == row.size() || (p - row[j + 1]).squaredNorm() > step2)) {
        ++out.jump_points;
        last = -1;
        continue;
      }
      if (p.z() < table_top) {
        ++out.table_points;
        last = -1;
        continue;
      }
      points.push_back(p);
      input_index.push_back(here);
      polyline_of.push_back(static_cast<int>(&polyline - polylines.data()));
      previous.push_back(last);
      last = static_cast<int>(points.size()) - 1;
    }
  }
  out.labels.assign(flat, -1);
  const int n = static_cast<int>(points.size());
  std::vector<Eigen::Vector3d> tangents;
  if (options.cluster_max_along_stripe_m > 0.0) {
    // Each point's direction along its polyline: to the point two rows on from the point two
    // rows back (fewer at a break).
    std::vector<int> next(n, -1);
    for (int i = 0; i < n; ++i) {
      if (previous[i] >= 0) next[previous[i]] = i;
    }
    tangents.assign(n, Eigen::Vector3d::Zero());
    for (int i = 0; i < n; ++i) {
      int back = i, on = i;
      for (int k = 0; k < 2 && previous[back] >= 0; ++k) back = previous[back];
      for (int k = 0; k < 2 && next[on] >= 0; ++k) on = next[on];
      const Eigen::Vector3d d = points[on] - points[back];
      const double length = d.norm();
      if (length > 0.0) tangents[i] = d / length;
    }
  }
  const std::vector<int> root = Cluster(points, previous, options.cluster_radius_m, tangents,
                                        options.cluster_max_along_stripe_m);
  // Members of each cluster, by representative (a cell or point number below n), in point order: a
  // counting sort into one list.
  std::vector<int> first(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i) ++first[root[i] + 1];
  for (int c = 0; c < n; ++c) first[c + 1] += first[c];
  std::vector<int> member(n), fill(first.begin(), first.end() - 1);
  for (int i = 0; i < n; ++i) member[fill[root[i]]++] = i;
  std::vector<std::span<const int>> kept;
  for (int c = 0; c < n; ++c) {
    const std::span<const int> members(member.data() + first[c],
                                       static_cast<std::size_t>(first[c + 1] - first[c]));
    // Members of one polyline are consecutive: count the changes of polyline.
    int from = 1;
    for (std::size_t k = 1; k < members.size() && from < options.min_polylines; ++k) {
      from += polyline_of[members[k]] != polyline_of[members[k - 1]] ? 1 : 0;
    }
    if (from < options.min_polylines) continue;
    if (static_cast<int>(members.size()) >= options.min_points) {
      kept.push_back(members);
    } else if (static_cast<int>(members.size()) >= options.min_points_wide) {
      const Blob small = MakeBlob(points, members, 0, options.table_z);
      if (std::min(small.size.x(), small.size.y()) >= options.min_width_m) kept.push_back(members);
    }
  }
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  for (const std::span<const int> members : kept) {
    const int id = static_cast<int>(out.blobs.size());
    for (const int i : members) out.labels[input_index[i]] = id;
    out.blobs.push_back(MakeBlob(points, members, id, options.table_z));
  }
  if (options.find_thin_objects) segmentation_internal::FindThinObjects(polylines, options, out);
  return out;
}

}  // namespace stereo
