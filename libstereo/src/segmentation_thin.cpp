// The thin-object pass of 3D segmentation (see stereo/segmentation.hpp): table noise by range,
// raised points, clusters, their best line, and the tests a thin object passes; and the helpers
// it shares with the ridge passes (segmentation_ridges.cpp).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "segmentation_internal.hpp"

namespace stereo::segmentation_internal {
namespace {

// The table's noise, sigma = 1.4826 MAD of the table points' heights, in bands of 10 cm of
// range from the viewpoint (one band without it). Median and MAD come from a histogram of each
// band's heights (bins of 0.05 mm over +-above_table_m). Bands with too few points take the
// nearest measured band's value; none measured: empty.
class TableNoise {
 public:
  static constexpr double kBand = 0.10;  // metres
  static constexpr double kBin = 5e-5;   // metres
  static constexpr int kMinPoints = 50;

  explicit TableNoise(const SegmentationOptions& options)
      : options_(options),
        bands_(options.viewpoint ? static_cast<int>(options.max_range_m * 2 / kBand) + 1 : 1),
        bins_(2 * static_cast<int>(std::ceil(options.above_table_m / kBin)) + 1),
        lowest_(-(bins_ / 2) * kBin - 0.5 * kBin),
        histogram_(static_cast<std::size_t>(bands_) * bins_, 0),
        count_(bands_, 0) {}

  // A table point at height h (|h| < above_table_m).
  void Add(const Eigen::Vector3d& p, double h) {
    const int band = Band(p);
    if (band < 0 || band >= bands_) return;
    const int bin = std::clamp(static_cast<int>((h - lowest_) / kBin), 0, bins_ - 1);
    ++histogram_[static_cast<std::size_t>(band) * bins_ + bin];
    ++count_[band];
  }

  // After the last Add: each band's sigma.
  void Finish() {
    const int bands = bands_, bins = bins_;
    const std::vector<int>& count = count_;
    const std::vector<int>& histogram = histogram_;
    sigma_.assign(bands, -1.0);
    for (int b = 0; b < bands; ++b) {
      if (count[b] < kMinPoints) continue;
      const int* hist = histogram.data() + static_cast<std::size_t>(b) * bins;
      // The median's bin, then the smallest distance (in bins) from it holding half the points.
      int median = 0;
      for (int seen = hist[0]; 2 * seen < count[b]; seen += hist[++median]) {
      }
      int distance = 0;
      for (int seen = hist[median]; 2 * seen < count[b];) {
        ++distance;
        if (median - distance >= 0) seen += hist[median - distance];
        if (median + distance < bins) seen += hist[median + distance];
      }
      sigma_[b] = 1.4826 * std::max(distance, 1) * kBin;
    }
    // Unmeasured bands: the nearest measured one (the lower on a tie).
    const std::vector<double> measured = sigma_;
    for (int b = 0; b < bands; ++b) {
      for (int d = 1; sigma_[b] < 0.0 && d < bands; ++d) {
        if (b - d >= 0 && measured[b - d] >= 0.0) {
          sigma_[b] = measured[b - d];
        } else if (b + d < bands && measured[b + d] >= 0.0) {
          sigma_[b] = measured[b + d];
        }
      }
    }
  }
  bool empty() const { return sigma_.empty() || sigma_[0] < 0.0; }
  double Sigma(const Eigen::Vector3d& p) const {
    const int band = std::clamp(Band(p), 0, static_cast<int>(sigma_.size()) - 1);
    return sigma_[band];
  }

