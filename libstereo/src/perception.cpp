#include "stereo/perception.hpp"

#include <chrono>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stripe_scan.hpp"

namespace stereo {
namespace {

double MillisecondsSince(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

}  // namespace

MatchOptions PerceptionMatchOptions() {
  MatchOptions options;
  options.epipolar = EpipolarRule::kRowOverlap;
  options.conflict = ConflictRule::kLowerPenalty;
  options.penalties = PenaltyRule::kSharedRows;
  options.uniqueness = Uniqueness::kRow;
  options.alpha = {0.6, 0.2, 0.2};
  // Every elementary band solved exactly: with a band every 8 rows, a band's programme runs on
  // its first row, where a piece that ends two rows later (a table stripe's piece just above a
  // small ball) still stands in for the piece that follows it on the band's other rows (the
  // stripe on the ball), which then earns no vote. Held out, scenes whole 85 -> 87 (9000..),
  // 81 -> 85 (9200..), 72 -> 79 (9400..); the tuning set 173 -> 175; matching 0.15 -> 0.23 ms.
  options.ordered_row_step = 1;
  return options;
}

Expected<void> PerceptionOptions::Validate() const {
  if (auto v = stripes.Validate(); !v) return v.error();
  if (auto v = match.Validate(); !v) return v.error();
  if (auto v = segmentation.Validate(); !v) return v.error();
  if (auto v = ridges.Validate(); !v) return Error{"ridges: " + v.error().message};
  if (auto v = cross_ridges.Validate(); !v) return v.error();
  if (!(max_height_m > 0.0 && max_height_m < 2.0)) {
    return Error{"max_height_m must be in (0, 2) metres, got " + std::to_string(max_height_m)};
  }
  if (!(disparity_margin_px >= 0.0 && disparity_margin_px < 100.0)) {
    return Error{"disparity_margin_px must be in [0, 100), got " +
                 std::to_string(disparity_margin_px)};
  }
  return {};
}

std::size_t Perception::points() const {
  std::size_t n = 0;
  for (const auto& p : polylines) n += p.points.size();
  return n;
}

StripeExtractionOptions RidgeExtractionOptions() {
  StripeExtractionOptions options;
  options.noise_k = 4.0;
  options.min_threshold_dn = 9.0;
  options.min_length = 20;
  // A ridge is a line at any angle, not a nearly vertical stripe: 2 px a row follows lines down
  // to 27 degrees from the rows (the cross-ridge pass, on the transposed image, the rest), so
  // diagonal straws are found whole by both passes (tuning sets: 1.5 px lost 4 straws at 40 to
  // 65 degrees; 1.75 to 2.25 px all score the same).
  options.max_step_px = 2.0;
  return options;
}

namespace {

// AverageThreeRows into `out`, whose memory is reused when it has the image's size already.
void AverageThreeRowsInto(const cv::Mat1b& in, cv::Mat& out) {
  out.create(in.size(), CV_8UC1);
  const stripe_scan::AverageRowFunction average = stripe_scan::SelectAverageRow();
  for (int y = 0; y < in.rows; ++y) {
    average(in[std::max(y - 1, 0)], in[y], in[std::min(y + 1, in.rows - 1)], in.cols,
            out.ptr<std::uint8_t>(y));
  }
}

}  // namespace

cv::Mat AverageThreeRows(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC1) return image;
  cv::Mat averaged;
  AverageThreeRowsInto(image, averaged);
  return averaged;
}

Expected<StripeExtraction> ExtractCrossRidges(const cv::Mat& image,
                                              const StripeExtractionOptions& options,
                                              double min_contrast_dn) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return Error{"cross ridges need an 8-bit grey or colour image"};
  }
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  // Kept from one frame to the next on each thread (as the extractor's own memory is, see
  // stripes.cpp): a fresh 300 kB image a frame cost page faults that could exceed the transpose.
  thread_local cv::Mat transposed;
  if (const stripe_scan::TransposeFunction transpose = stripe_scan::SelectTranspose()) {
    transposed.create(grey.cols, grey.rows, CV_8UC1);
    transpose(grey.data, grey.step, grey.rows, grey.cols, transposed.data, transposed.step);
  } else {
    cv::transpose(grey, transposed);
  }
  auto found = ExtractStripes(transposed, cv::Mat(), options);
  if (!found) return found.error();
  // A line stands out on both sides; the edge of a bright face (a box's top against the table)
  // only on one.
  constexpr int kSide = 3;
  std::vector<StripeSegment> kept;
  for (StripeSegment& ridge : found->segments) {
    double above_before = 0.0, above_after = 0.0;
    int n = 0;
    for (int column = ridge.y_first; column <= ridge.y_last(); ++column) {
      const int row = static_cast<int>(std::lround(ridge.x_at(column)));
      if (row - kSide < 0 || row + kSide >= grey.rows) continue;
      const double centre = grey.at<std::uint8_t>(row, column);
      above_before += centre - grey.at<std::uint8_t>(row - kSide, column);
      above_after += centre - grey.at<std::uint8_t>(row + kSide, column);
      ++n;
    }
    if (n > 0 && std::min(above_before, above_after) >= min_contrast_dn * n) {
      ridge.id = static_cast<int>(kept.size());
      kept.push_back(std::move(ridge));
    }
  }
  found->segments = std::move(kept);
  if (found->segments.empty() && found->empty_reason.empty()) {
    found->empty_reason = "no ridge stands out on both sides";
  }
  return found;
}

