// The thin-object pass of 3D segmentation (see stereo/segmentation.hpp): table noise by range,
// raised points, clusters, their best line, and the tests a thin object passes.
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
  bool Near(const Eigen::Vector3d& p) const {
    for (std::size_t b = 0; b < boxes_.size(); ++b) {
      if (NearFootprint(blobs_[b], boxes_[b].first, boxes_[b].second, p.head<2>(), r_)) return true;
    }
    return false;
  }

 private:
  std::vector<Blob> blobs_;  // a copy: the caller appends to its own
  double r_;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> boxes_;  // each hull's corners
};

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

namespace stereo {

void AddRidgeObjects(std::span<const StripePolyline> ridges, const SegmentationOptions& options,
                     Segmentation& out) {
  using segmentation_internal::BlobClearance;
  using segmentation_internal::JoinLinePieces;
  using segmentation_internal::LineObject;
  using segmentation_internal::NearFootprint;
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
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (const Eigen::Vector2d& v : line.footprint_hull) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    const Eigen::Vector2d axis(std::cos(line.yaw), std::sin(line.yaw));
    bool same_object = false;
    std::vector<std::size_t> across;
    for (std::size_t b = solid; b < dropped.size(); ++b) {
      const Blob& thin = out.blobs[b];
      bool near = NearFootprint(line, lo, hi, thin.centroid.head<2>(), options.thin_clearance_m);
      for (const Eigen::Vector2d& v : thin.footprint_hull) {
        near = near || NearFootprint(line, lo, hi, v, options.thin_clearance_m);
      }
      if (!near || dropped[b]) continue;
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
