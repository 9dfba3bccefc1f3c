#include "stereo/perception_score.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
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
  for (const auto& [name, c] : other.by_class) {
    ClassBlobScore& to = by_class[name];
    to.objects += c.objects, to.whole += c.whole, to.missed += c.missed, to.split += c.split;
    to.merged += c.merged;
  }
  failures.insert(failures.end(), other.failures.begin(), other.failures.end());
  return *this;
}

double FrameScore::rms_3d_m() const {
  return points_3d > 0 ? std::sqrt(squared_error_3d_m2 / double(points_3d)) : 0.0;
}

double FrameScore::rms_1m_m() const {
  return points_1m > 0 ? std::sqrt(squared_error_1m_m2 / double(points_1m)) : 0.0;
}

FrameScore& FrameScore::operator+=(const FrameScore& other) {
  squared_error_1m_m2 += other.squared_error_1m_m2;
  points_1m += other.points_1m;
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

namespace {

using TruthSegmentsById = std::unordered_map<int, const TruthSegment*>;

TruthSegmentsById SegmentsById(const SceneTruth& truth) {
  TruthSegmentsById by_id;
  for (const auto* side : {&truth.segments_left, &truth.segments_right}) {
    for (const TruthSegment& t : *side) by_id.emplace(t.id, &t);
  }
  return by_id;
}

// The truth pairs of the object with this id (both sides on it), and their rows both sides cover.
void SeenInBoth(const SceneTruth& truth, const TruthSegmentsById& by_id, int object_id, int& pairs,
                int& rows) {
  pairs = rows = 0;
  for (const TruthPair& p : truth.pairs) {
    const auto l = by_id.find(p.left), r = by_id.find(p.right);
    if (l == by_id.end() || r == by_id.end()) continue;
    const TruthSegment &a = *l->second, &b = *r->second;
    if (a.object != object_id || b.object != object_id) continue;
    ++pairs;
    const int first = std::max(a.y_first, b.y_first);
    const int last = std::min(a.y_first + static_cast<int>(a.x.size()),
                              b.y_first + static_cast<int>(b.x.size())) -
                     1;
    rows += std::max(0, last - first + 1);
  }
}

}  // namespace

BlobScore ScoreBlobs(const std::vector<Blob>& blobs, const SceneTruth& truth,
                     double footprint_margin_m) {
  BlobScore score;
  score.scenes = 1;
  const std::size_t n = truth.objects.size();
  score.objects = static_cast<int>(n);
  std::vector<std::vector<int>> on(n);
  std::vector<int> spurious;
  std::optional<TruthSegmentsById> by_id;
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
      spurious.push_back(static_cast<int>(b));
    } else {
      on[owner].push_back(static_cast<int>(b));
    }
  }
  for (std::size_t o = 0; o < n; ++o) {
    const TruthObject& object = truth.objects[o];
    ClassBlobScore& of_class = score.by_class[object.class_name];
    ++of_class.objects;
    auto fail = [&](const char* kind) {
      BlobFailure f{kind, static_cast<int>(o),    object.class_name, static_cast<int>(on[o].size()),
                    -1,   object.center.head<2>()};
      if (!by_id) by_id = SegmentsById(truth);  // once, and only for a scene with a failure
      SeenInBoth(truth, *by_id, object.id, f.truth_pairs, f.truth_rows);
      score.failures.push_back(std::move(f));
    };
    if (on[o].empty()) {
      ++score.missed, ++of_class.missed;
      fail("missed");
      continue;
    }
    if (on[o].size() > 1) {
      ++score.split, ++of_class.split;
      fail("split");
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
      ++score.merged, ++of_class.merged;
      fail("merged");
      continue;
    }
    ++score.whole, ++of_class.whole;
    score.centroid_error_m.push_back((blob.centroid.head<2>() - object.center.head<2>()).norm());
    score.height_error_m.push_back(std::abs(blob.height - object.size.z()));
    if (object.class_name == "box" || object.class_name == "book") {
      score.yaw_error_deg.push_back(YawErrorDeg(blob.yaw, object.yaw));
    }
  }
  for (const int b : spurious) {
    score.failures.push_back({"spurious", -1, "", 0, blobs[b].id, blobs[b].centroid.head<2>()});
  }
  score.scenes_whole = score.whole == score.objects && score.spurious == 0 ? 1 : 0;
  return score;
}

