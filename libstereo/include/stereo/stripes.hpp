// Stripe extraction: from a stripe image (minus its ambient image) to nearly vertical segments
// with one sub-pixel x per row.
//
// Paper, "Line-segment pair match": the projector's stripes appear as nearly vertical lines; a
// straight-line pattern "naturally incorporates the figural continuity constraint", so stripe
// pixels found row by row are linked across rows into segments, which end where the stripe jumps
// (a depth discontinuity), fades, or merges with another. Pixel (0, 0) is the centre of the
// top-left pixel (docs/conventions.md); intensities are 8-bit DN.
//
// Per row, a stripe pixel is a local maximum of d = stripes - ambient (saturating) that stands
// at least `threshold` above the lower of the two pixels `prominence_radius` away on either side
// and is at least `threshold` itself. The threshold adapts to the image: `noise_k` times a robust
// estimate of the noise of d (the median absolute difference of horizontally neighbouring
// pixels, which the sparse stripes barely move), never below `min_threshold_dn`. The peak model:
// a Gaussian through the three pixels around the maximum (a parabola through their logarithms),
// x = x0 + (ln a - ln c) / (2 (ln a - 2 ln b + ln c)); where the stripe saturates (a run of
// 255 in the stripe image) the centre of the run. Linking: a peak continues the segment whose
// last x is nearest, within `max_step_px`, on the previous row (or `max_gap_rows` rows before,
// the gap filled by linear interpolation); a peak that two segments could continue goes to the
// nearer and the other ends. Segments shorter than `min_length` rows are dropped: a stripe across
// a thin object is still several rows long, while noise peaks rarely line up for long; and, as
// in Canny's hysteresis, a segment is kept only if some row's peak reaches `strong_factor` times
// the threshold. Finally each segment's x is averaged over 2 * smooth_rows + 1 rows (fewer at
// its ends): the stripe is a smooth curve, the centres' noise is not.
#pragma once

#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "stereo/expected.hpp"
#include "stereo/stripe_segment.hpp"

namespace stereo {

struct StripeExtractionOptions {
  double noise_k = 2.5;           // threshold = noise_k * sigma(d), at least min_threshold_dn
  double min_threshold_dn = 6.0;  // DN
  int prominence_radius = 3;      // pixels: the peak must rise above both x - r and x + r
  double max_step_px = 1.5;       // largest x change from one row to the next within a segment
  int max_gap_rows = 1;           // rows a segment may miss and still continue
  double strong_factor = 1.6;     // a kept segment has a peak of at least this x threshold
  int min_length = 5;             // rows: shorter segments are dropped
  int smooth_rows = 2;            // x averaged over 2 * smooth_rows + 1 rows (0: raw centres)

  Expected<void> Validate() const;
};

struct StripeExtraction {
  std::vector<StripeSegment> segments;  // sorted by first row, then x; ids 0, 1, ...
  double noise_sigma_dn = 0.0;          // the robust noise estimate of d
  double threshold_dn = 0.0;            // the threshold used
  int peaks = 0;                        // stripe pixels found, before linking
  std::string empty_reason;             // why there are no segments, when there are none
};

// Extracts the stripe segments of one image. `ambient` may be empty (no projector-off image).
// Grey or colour 8-bit images (colour is converted to grey); an ambient image must have the
// stripe image's size. Errors: an empty or non-8-bit image, mismatched sizes, bad options. An
// image with no stripes (uniform, dark, tiny) is not an error: no segments, with the reason.
Expected<StripeExtraction> ExtractStripes(const cv::Mat& stripes, const cv::Mat& ambient,
                                          const StripeExtractionOptions& options = {});

}  // namespace stereo
