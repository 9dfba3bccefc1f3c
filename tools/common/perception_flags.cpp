#include "perception_flags.hpp"

namespace tools {

void AddPerceptionFlags(CLI::App& app, PerceptionFlags& flags) {
  stereo::PerceptionOptions& o = flags.options;
  app.add_option("--weights", flags.weights, "alpha for x position, y position, length: a,b,c")
      ->delimiter(',')
      ->expected(3);
  app.add_option("--epipolar", flags.epipolar, "endpoints (the paper's) | overlap")
      ->capture_default_str();
  app.add_option("--conflict", flags.conflict,
                 "the paper matcher's conflicts: regret (the paper's 2x2 rule) | lower")
      ->capture_default_str();
  app.add_option("--penalties", flags.penalties,
                 "paper (end-point midpoints, lengths) | shared (shared rows; see match.hpp)")
      ->capture_default_str();
  app.add_option("--uniqueness", flags.uniqueness,
                 "ordered matcher: segment (one-to-one) | row (one partner per row)")
      ->capture_default_str();
  app.add_option("--max-height", o.max_height_m,
                 "working volume: nothing higher above the table than this, metres")
      ->capture_default_str();
  app.add_option("--disparity-margin", o.disparity_margin_px,
                 "the working volume's disparity window widened by this, px")
      ->capture_default_str();
  app.add_flag("--paper-window", flags.paper_window,
               "the paper's constant disparity window (0, d) instead of the working volume");
  app.add_flag("--table-first", flags.table_first, "pairs on the table plane before the matcher");
  app.add_option("--noise-k", o.stripes.noise_k, "extraction threshold, noise sigmas")
      ->capture_default_str();
  app.add_option("--max-gap-rows", o.stripes.max_gap_rows, "rows a segment may miss")
      ->capture_default_str();
  app.add_option("--min-length", o.stripes.min_length, "shortest segment kept, rows")
      ->capture_default_str();
  app.add_option("--above-table", o.segmentation.above_table_m,
                 "points lower than this above the table are the table, metres")
      ->capture_default_str();
  app.add_option("--cluster-radius", o.segmentation.cluster_radius_m,
                 "two points closer than this are one object, metres")
      ->capture_default_str();
  app.add_option("--min-points", o.segmentation.min_points, "smallest blob, points")
      ->capture_default_str();
}

stereo::Expected<stereo::PerceptionOptions> PerceptionOptionsFrom(const PerceptionFlags& flags) {
  stereo::PerceptionOptions o = flags.options;
  if (!flags.weights.empty())
    o.match.alpha = {flags.weights[0], flags.weights[1], flags.weights[2]};
  if (flags.epipolar == "overlap") {
    o.match.epipolar = stereo::EpipolarRule::kRowOverlap;
  } else if (flags.epipolar == "endpoints") {
    o.match.epipolar = stereo::EpipolarRule::kEndPoints;
  } else {
    return stereo::Unexpected("--epipolar must be endpoints or overlap (got '" + flags.epipolar +
                              "')");
  }
  if (flags.conflict == "lower") {
    o.match.conflict = stereo::ConflictRule::kLowerPenalty;
  } else if (flags.conflict == "regret") {
    o.match.conflict = stereo::ConflictRule::kRegret;
  } else {
    return stereo::Unexpected("--conflict must be regret or lower (got '" + flags.conflict + "')");
  }
  if (flags.penalties == "shared") {
    o.match.penalties = stereo::PenaltyRule::kSharedRows;
  } else if (flags.penalties == "paper") {
    o.match.penalties = stereo::PenaltyRule::kPaper;
  } else {
    return stereo::Unexpected("--penalties must be paper or shared (got '" + flags.penalties +
                              "')");
  }
  if (flags.uniqueness == "row") {
    o.match.uniqueness = stereo::Uniqueness::kRow;
  } else if (flags.uniqueness == "segment") {
    o.match.uniqueness = stereo::Uniqueness::kSegment;
  } else {
    return stereo::Unexpected("--uniqueness must be segment or row (got '" + flags.uniqueness +
                              "')");
  }
  o.use_working_volume = !flags.paper_window;
  o.table_first = flags.table_first;
  if (auto v = o.Validate(); !v) return v.error();
  return o;
}

}  // namespace tools