namespace {

// The x of a truth segment at the (fractional) row y, linearly between its rows; nothing off it.
std::optional<double> TruthX(const TruthSegment& t, double y) {
  const double i = y - t.y_first;
  if (!(i >= 0.0) || i > static_cast<double>(t.x.size() - 1)) return std::nullopt;
  const auto i0 = std::min(static_cast<std::size_t>(i), t.x.size() - 1);
  if (i0 + 1 >= t.x.size()) return t.x[i0];
  const double f = i - static_cast<double>(i0);
  return (1.0 - f) * t.x[i0] + f * t.x[i0 + 1];
}

// The point of truth segment r on the epipolar line `line` (a, b, c: a x + b y + c = 0) nearest
// to row `near_y`, searched within a few rows of it.
// The pixel an ideal pinhole camera (P = K [R | t]) would see where the lens put (x, y): the
// identity without distortion.
using Undistort = std::function<Eigen::Vector2d(const Eigen::Vector2d&)>;

Undistort UndistortOf(const CameraModel& camera) {
  if (!HasDistortion(camera) || !camera.K) return [](const Eigen::Vector2d& p) { return p; };
  cv::Mat K(3, 3, CV_64F), D(1, 5, CV_64F);
  for (int i = 0; i < 9; ++i) K.at<double>(i / 3, i % 3) = (*camera.K)(i / 3, i % 3);
  for (int i = 0; i < 5; ++i) D.at<double>(i) = (*camera.dist)[i];
  return [K, D](const Eigen::Vector2d& p) {
    std::vector<cv::Point2d> in{{p.x(), p.y()}}, out;
    cv::undistortPoints(in, out, K, D, cv::noArray(), K);
    return Eigen::Vector2d(out[0].x, out[0].y);
  };
}

std::optional<Eigen::Vector2d> OnEpipolarLine(const TruthSegment& r, const Eigen::Vector3d& line,
                                              double near_y, const Undistort& undistort) {
  const int centre = static_cast<int>(std::lround(near_y)) - r.y_first;
  auto point = [&](int i) { return undistort(Eigen::Vector2d(r.x[i], r.y_first + i)); };
  auto side = [&](int i) { return line.dot(point(i).homogeneous()); };
  for (int reach = 0; reach <= 4; ++reach) {
    for (const int i : {centre - reach, centre + reach - 1}) {
      if (i < 0 || i + 1 >= static_cast<int>(r.x.size())) continue;
      const double a = side(i), b = side(i + 1);
      if ((a <= 0.0) == (b <= 0.0) && a != 0.0) continue;
      const double f = a == b ? 0.0 : a / (a - b);
      return ((1.0 - f) * point(i) + f * point(i + 1)).eval();
    }
  }
  return std::nullopt;
}

Eigen::Matrix3d Fundamental(const Matrix34d& P_left, const Matrix34d& P_right) {
  // F = [e']_x P' P^+, e' = P' C (C the left centre).
  const Eigen::Vector3d c = CameraCentre(P_left);
  const Eigen::Vector3d e = P_right * c.homogeneous();
  Eigen::Matrix3d cross;
  cross << 0, -e.z(), e.y(), e.z(), 0, -e.x(), -e.y(), e.x(), 0;
  const Eigen::Matrix<double, 4, 3> pinv =
      P_left.transpose() * (P_left * P_left.transpose()).inverse();
  return cross * P_right * pinv;
}

}  // namespace

struct FrameScorer::State {
  const Scene* scene;
  const SceneStripes* stripes;
  const SceneTruth* truth;
  FrameScoreOptions options;
  MatchScoreOptions match;
  std::optional<RowScorer> rows;
  std::set<std::pair<int, int>> true_pairs;
  std::unordered_map<int, const TruthSegment*> by_id;
  Eigen::Matrix3d F;
  Eigen::Vector3d centre;
  Undistort undistort_left, undistort_right;
  struct Error3d {
    double squared = 0.0, squared_1m = 0.0;
    long points = 0, points_1m = 0;
  };
  mutable std::unordered_map<std::int64_t, Error3d> cache;  // by (left, right) segment pair
};

FrameScorer::FrameScorer(const Scene& scene, const SceneStripes& stripes, const SceneTruth& truth,
                         const FrameScoreOptions& options) {
  auto state = std::make_shared<State>();
  state->scene = &scene;
  state->stripes = &stripes;
  state->truth = &truth;
  state->options = options;
  MatchScoreOptions& match = state->match;
  match = options.match;
  const Rectification* rect = stripes.rectification.get();
  if (rect != nullptr) {
    match.left_to_truth = [rect](double x, double y) {
      const cv::Point2d p = rect->LeftOriginal(x, y);
      return Eigen::Vector2d(p.x, p.y);
    };
    match.right_to_truth = [rect](double x, double y) {
      const cv::Point2d p = rect->RightOriginal(x, y);
      return Eigen::Vector2d(p.x, p.y);
    };
  }
  state->rows.emplace(
      LookUpTruth(stripes.left.segments, truth.segments_left, match, match.left_to_truth),
      LookUpTruth(stripes.right.segments, truth.segments_right, match, match.right_to_truth), truth,
      match);
  for (const TruthPair& p : truth.pairs) state->true_pairs.insert({p.left, p.right});
  for (const auto* side : {&truth.segments_left, &truth.segments_right}) {
    for (const TruthSegment& t : *side) state->by_id[t.id] = &t;
  }
  state->F = Fundamental(scene.left.P, scene.right.P);
  state->centre = CameraCentre(scene.left.P);
  state->undistort_left = UndistortOf(scene.left);
  state->undistort_right = UndistortOf(scene.right);
  state_ = std::move(state);
}