 private:
  int Band(const Eigen::Vector3d& p) const {
    return options_.viewpoint ? static_cast<int>((p - *options_.viewpoint).norm() / kBand) : 0;
  }
  const SegmentationOptions& options_;
  int bands_, bins_;
  double lowest_;  // the lower edge of bin 0
  std::vector<int> histogram_, count_;
  std::vector<double> sigma_;
};

// The members of a cluster of raised points that lie along one line: of the lines through two
// crossing centres (the mean of one polyline's members), the one with the most members within
// `band` of it (the first on a tie). A thin object lying on the table is straight; the foot of a
// nearby object, or a stripe running down a slope next to it, is off its line.
std::vector<int> AlongBestLine(const std::vector<Eigen::Vector3d>& raised,
                               const std::vector<int>& polyline_of, const std::vector<int>& members,
                               double band) {
  std::vector<Eigen::Vector2d> centres;
  for (std::size_t k = 0, start = 0; k < members.size(); ++k) {
    if (k + 1 == members.size() || polyline_of[members[k + 1]] != polyline_of[members[k]]) {
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (std::size_t j = start; j <= k; ++j) sum += raised[members[j]].head<2>();
      centres.push_back(sum / static_cast<double>(k + 1 - start));
      start = k + 1;
    }
  }
  // Every line through two centres, counted over the members laid out in two arrays (the count
  // is O(centres^2 members): a cluster of raised table points in clutter has 100 centres and 700
  // members, and the count is then most of the frame's segmentation).
  std::vector<double> xs(members.size()), ys(members.size());
  for (std::size_t k = 0; k < members.size(); ++k) {
    xs[k] = raised[members[k]].x(), ys[k] = raised[members[k]].y();
  }
  static const CountInBandFunction count_in_band = SelectCountInBand();
  const int m = static_cast<int>(members.size());
  int best_count = 0;
  Eigen::Vector2d best_point = Eigen::Vector2d::Zero(), best_normal = Eigen::Vector2d::Zero();
  for (std::size_t a = 0; a < centres.size(); ++a) {
    for (std::size_t b = a + 1; b < centres.size(); ++b) {
      const Eigen::Vector2d direction = centres[b] - centres[a];
      const double length = direction.norm();
      if (!(length > band)) continue;
      const Eigen::Vector2d normal(-direction.y() / length, direction.x() / length);
      const int count = count_in_band(xs.data(), ys.data(), m, centres[a], normal, band);
      if (count > best_count) best_count = count, best_point = centres[a], best_normal = normal;
    }
  }
  std::vector<int> along;
  along.reserve(static_cast<std::size_t>(best_count));
  for (const int i : members) {
    if (best_count > 0 && std::abs(best_normal.dot(raised[i].head<2>() - best_point)) <= band) {
      along.push_back(i);
    }
  }
  return along;
}

}  // namespace

// Whether a point comes within r (in the plane) of a blob's footprint: its convex hull grown by
// r. `lo` and `hi`: the corners of the hull's box.
bool NearFootprint(const Blob& blob, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                   const Eigen::Vector2d& q, double r) {
  const std::vector<Eigen::Vector2d>& hull = blob.footprint_hull;
  if (hull.empty()) return false;
  if ((q.array() < lo.array() - r).any() || (q.array() > hi.array() + r).any()) return false;
  // Inside: on the same side of every edge (OpenCV's hull runs one way round).
  bool inside = hull.size() >= 3;
  double first_side = 0.0;
  for (std::size_t k = 0; k < hull.size(); ++k) {
    const Eigen::Vector2d& a = hull[k];
    const Eigen::Vector2d edge = hull[(k + 1) % hull.size()] - a, to_q = q - a;
    const double length2 = edge.squaredNorm();
    const double t = length2 > 0.0 ? std::clamp(to_q.dot(edge) / length2, 0.0, 1.0) : 0.0;
    if ((to_q - t * edge).squaredNorm() < r * r) return true;
    const double side = edge.x() * to_q.y() - edge.y() * to_q.x();
    if (k == 0) first_side = side;
    if (side == 0.0 || (side > 0.0) != (first_side > 0.0)) inside = false;
  }
  return inside;
}

// A thin object's blob from its members (indices into `points`): the footprint rectangle's
// centre would follow the few extreme points across a thin object; its axis through the points'
// mean (the least-squares line), from end to end, is steadier: the centroid is the middle of
// that span, the yaw its direction, size.x() its length and size.y() its width.
Blob ThinBlob(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& members, int id,
              double table_z) {
  const int count = static_cast<int>(members.size());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const int i : members) mean += points[i].head<2>();
  mean /= count;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const int i : members) {
    const Eigen::Vector2d d = points[i].head<2>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
  const Eigen::Vector2d axis = eigen.eigenvectors().col(1);
  const Eigen::Vector2d normal(-axis.y(), axis.x());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  double across_lo = lo, across_hi = -lo;
  for (const int i : members) {
    const double t = axis.dot(points[i].head<2>() - mean);
    const double u = normal.dot(points[i].head<2>() - mean);
    lo = std::min(lo, t), hi = std::max(hi, t);
    across_lo = std::min(across_lo, u), across_hi = std::max(across_hi, u);
  }
  Blob blob = MakeBlob(points, members, id, table_z);
  blob.centroid.head<2>() = mean + axis * (0.5 * (lo + hi));
  double yaw = std::atan2(axis.y(), axis.x());
  if (yaw > std::numbers::pi / 2) yaw -= std::numbers::pi;
  if (yaw <= -std::numbers::pi / 2) yaw += std::numbers::pi;
  blob.yaw = yaw;
  blob.size.head<2>() = Eigen::Vector2d(hi - lo, across_hi - across_lo);
  return blob;
}

