#include "residual_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

#include "common/picture.hpp"

namespace tools {
namespace {

const cv::Scalar kRed(60, 60, 255);
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGrey(150, 150, 150);

std::string Text(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// The magnification that draws the 95th-percentile residual 40 px long.
double Magnification(const stereo::Calibration& c) {
  std::vector<double> lengths;
  for (const stereo::ViewFit& v : c.views) {
    for (const auto* side : {&v.residual_left, &v.residual_right}) {
      for (const Eigen::Vector2d& r : *side) lengths.push_back(r.norm());
    }
  }
  if (lengths.empty()) return 1.0;
  std::sort(lengths.begin(), lengths.end());
  const double p95 = lengths[lengths.size() * 95 / 100];
  return p95 > 0 ? std::max(1.0, std::round(40.0 / p95)) : 1.0;
}

void DrawVectors(cv::Mat& panel, const stereo::Calibration& c, bool right, double gain) {
  for (std::size_t v = 0; v < c.views.size(); ++v) {
    const stereo::ViewFit& fit = c.views[v];
    const auto& residuals = right ? fit.residual_right : fit.residual_left;
    const auto& corners = right ? fit.corners_right : fit.corners_left;
    const auto& outliers = right ? fit.outlier_right : fit.outlier_left;
    const cv::Scalar colour = fit.rejected ? kRed : PairColour(static_cast<int>(v) + 1);
    for (std::size_t i = 0; i < residuals.size() && i < corners.size(); ++i) {
      const cv::Point2f from = corners[i];
      const cv::Point2f to(from.x + static_cast<float>(gain * residuals[i].x()),
                           from.y + static_cast<float>(gain * residuals[i].y()));
      cv::line(panel, from, to, colour, 1, cv::LINE_AA);
      cv::circle(panel, from, 1, colour, cv::FILLED, cv::LINE_AA);
      if (i < outliers.size() && outliers[i]) cv::circle(panel, from, 5, kRed, 1, cv::LINE_AA);
    }
  }
  const std::string label = std::string(right      ? "right"
                                        : c.stereo ? "left"
                                                   : "camera") +
                            ": residuals x" + Text("%.0f", gain) + ", RMS " +
                            Text("%.3f px", right ? c.right.rms_px : c.left.rms_px);
  cv::putText(panel, label, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, kWhite, 1, cv::LINE_AA);
}

// Bars of each view's RMS: left camera then right camera, rejected views in red.
cv::Mat BarChart(const stereo::Calibration& c, int width, double reject_factor) {
  constexpr int kHeight = 220, kTop = 30, kBottom = 40;
  cv::Mat chart(kHeight, width, CV_8UC3, cv::Scalar(30, 30, 30));
  double top = 0.0;
  std::vector<double> used;
  for (const auto& v : c.views) {
    top = std::max({top, v.rms_left_px, v.rms_right_px});
    if (!v.rejected) used.push_back(v.rms_px);
  }
  if (c.views.empty() || top <= 0.0) return chart;
  top *= 1.1;
  const double plot_height = kHeight - kTop - kBottom;
  const auto y_of = [&](double rms) {
    return static_cast<int>(std::lround(kHeight - kBottom - plot_height * rms / top));
  };
  const double slot = static_cast<double>(width - 20) / c.views.size();
  for (std::size_t v = 0; v < c.views.size(); ++v) {
    const stereo::ViewFit& fit = c.views[v];
    const int x0 = static_cast<int>(10 + v * slot);
    const int bar = std::max(2, static_cast<int>(slot * (c.stereo ? 0.4 : 0.8)));
    const cv::Scalar colour = fit.rejected ? kRed : PairColour(static_cast<int>(v) + 1);
    cv::rectangle(chart, {x0, y_of(fit.rms_left_px)}, {x0 + bar, y_of(0)}, colour, cv::FILLED);
    if (c.stereo) {
      cv::rectangle(chart, {x0 + bar + 1, y_of(fit.rms_right_px)}, {x0 + 2 * bar, y_of(0)},
                    colour * 0.6, cv::FILLED);
    }
    std::string name = fit.name.substr(0, fit.name.find('.'));
    if (name.size() > 8) name = name.substr(name.size() - 8);
    cv::putText(chart, name, {x0, kHeight - kBottom + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
                fit.rejected ? kRed : kWhite, 1, cv::LINE_AA);
  }
  std::sort(used.begin(), used.end());
  const double median = used.empty() ? 0.0 : used[used.size() / 2];
  cv::line(chart, {0, y_of(median)}, {width, y_of(median)}, kGrey, 1, cv::LINE_AA);
  std::string title = "per-view RMS (px; " + std::string(c.stereo ? "left, right; " : "") +
                      "grey: median " + Text("%.3f", median);
  if (reject_factor > 0) {
    const double limit = reject_factor * median;
    if (limit < top) cv::line(chart, {0, y_of(limit)}, {width, y_of(limit)}, kRed, 1);
    title += ", red: rejection limit " + Text("%.3f", limit);
  }
  cv::putText(chart, title + ")", {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, kWhite, 1, cv::LINE_AA);
  cv::putText(chart, "0 .. " + Text("%.2f px", top), {8, kHeight - 8}, cv::FONT_HERSHEY_SIMPLEX,
              0.4, kGrey, 1, cv::LINE_AA);
  return chart;
}

}  // namespace

cv::Mat ResidualPlot(const stereo::Calibration& c, const std::vector<cv::Mat>& backgrounds,
                     double reject_factor) {
  const double gain = Magnification(c);
  std::vector<cv::Mat> panels;
  for (int side = 0; side < (c.stereo ? 2 : 1); ++side) {
    cv::Mat panel(c.image_size, CV_8UC3, cv::Scalar(0, 0, 0));
    if (side < static_cast<int>(backgrounds.size()) && backgrounds[side].size() == c.image_size) {
      const cv::Mat& image = backgrounds[side];
      if (image.channels() == 1) {
        cv::cvtColor(image, panel, cv::COLOR_GRAY2BGR);
      } else {
        panel = image.clone();
      }
      panel *= 0.35;
    }
    DrawVectors(panel, c, side == 1, gain);
    panels.push_back(panel);
  }
  cv::Mat top;
  cv::hconcat(panels, top);
  cv::Mat plot;
  cv::vconcat(top, BarChart(c, top.cols, reject_factor), plot);
  return plot;
}

}  // namespace tools