FrameScore FrameScorer::Score(const Perception& frame) const {
  const State& st = *state_;
  const Scene& scene = *st.scene;
  const SceneStripes& stripes = *st.stripes;
  const SceneTruth& truth = *st.truth;
  const MatchScoreOptions& match = st.match;
  const auto& lf = st.rows->left().followed;
  const auto& rf = st.rows->right().followed;
  FrameScore score;
  std::vector<PredictedPair> predicted;
  predicted.reserve(frame.matched.pairs.size());
  for (const auto& p : frame.matched.pairs) predicted.push_back({p.left, p.right});
  const RowScore rows = st.rows->Score(stripes.left.segments, stripes.right.segments, predicted);
  score.pairs = rows.pairs;
  score.points = rows.points;
  score.pairs_followed = ScorePairs(predicted, lf, rf, truth, match);
  // 3D: each point of a pair whose sides follow one stripe on one surface (the same stripe and
  // object: a true pair, or two pieces of one that extraction joined), where both of its pixels
  // lie on those truth segments, against the triangulation (scene matrices, scene images) of
  // the left truth point at the same image height and the right truth point on its epipolar
  // line (both undistorted when the lenses distort).
  const auto& true_pairs = st.true_pairs;
  const auto& by_id = st.by_id;
  const Eigen::Matrix3d& F = st.F;
  const Eigen::Vector3d& centre = st.centre;
  const Undistort& undistort_left = st.undistort_left;
  const Undistort& undistort_right = st.undistort_right;
  auto original = [](const PixelMap& map, double x, double y) {
    return map ? map(x, y) : Eigen::Vector2d(x, y);
  };
  for (const StripePolyline& poly : frame.polylines) {
    // A pair's polyline is the same in every frame of this extraction: its error is summed once.
    const std::int64_t key = (static_cast<std::int64_t>(poly.left) << 32) | poly.right;
    if (const auto cached = st.cache.find(key); cached != st.cache.end()) {
      const State::Error3d& e = cached->second;
      score.squared_error_3d_m2 += e.squared;
      score.points_3d += e.points;
      score.squared_error_1m_m2 += e.squared_1m;
      score.points_1m += e.points_1m;
      continue;
    }
    State::Error3d& e = st.cache[key];
    const int tl = lf[poly.left], tr = rf[poly.right];
    if (tl < 0 || tr < 0) continue;
    const TruthSegment& l = *by_id.at(tl);
    const TruthSegment& r = *by_id.at(tr);
    if (true_pairs.count({tl, tr}) == 0 && (l.stripe != r.stripe || l.object != r.object)) continue;
    const StripeSegment& sl = stripes.left.segments[poly.left];
    const StripeSegment& sr = stripes.right.segments[poly.right];
    for (std::size_t i = 0; i < poly.points.size(); ++i) {
      const int y = poly.y_first + static_cast<int>(i);
      const Eigen::Vector2d pl = original(match.left_to_truth, sl.x[y - sl.y_first], y);
      const Eigen::Vector2d pr = original(match.right_to_truth, sr.x[y - sr.y_first], y);
      const auto xl = TruthX(l, pl.y()), xr = TruthX(r, pr.y());
      if (!xl || !xr || std::abs(*xl - pl.x()) > match.tolerance_px ||
          std::abs(*xr - pr.x()) > match.tolerance_px) {
        continue;  // this row's left or right point lies on another truth segment
      }
      const Eigen::Vector2d ul = undistort_left(Eigen::Vector2d(*xl, pl.y()));
      const auto ur = OnEpipolarLine(r, F * ul.homogeneous(), pr.y(), undistort_right);
      if (!ur) continue;
      const auto reference = TriangulatePoint(scene.left.P, ul, scene.right.P, *ur);
      if (!reference) continue;
      const double e2 = (poly.points[i] - reference->point_in_world).squaredNorm();
      e.squared += e2;
      ++e.points;
      const double range = (reference->point_in_world - centre).norm();
      if (range >= 0.9 && range <= 1.1) {
        e.squared_1m += e2;
        ++e.points_1m;
      }
    }
    score.squared_error_3d_m2 += e.squared;
    score.points_3d += e.points;
    score.squared_error_1m_m2 += e.squared_1m;
    score.points_1m += e.points_1m;
  }
  score.blobs = ScoreBlobs(frame.segmentation.blobs, truth, st.options.footprint_margin_m);
  return score;
}

FrameScore ScoreFrame(const Scene& scene, const SceneStripes& stripes, const Perception& frame,
                      const SceneTruth& truth, const FrameScoreOptions& options) {
  return FrameScorer(scene, stripes, truth, options).Score(frame);
}

}  // namespace stereo