void FindThinObjects(std::span<const StripePolyline> polylines, const SegmentationOptions& options,
                     Segmentation& out) {
  // One pass: every other table point into the noise's histograms, and the points that may be
  // raised (between the two heights, not near a polyline's end, in range, no blob's) kept.
  TableNoise noise(options);
  std::vector<Eigen::Vector3d> raised;
  std::vector<int> raised_index, raised_polyline;
  const double range2 = options.max_range_m * options.max_range_m;
  std::size_t flat = 0;
  for (std::size_t l = 0; l < polylines.size(); ++l) {
    const std::vector<Eigen::Vector3d>& line = polylines[l].points;
    const int length = static_cast<int>(line.size());
    for (int k = 0; k < length; ++k, ++flat) {
      if (out.labels[flat] >= 0) continue;
      const Eigen::Vector3d& p = line[k];
      const double h = p.z() - options.table_z;
      if (std::abs(h) < options.above_table_m && (flat & 1) == 0) noise.Add(p, h);
      if (h > options.thin_min_height_m && h < options.thin_max_height_m &&
          k >= options.thin_end_rows && k < length - options.thin_end_rows &&
          p.squaredNorm() <= range2) {
        raised.push_back(p);
        raised_index.push_back(static_cast<int>(flat));
        raised_polyline.push_back(static_cast<int>(l));
      }
    }
  }
  noise.Finish();
  if (noise.empty()) return;  // too little table to measure its noise
  // Raised: above k sigma of the table's noise there, and not near a blob's footprint (its foot).
  const BlobClearance clearance(out.blobs, options.thin_clearance_m);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < raised.size(); ++i) {
    const Eigen::Vector3d& p = raised[i];
    if (p.z() - options.table_z > options.thin_noise_k * noise.Sigma(p) && !clearance.Near(p)) {
      raised[kept] = p, raised_index[kept] = raised_index[i],
      raised_polyline[kept] = raised_polyline[i];
      ++kept;
    }
  }
  raised.resize(kept), raised_index.resize(kept), raised_polyline.resize(kept);
  const int n = static_cast<int>(raised.size());
  if (n < options.thin_min_points) return;
  const std::vector<int> root =
      Cluster(raised, std::vector<int>(n, -1), options.thin_cluster_radius_m);
  std::vector<std::vector<int>> clusters(n);
  for (int i = 0; i < n; ++i) clusters[root[i]].push_back(i);
  for (const std::vector<int>& cluster : clusters) {
    if (static_cast<int>(cluster.size()) < options.thin_min_points) continue;
    const std::vector<int> members =
        AlongBestLine(raised, raised_polyline, cluster, options.thin_line_band_m);
    const int count = static_cast<int>(members.size());
    if (count < options.thin_min_points) continue;
    // Stripes crossing it: members of one polyline are consecutive in `raised`.
    int polylines_crossing = 0, run = 0, longest_run = 0, longest_polyline = -1;
    for (int k = 0; k < count; ++k) {
      const bool same = k > 0 && raised_polyline[members[k]] == raised_polyline[members[k - 1]];
      run = same ? run + 1 : 1;
      if (!same) ++polylines_crossing;
      if (run > longest_run) longest_run = run, longest_polyline = raised_polyline[members[k]];
    }
    // Or one stripe lies along it: a polyline of its own (the stripe jumps onto the object and
    // off it again) whose inner points are nearly all raised.
    const int inner =
        static_cast<int>(polylines[longest_polyline].points.size()) - 2 * options.thin_end_rows;
    const bool along_one_stripe = longest_run >= options.thin_whole_polyline_share * inner;
    if (!along_one_stripe && (polylines_crossing < options.thin_min_polylines ||
                              longest_run > options.thin_max_polyline_share * count)) {
      continue;
    }
    // No higher than it is thick: the 80th percentile of its points' heights.
    std::vector<double> heights;
    heights.reserve(members.size());
    for (const int i : members) heights.push_back(raised[i].z() - options.table_z);
    const auto typical = heights.begin() + (heights.size() * 8) / 10;
    std::nth_element(heights.begin(), typical, heights.end());
    if (*typical > options.thin_max_typical_height_m) continue;
    const Blob blob =
        ThinBlob(raised, members, static_cast<int>(out.blobs.size()), options.table_z);
    if (blob.size.x() < options.thin_min_length_m) continue;
    for (const int i : members) out.labels[raised_index[i]] = blob.id;
    out.blobs.push_back(blob);
    ++out.thin_objects;
  }
}

int CountInBandPortable(const double* x, const double* y, int n, const Eigen::Vector2d& point,
                        const Eigen::Vector2d& normal, double band) {
  int count = 0;
  for (int k = 0; k < n; ++k) {
    const double v = normal.x() * (x[k] - point.x()) + normal.y() * (y[k] - point.y());
    count += std::abs(v) <= band ? 1 : 0;
  }
  return count;
}

CountInBandFunction SelectCountInBand() {
#if defined(HMI_STRIPE_SCAN_AVX2)
  if (__builtin_cpu_supports("avx2")) return &CountInBandAvx2;
#endif
  return &CountInBandPortable;
}

}  // namespace stereo::segmentation_internal
