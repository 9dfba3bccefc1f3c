#include "perception_flags.hpp"

#include <map>
#include <string>

namespace tools {

void AddPerceptionFlags(CLI::App& app, PerceptionFlags& flags) {
  stereo::PerceptionOptions& o = flags.options;
  app.add_option("--weights", flags.weights, "alpha for x position, y position, length: a,b,c")
      ->delimiter(',')
      ->expected(3);
  // The rule options name their choices; CLI11 turns the word into the enum (or refuses it).
  using stereo::ConflictRule, stereo::EpipolarRule, stereo::PenaltyRule, stereo::Uniqueness;
  app.add_option("--epipolar", o.match.epipolar, "endpoints (the paper's) | overlap")
      ->transform(CLI::CheckedTransformer(std::map<std::string, EpipolarRule>{
          {"endpoints", EpipolarRule::kEndPoints}, {"overlap", EpipolarRule::kRowOverlap}}))
      ->option_text("endpoints|overlap=overlap")
      ->default_str("overlap");
  app.add_option("--conflict", o.match.conflict,
                 "the paper matcher's conflicts: regret (the paper's 2x2 rule) | lower")
      ->transform(CLI::CheckedTransformer(std::map<std::string, ConflictRule>{
          {"regret", ConflictRule::kRegret}, {"lower", ConflictRule::kLowerPenalty}}))
      ->option_text("regret|lower=lower")
      ->default_str("lower");
  app.add_option("--penalties", o.match.penalties,
                 "paper (end-point midpoints, lengths) | shared (shared rows; see match.hpp)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, PenaltyRule>{
          {"paper", PenaltyRule::kPaper}, {"shared", PenaltyRule::kSharedRows}}))
      ->option_text("paper|shared=shared")
      ->default_str("shared");
  app.add_option("--uniqueness", o.match.uniqueness,
                 "ordered matcher: segment (one-to-one) | row (one partner per row)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, Uniqueness>{
          {"segment", Uniqueness::kSegment}, {"row", Uniqueness::kRow}}))
      ->option_text("segment|row=row")
      ->default_str("row");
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
  app.add_option("--max-along-stripe", o.segmentation.cluster_max_along_stripe_m,
                 "points of different stripes are joined only this far apart along their "
                 "stripes (side by side), metres; 0: Euclidean clustering")
      ->capture_default_str();
  app.add_option("--min-points", o.segmentation.min_points, "smallest blob, points")
      ->capture_default_str();
  app.add_option("--min-points-wide", o.segmentation.min_points_wide,
                 "smallest blob at least --min-width across both ways, points")
      ->capture_default_str();
  app.add_option("--min-polylines", o.segmentation.min_polylines,
                 "a blob's points come from at least this many stripes")
      ->capture_default_str();
  app.add_option("--min-width", o.segmentation.min_width_m, "see --min-points-wide, metres")
      ->capture_default_str();
  app.add_option("--max-row-step", o.segmentation.max_row_step_m,
                 "a point this far from its stripe's points on both neighbouring rows is "
                 "dropped (a depth jump), metres; 0 keeps every point")
      ->capture_default_str();
  app.add_flag("--no-thin-objects{false}", o.segmentation.find_thin_objects,
               "no second pass for thin objects below --above-table (straws)");
  app.add_flag("--no-ridges{false}", o.find_ridges,
               "no thin objects from the ambient images' ridges (straws along the stripes)");
  app.add_flag("--no-ambient-averaging{false}", o.average_ambient_rows,
               "ridges along the stripes from the ambient images as they are, not averaged over "
               "3 rows");
  app.add_flag("--no-cross-ridges{false}", o.find_cross_ridges,
               "no thin objects from the left ambient image's ridges across the stripes "
               "(straws crossing the stripes)");
  app.add_option("--thin-noise-k", o.segmentation.thin_noise_k,
                 "a thin object's points stand this many table-noise sigmas high")
      ->capture_default_str();
}

stereo::Expected<stereo::PerceptionOptions> PerceptionOptionsFrom(const PerceptionFlags& flags) {
  stereo::PerceptionOptions o = flags.options;
  if (!flags.weights.empty())
    o.match.alpha = {flags.weights[0], flags.weights[1], flags.weights[2]};
  o.use_working_volume = !flags.paper_window;
  o.table_first = flags.table_first;
  if (auto v = o.Validate(); !v) return v.error();
  return o;
}

}  // namespace tools
