// Corner rejection's test: the Hampel identifier on reprojection residuals.
//
// For residuals that are Gaussian with standard deviation sigma per coordinate, the median of
// |r_x| and |r_y| is sigma x Phi^-1(3/4) = 0.6745 sigma, so sigma = 1.4826 x that median: an
// estimate that outliers move only through their count (up to half the residuals may be
// outliers), unlike the RMS, which one bad corner inflates. A coordinate beyond k sigma is an
// outlier (Hampel's identifier; k = 3 is the usual choice: Leys et al., "Detecting outliers: do
// not use standard deviation around the mean, use absolute deviation around the median", J.
// Experimental Social Psychology 2013). A corner is an outlier when either coordinate is one;
// the chance of that for a Gaussian inlier at k = 3 is 1 - (1 - 0.0027)^2 = 0.54 %.
#include <algorithm>
#include <cmath>

#include "calibrate_internal.hpp"

namespace stereo::internal {

CornerOutliers FindCornerOutliers(const std::vector<const std::vector<Eigen::Vector2d>*>& sets,
                                  double k) {
  constexpr double kMadToSigma = 1.482602218505602;  // 1 / Phi^-1(3/4)
  std::vector<double> magnitudes;
  for (const auto* set : sets) {
    for (const Eigen::Vector2d& r : *set) {
      magnitudes.push_back(std::abs(r.x()));
      magnitudes.push_back(std::abs(r.y()));
    }
  }
  CornerOutliers out;
  out.outlier.resize(sets.size());
  if (magnitudes.empty()) return out;
  const std::size_t n = magnitudes.size();
  std::nth_element(magnitudes.begin(), magnitudes.begin() + n / 2, magnitudes.end());
  double median = magnitudes[n / 2];
  if (n % 2 == 0) {
    median = 0.5 * (median + *std::max_element(magnitudes.begin(), magnitudes.begin() + n / 2));
  }
  out.sigma_px = kMadToSigma * median;
  out.threshold_px = k * out.sigma_px;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    for (const Eigen::Vector2d& r : *sets[s]) {
      out.outlier[s].push_back(std::max(std::abs(r.x()), std::abs(r.y())) > out.threshold_px);
    }
  }
  return out;
}

}  // namespace stereo::internal