namespace {

Expected<SceneStripes> Extract(const Scene& scene, const StripeExtractionOptions& options,
                               const StripeExtractionOptions* ridges,
                               const CrossRidgeOptions* cross, bool average_rows) {
  const auto t0 = std::chrono::steady_clock::now();
  if (auto v = ValidateCamera(scene.left, "cameras.left"); !v) return v.error();
  if (auto v = ValidateCamera(scene.right, "cameras.right"); !v) return v.error();
  const cv::Size size(scene.width, scene.height);
  for (const auto& [image, name] : {std::pair{&scene.stripes.left, "left stripe image"},
                                    {&scene.stripes.right, "right stripe image"}}) {
    if (!image->empty() && image->size() != size) {
      return Unexpected(std::string(name) + " is " + std::to_string(image->cols) + "x" +
                        std::to_string(image->rows) + ", the scene's image_size is " +
                        std::to_string(scene.width) + "x" + std::to_string(scene.height));
    }
  }
  SceneStripes out;
  out.P_left = scene.left.P;
  out.P_right = scene.right.P;
  cv::Mat left_image = scene.stripes.left, right_image = scene.stripes.right;
  cv::Mat left_ambient, right_ambient;
  if (scene.ambient) left_ambient = scene.ambient->left, right_ambient = scene.ambient->right;
  if (!IsRectified(scene)) {
    auto rectification = ComputeRectification(scene);
    if (!rectification) return Error{"rectification: " + rectification.error().message};
    auto r = std::make_shared<const Rectification>(std::move(*rectification));
    left_image = RectifyImage(*r, left_image, true);
    right_image = RectifyImage(*r, right_image, false);
    left_ambient = RectifyImage(*r, left_ambient, true);
    right_ambient = RectifyImage(*r, right_ambient, false);
    out.P_left = r->P_left;
    out.P_right = r->P_right;
    out.rectification = std::move(r);
  }
  auto left = ExtractStripes(left_image, left_ambient, options);
  if (!left) return Error{"left: " + left.error().message};
  auto right = ExtractStripes(right_image, right_ambient, options);
  if (!right) return Error{"right: " + right.error().message};
  out.left = std::move(*left);
  out.right = std::move(*right);
  if (ridges && !left_ambient.empty() && !right_ambient.empty()) {
    // Averaged over 3 rows, the ambient images' noise is sqrt(3) lower, and so is the floor.
    StripeExtractionOptions along = *ridges;
    if (average_rows) {
      along.min_threshold_dn = std::max(1.0, ridges->min_threshold_dn / std::sqrt(3.0));
    }
    // The averaged images are kept from one frame to the next on each thread (see
    // ExtractCrossRidges), the left one's memory reused for the right.
    thread_local cv::Mat averaged;
    auto ridge_image = [&](const cv::Mat& ambient) -> const cv::Mat& {
      if (!average_rows || ambient.type() != CV_8UC1) return ambient;
      AverageThreeRowsInto(ambient, averaged);
      return averaged;
    };
    auto left_ridges = ExtractStripes(ridge_image(left_ambient), cv::Mat(), along);
    if (!left_ridges) return Error{"left ambient: " + left_ridges.error().message};
    auto right_ridges = ExtractStripes(ridge_image(right_ambient), cv::Mat(), along);
    if (!right_ridges) return Error{"right ambient: " + right_ridges.error().message};
    out.ridges_left = std::move(*left_ridges);
    out.ridges_right = std::move(*right_ridges);
    if (cross) {
      auto across = ExtractCrossRidges(left_ambient, *ridges, cross->min_contrast_dn);
      if (!across) return Error{"left ambient, cross ridges: " + across.error().message};
      out.cross_ridges_left = std::move(*across);
    }
  }
  out.extraction_ms = MillisecondsSince(t0);
  return out;
}

}  // namespace

