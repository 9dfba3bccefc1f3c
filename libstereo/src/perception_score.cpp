#include "stereo/perception_score.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <set>
#include <unordered_map>

namespace stereo {
namespace {

// The object's position in its own frame: (along own x, along own y).
Eigen::Vector2d InObject(const TruthObject& o, const Eigen::Vector2d& xy) {
  const Eigen::Vector2d d = xy - o.center.head<2>();
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

bool InFootprint(const TruthObject& o, const Eigen::Vector2d& xy, double margin) {
  const Eigen::Vector2d local = InObject(o, xy);
  return std::abs(local.x()) <= o.size.x() / 2 + margin &&
         std::abs(local.y()) <= o.size.y() / 2 + margin;
}

bool InHull(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& xy) {
  if (hull.size() < 3) return false;
  std::vector<cv::Point2f> contour;
  contour.reserve(hull.size());
  for (const auto& p : hull) contour.emplace_back(float(p.x()), float(p.y()));
  return cv::pointPolygonTest(contour, cv::Point2f(float(xy.x()), float(xy.y())), false) >= 0;
}

double YawErrorDeg(double a, double b) {
  constexpr double kQuarter = std::numbers::pi / 2;
  double e = std::fmod(std::abs(a - b), kQuarter);
  return std::min(e, kQuarter - e) * 180.0 / std::numbers::pi;
}

void Append(std::vector<double>& to, const std::vector<double>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

BlobScore& BlobScore::operator+=(const BlobScore& other) {
  objects += other.objects;
  whole += other.whole;
  missed += other.missed;
  split += other.split;
  merged += other.merged;
  spurious += other.spurious;
  scenes += other.scenes;
  scenes_whole += other.scenes_whole;
  Append(centroid_error_m, other.centroid_error_m);
  Append(height_error_m, other.height_error_m);
  Append(yaw_error_deg, other.yaw_error_deg);
  return *this;
}

double FrameScore::rms_3d_m() const {
  return points_3d > 0 ? std::sqrt(squared_error_3d_m2 / double(points_3d)) : 0.0;
}

FrameScore& FrameScore::operator+=(const FrameScore& other) {
  pairs += other.pairs;
  points += other.points;
  pairs_followed += other.pairs_followed;
  squared_error_3d_m2 += other.squared_error_3d_m2;
  points_3d += other.points_3d;
  blobs += other.blobs;
  return *this;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

BlobScore ScoreBlobs(const std::vector<Blob>& blobs, const SceneTruth& truth,
                     double footprint_margin_m) {
  BlobScore score;
  score.scenes = 1;
  const std::size_t n = truth.objects.size();
  score.objects = static_cast<int>(n);
  std::vector<std::vector<int>> on(n);
  for (std::size_t b = 0; b < blobs.size(); ++b) {
    int owner = -1;
    double nearest = 1e300;
    for (std::size_t o = 0; o < n; ++o) {
      if (!InFootprint(truth.objects[o], blobs[b].centroid.head<2>(), footprint_margin_m)) continue;
      const double d = (blobs[b].centroid.head<2>() - truth.objects[o].center.head<2>()).norm();
      if (d < nearest) nearest = d, owner = static_cast<int>(o);
    }
    if (owner < 0) {
      ++score.spurious;
    } else {
      on[owner].push_back(static_cast<int>(b));
    }
  }
  for (std::size_t o = 0; o < n; ++o) {
    const TruthObject& object = truth.objects[o];
    if (on[o].empty()) {
      ++score.missed;
      continue;
    }
    if (on[o].size() > 1) {
      ++score.split;
      continue;
    }
    const Blob& blob = blobs[on[o].front()];
    bool merged = false;
    for (std::size_t other = 0; other < n; ++other) {
      if (other != o && InHull(blob.footprint_hull, truth.objects[other].center.head<2>())) {
        merged = true;
      }
    }
    if (merged) {
      ++score.merged;
      continue;
    }
    ++score.whole;
    score.centroid_error_m.push_back((blob.centroid.head<2>() - object.center.head<2>()).norm());
    score.height_error_m.push_back(std::abs(blob.height - object.size.z()));
    if (object.class_name == "box" || object.class_name == "book") {
      score.yaw_error_deg.push_back(YawErrorDeg(blob.yaw, object.yaw));
    }
  }
  score.scenes_whole = score.whole == score.objects && score.spurious == 0 ? 1 : 0;
  return score;
}

FrameScore ScoreFrame(const Scene& scene, const SceneStripes& stripes, const Perception& frame,
                      const SceneTruth& truth, const FrameScoreOptions& options) {
  FrameScore score;
  const auto lf = FollowedTruth(stripes.left.segments, truth.segments_left, options.match);
  const auto rf = FollowedTruth(stripes.right.segments, truth.segments_right, options.match);
  std::vector<PredictedPair> predicted;
  predicted.reserve(frame.matched.pairs.size());
  for (const auto& p : frame.matched.pairs) predicted.push_back({p.left, p.right});
  const RowScore rows =
      ScoreRows(stripes.left.segments, stripes.right.segments, predicted, truth, options.match);
  score.pairs = rows.pairs;
  score.points = rows.points;
  score.pairs_followed = ScorePairs(predicted, lf, rf, truth, options.match);

  std::set<std::pair<int, int>> true_pairs;
  for (const TruthPair& p : truth.pairs) true_pairs.insert({p.left, p.right});
  std::unordered_map<int, const TruthSegment*> by_id;
  for (const auto* side : {&truth.segments_left, &truth.segments_right}) {
    for (const TruthSegment& t : *side) by_id[t.id] = &t;
  }
  for (const StripePolyline& poly : frame.polylines) {
    const int tl = lf[poly.left], tr = rf[poly.right];
    if (tl < 0 || tr < 0) continue;
    const TruthSegment& l = *by_id.at(tl);
    const TruthSegment& r = *by_id.at(tr);
    // Rows where the two followed truth segments are one stripe on one surface: the same
    // stripe and object (a true pair, or two pieces of one that extraction joined).
    if (true_pairs.count({tl, tr}) == 0 && (l.stripe != r.stripe || l.object != r.object)) continue;
    for (std::size_t i = 0; i < poly.points.size(); ++i) {
      const int y = poly.y_first + static_cast<int>(i);
      const int il = y - l.y_first, ir = y - r.y_first;
      if (il < 0 || ir < 0 || il >= int(l.x.size()) || ir >= int(r.x.size())) continue;
      const StripeSegment& sl = stripes.left.segments[poly.left];
      const StripeSegment& sr = stripes.right.segments[poly.right];
      if (std::abs(sl.x[y - sl.y_first] - l.x[il]) > options.match.tolerance_px ||
          std::abs(sr.x[y - sr.y_first] - r.x[ir]) > options.match.tolerance_px) {
        continue;  // this row's left or right point lies on another truth segment
      }
      const auto reference =
          TriangulatePoint(scene.left.P, {l.x[il], double(y)}, scene.right.P, {r.x[ir], double(y)});
      if (!reference) continue;
      score.squared_error_3d_m2 += (poly.points[i] - reference->point_in_world).squaredNorm();
      ++score.points_3d;
    }
  }
  score.blobs = ScoreBlobs(frame.segmentation.blobs, truth, options.footprint_margin_m);
  return score;
}

}  // namespace stereo
