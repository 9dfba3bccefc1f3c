// The perception frame as one call: stripe extraction in both images, the segment matcher,
// triangulation of the pairs and the 3D segmentation into blobs, with the time of each stage.
//
// It is split in two so that an evaluation can extract once per scene and match many times
// (weights and matchers change only the second half):
//
//   auto stripes = stereo::ExtractScene(scene);                 // both images
//   auto frame = stereo::RecoverScene(scene, *stripes, options);  // match, 3D, blobs
//
// The disparity window is the table-top working volume (the table up to max_height_m above it,
// widened by disparity_margin_px) unless `use_working_volume` is false, when options.match's own
// window is used as given (the paper's constant window, for instance).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "stereo/expected.hpp"
#include "stereo/match.hpp"
#include "stereo/rectify.hpp"
#include "stereo/scene.hpp"
#include "stereo/segmentation.hpp"
#include "stereo/stripes.hpp"
#include "stereo/triangulate.hpp"

namespace stereo {

// The match options the pipeline uses by default, each measured against the paper's on rendered
// scenes (stripe-eval; figures in docs/perception.md): the row-overlap epipolar rule (segments cut
// short by occlusion in one image keep their partner), the shared-row penalties and per-row
// uniqueness (a stripe broken into pieces in one image pairs with its whole segment in the
// other), weights (0.6, 0.2, 0.2) from a sweep of the simplex, the lower-penalty conflict rule
// for the paper's matcher.
MatchOptions PerceptionMatchOptions();

// The extractor's options for ridges in an ambient image: a higher threshold (the table's
// texture makes short ridges everywhere: 9,000 peaks an image at 4 sigma, 5,400 at 9 DN; a
// straw stands 8 to 60 DN above the table) and longer segments than for stripes.
StripeExtractionOptions RidgeExtractionOptions();

// Every row of an 8-bit grey image averaged with the rows above and below it (the edge rows
// repeated), rounded to the nearest DN: PerceptionOptions::average_ambient_rows. Any other image
// is returned as it is, for the extractor to convert or refuse.
cv::Mat AverageThreeRows(const cv::Mat& image);

struct PerceptionOptions {
  StripeExtractionOptions stripes;
  Matcher matcher = Matcher::kOrdered;
  MatchOptions match = PerceptionMatchOptions();
  bool use_working_volume = true;
  // Pairs on the table plane first (MatchOptions::support, the plane from the scene's table_z);
  // false leaves options.match.support as given. Off: with the per-row uniqueness it loses
  // more true pairs than it saves (pair recall 0.89 against 0.97).
  bool table_first = false;
  double max_height_m = 0.15;  // tallest object above the table, metres
  // The window widened by this for the segments' error: the far table's stripes are faint, and
  // their centres near a segment's ends are off by more than a pixel often enough that a 1 px
  // margin loses true pairs to their neighbours (pair precision 0.93 against 0.98 with 3 px).
  double disparity_margin_px = 3.0;
  bool refine_triangulation = false;
  bool segment = true;  // false: no segmentation (no blobs), e.g. to score matching alone
  SegmentationOptions segmentation;  // table_z is taken from the scene
  // Thin objects the stripes miss (a straw lying along them, between two stripes, is crossed
  // by none): in the ambient images a straw is a thin bright line, which the stripe extractor
  // finds as it finds a stripe. Those nearly vertical ridges are matched and triangulated as
  // stripes are; a ridge lying on the table (SegmentationOptions::ridge_*) is a thin object.
  // Needs the scene's ambient images; without them nothing is done.
  bool find_ridges = true;
  StripeExtractionOptions ridges = RidgeExtractionOptions();
  // Each ambient image row is averaged with the rows above and below it before the ridges along
  // the stripes are found, and the threshold's floor is lowered with the noise, by sqrt(3) (9 to
  // 5.2 DN). A faint straw is a line 2 pixels wide rising 8 to 12 DN above a table whose noise
  // (sigma 1.9 DN) broke it into pieces too short to keep; averaging along it (it runs within
  // half a pixel a row of vertical) keeps its height. On the tuning set: 179 scenes whole
  // without, 181 with (every floor from 4 to 8 DN gave 181 or 182, 9 DN 180); 180 over 5 rows or
  // with [1 2 1] / 4. The cross-ridge pass reads the image as it is (averaging along its
  // direction, or a lower floor there, changed nothing).
  bool average_ambient_rows = true;
  // Thin objects across the stripes: the left ambient image's ridges found column by column
  // (ExtractCrossRidges, with the `ridges` options) and the stripe points on them
  // (AddCrossRidgeObjects). Needs find_ridges and the ambient images.
  bool find_cross_ridges = true;
  CrossRidgeOptions cross_ridges;
  Expected<void> Validate() const;
};

struct SceneStripes {
  StripeExtraction left;
  StripeExtraction right;
  // Ridges of the ambient images (PerceptionOptions::find_ridges), in the same pixels; empty
  // when not asked for or the scene has no ambient images.
  StripeExtraction ridges_left;
  StripeExtraction ridges_right;
  // The left ambient image's ridges across the stripes (PerceptionOptions::find_cross_ridges):
  // found on the transposed image, so a segment's "rows" are the image's columns and its x the
  // sub-pixel row; only those standing out on both sides (CrossRidgeOptions::min_contrast_dn).
  StripeExtraction cross_ridges_left;
  double extraction_ms = 0.0;  // both images, with the rectification when there was one
  // The matrices of the images the segments come from: the scene's own, or the rectified ones.
  Matrix34d P_left = Matrix34d::Zero();
  Matrix34d P_right = Matrix34d::Zero();
  // Set when the scene's rig was not rectified (stereo/rectify.hpp): the segments are in
  // rectified pixels, and this takes them back to the scene's images.
  std::shared_ptr<const Rectification> rectification;
};

struct PerceptionTiming {
  double extraction_ms = 0.0;
  double matching_ms = 0.0;
  double triangulation_ms = 0.0;
  double segmentation_ms = 0.0;
  double total_ms() const {
    return extraction_ms + matching_ms + triangulation_ms + segmentation_ms;
  }
};

struct Perception {
  MatchOptions match;  // as used, with the working-volume window filled in
  MatchResult matched;
  std::vector<StripePolyline> polylines;        // one per pair with shared rows
  std::vector<StripePolyline> ridge_polylines;  // the ambient images' ridges, matched
  Segmentation segmentation;
  PerceptionTiming timing;
  std::size_t points() const;
};

// Both images' stripe segments (the ambient image subtracted where the scene has one). A rig
// whose rows are not epipolar lines, or whose lenses distort, is rectified first (both images
// resampled; IsRectified). Errors name the side ("left: ...").
Expected<SceneStripes> ExtractScene(const Scene& scene,
                                    const StripeExtractionOptions& options = {});
// The same with options.stripes, and the ambient images' ridges when options.find_ridges.
Expected<SceneStripes> ExtractScene(const Scene& scene, const PerceptionOptions& options);

// Matching, triangulation and segmentation of extracted stripes. Errors: bad options, a rig the
// working volume cannot be computed for (not parallel, swapped, camera below the table).
Expected<Perception> RecoverScene(const Scene& scene, const SceneStripes& stripes,
                                  const PerceptionOptions& options = {});

// The ridges of an 8-bit grey image that run from column to column (see SceneStripes::
// cross_ridges_left): ExtractStripes of the transposed image, keeping the ridges whose mean
// brightness stands at least min_contrast_dn above the pixels 3 rows away on each side.
Expected<StripeExtraction> ExtractCrossRidges(const cv::Mat& image,
                                              const StripeExtractionOptions& options,
                                              double min_contrast_dn);

// ExtractScene then RecoverScene; timing.extraction_ms filled in.
Expected<Perception> Perceive(const Scene& scene, const PerceptionOptions& options = {});

}  // namespace stereo