Expected<SceneStripes> ExtractScene(const Scene& scene, const StripeExtractionOptions& options) {
  return Extract(scene, options, nullptr, nullptr, false);
}

Expected<SceneStripes> ExtractScene(const Scene& scene, const PerceptionOptions& options) {
  if (auto v = options.Validate(); !v) return v.error();
  return Extract(scene, options.stripes, options.find_ridges ? &options.ridges : nullptr,
                 options.find_ridges && options.find_cross_ridges ? &options.cross_ridges : nullptr,
                 options.average_ambient_rows);
}

Expected<Perception> RecoverScene(const Scene& scene, const SceneStripes& stripes,
                                  const PerceptionOptions& options) {
  if (auto v = options.Validate(); !v) return v.error();
  Perception out;
  out.match = options.match;
  // The matrices of the images the segments come from (rectified ones, if ExtractScene
  // rectified); stripes put together by hand without them use the scene's.
  const bool given = !stripes.P_left.isZero() && !stripes.P_right.isZero();
  const Matrix34d& P_left = given ? stripes.P_left : scene.left.P;
  const Matrix34d& P_right = given ? stripes.P_right : scene.right.P;
  if (options.use_working_volume) {
    auto window = WorkingVolumeDisparity(P_left, P_right, scene.table_z, options.max_height_m,
                                         options.disparity_margin_px);
    if (!window) return window.error();
    out.match.disparity = *window;
  }
  if (options.table_first) {
    auto plane = PlaneDisparity(P_left, P_right, scene.table_z);
    if (!plane) return plane.error();
    out.match.support.enabled = true;
    out.match.support.plane = *plane;
  }
  out.timing.extraction_ms = stripes.extraction_ms;

  const auto t1 = std::chrono::steady_clock::now();
  auto matched =
      MatchSegments(stripes.left.segments, stripes.right.segments, out.match, options.matcher);
  if (!matched) return matched.error();
  out.matched = std::move(*matched);
  out.timing.matching_ms = MillisecondsSince(t1);

  const auto t2 = std::chrono::steady_clock::now();
  std::vector<SegmentPairIndex> indices;
  indices.reserve(out.matched.pairs.size());
  for (const auto& p : out.matched.pairs) indices.push_back({p.left, p.right});
  out.polylines = TriangulatePairs(stripes.left.segments, stripes.right.segments, indices, P_left,
                                   P_right, options.refine_triangulation);
  out.timing.triangulation_ms = MillisecondsSince(t2);

  if (!options.segment) return out;
  const auto t3 = std::chrono::steady_clock::now();
  SegmentationOptions segmentation = options.segmentation;
  segmentation.table_z = scene.table_z;
  if (!segmentation.viewpoint) {
    segmentation.viewpoint = 0.5 * (CameraCentre(scene.left.P) + CameraCentre(scene.right.P));
  }
  auto blobs = SegmentObjects(out.polylines, segmentation);
  if (!blobs) return blobs.error();
  out.segmentation = std::move(*blobs);
  if (options.find_ridges && !stripes.ridges_left.segments.empty() &&
      !stripes.ridges_right.segments.empty()) {
    auto ridges = MatchSegments(stripes.ridges_left.segments, stripes.ridges_right.segments,
                                out.match, Matcher::kOrdered);
    if (!ridges) return Error{"ridges: " + ridges.error().message};
    std::vector<SegmentPairIndex> ridge_pairs;
    ridge_pairs.reserve(ridges->pairs.size());
    for (const auto& p : ridges->pairs) ridge_pairs.push_back({p.left, p.right});
    out.ridge_polylines =
        TriangulatePairs(stripes.ridges_left.segments, stripes.ridges_right.segments, ridge_pairs,
                         P_left, P_right, options.refine_triangulation);
    AddRidgeObjects(out.ridge_polylines, segmentation, out.segmentation);
  }
  if (options.find_ridges && options.find_cross_ridges) {
    AddCrossRidgeObjects(stripes.cross_ridges_left.segments, stripes.left.segments, out.polylines,
                         options.cross_ridges, segmentation, out.segmentation);
  }
  out.timing.segmentation_ms = MillisecondsSince(t3);
  return out;
}

Expected<Perception> Perceive(const Scene& scene, const PerceptionOptions& options) {
  auto stripes = ExtractScene(scene, options);  // validates the options first
  if (!stripes) return stripes.error();
  return RecoverScene(scene, *stripes, options);
}

}  // namespace stereo
