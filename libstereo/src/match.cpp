// The segment matcher's entry point: matcher names, option checks, and the pipeline
// summaries -> candidates -> matcher.
#include "stereo/match.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "match_internal.hpp"

namespace stereo {
namespace {

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

bool FiniteBound(const DisparityBound& b) {
  return std::isfinite(b.constant_px) && std::isfinite(b.per_x) && std::isfinite(b.per_y);
}

bool ConstantBound(const DisparityBound& b) { return b.per_x == 0.0 && b.per_y == 0.0; }

}  // namespace

Expected<Matcher> ParseMatcher(std::string_view name) {
  for (const Matcher m : {Matcher::kPaper, Matcher::kAssignment, Matcher::kOrdered}) {
    if (name == MatcherName(m)) return m;
  }
  return Unexpected("unknown matcher '" + std::string(name) +
                    "': expected paper, assignment or ordered");
}

const char* MatcherName(Matcher matcher) {
  switch (matcher) {
    case Matcher::kPaper:
      return "paper";
    case Matcher::kAssignment:
      return "assignment";
    case Matcher::kOrdered:
      return "ordered";
  }
  return "unknown";
}

Expected<void> MatchOptions::Validate() const {
  for (int l = 0; l < 3; ++l) {
    if (!std::isfinite(alpha[l]) || alpha[l] < 0.0) {
      return Unexpected("MatchOptions.alpha[" + std::to_string(l) + "] = " + Number(alpha[l]) +
                        ": a weight must be a finite number >= 0");
    }
  }
  if (alpha[0] == 0.0 && alpha[1] == 0.0 && alpha[2] == 0.0) {
    return Unexpected("MatchOptions.alpha = (0, 0, 0): at least one weight must be > 0");
  }
  if (epipolar != EpipolarRule::kEndPoints && epipolar != EpipolarRule::kRowOverlap) {
    return Unexpected("MatchOptions.epipolar = " + std::to_string(static_cast<int>(epipolar)) +
                      ": not an EpipolarRule");
  }
  if (!std::isfinite(epipolar_tolerance_px) || epipolar_tolerance_px < 0.0) {
    return Unexpected("MatchOptions.epipolar_tolerance_px = " + Number(epipolar_tolerance_px) +
                      ": must be finite and >= 0");
  }
  if (conflict != ConflictRule::kRegret && conflict != ConflictRule::kLowerPenalty) {
    return Unexpected("MatchOptions.conflict = " + std::to_string(static_cast<int>(conflict)) +
                      ": not a ConflictRule");
  }
  if (!(min_row_overlap > 0.0 && min_row_overlap <= 1.0)) {
    return Unexpected("MatchOptions.min_row_overlap = " + Number(min_row_overlap) +
                      ": must be in (0, 1]");
  }
  if (!FiniteBound(disparity.min)) {
    return Unexpected("MatchOptions.disparity.min: its three coefficients must be finite");
  }
  if (!FiniteBound(disparity.max)) {
    return Unexpected("MatchOptions.disparity.max: its three coefficients must be finite");
  }
  if (ConstantBound(disparity.max) && !(disparity.max.constant_px > 0.0)) {
    return Unexpected("MatchOptions.disparity.max = " + Number(disparity.max.constant_px) +
                      " px: the disparity bound d must be > 0");
  }
  if (ConstantBound(disparity.min) && ConstantBound(disparity.max) &&
      !(disparity.max.constant_px > disparity.min.constant_px)) {
    return Unexpected("MatchOptions.disparity: max (" + Number(disparity.max.constant_px) +
                      " px) must exceed min (" + Number(disparity.min.constant_px) + " px)");
  }
  if (support.enabled) {
    if (!FiniteBound(support.plane)) {
      return Unexpected("MatchOptions.support.plane: a coefficient is not finite");
    }
    if (!std::isfinite(support.tolerance_px) || !(support.tolerance_px > 0.0)) {
      return Unexpected("MatchOptions.support.tolerance_px = " + Number(support.tolerance_px) +
                        ": must be a finite number > 0");
    }
    if (!(support.min_fraction > 0.0 && support.min_fraction <= 1.0)) {
      return Unexpected("MatchOptions.support.min_fraction = " + Number(support.min_fraction) +
                        ": must be in (0, 1]");
    }
    if (support.min_rows < 1) {
      return Unexpected("MatchOptions.support.min_rows = " + std::to_string(support.min_rows) +
                        ": must be >= 1");
    }
  }
  if (ordered_row_step < 1) {
    return Unexpected("MatchOptions.ordered_row_step = " + std::to_string(ordered_row_step) +
                      ": must be >= 1");
  }
  if (!std::isfinite(no_match_gate) || !(no_match_gate > 0.0)) {
    return Unexpected("MatchOptions.no_match_gate = " + Number(no_match_gate) +
                      ": must be finite and > 0");
  }
  return {};
}

namespace match_internal {

std::vector<SegmentPair> SortedByLeft(std::vector<SegmentPair> pairs) {
  std::sort(pairs.begin(), pairs.end(), [](const SegmentPair& a, const SegmentPair& b) {
    return a.left < b.left || (a.left == b.left && a.right < b.right);
  });
  return pairs;
}

}  // namespace match_internal

Expected<CandidateSet> FindCandidates(std::span<const StripeSegment> left,
                                      std::span<const StripeSegment> right,
                                      const MatchOptions& options) {
  if (auto valid = options.Validate(); !valid) return valid.error();
  const bool bounds = options.epipolar == EpipolarRule::kRowOverlap;
  auto left_summary = match_internal::Summarise(left, "left", bounds);
  if (!left_summary) return left_summary.error();
  auto right_summary = match_internal::Summarise(right, "right", bounds);
  if (!right_summary) return right_summary.error();
  return match_internal::Candidates(*left_summary, *right_summary, options);
}

Expected<MatchResult> MatchSegments(std::span<const StripeSegment> left,
                                    std::span<const StripeSegment> right,
                                    const MatchOptions& options, Matcher matcher) {
  if (auto valid = options.Validate(); !valid) return valid.error();
  if (matcher != Matcher::kPaper && matcher != Matcher::kAssignment &&
      matcher != Matcher::kOrdered) {
    return Unexpected("MatchSegments: matcher " + std::to_string(static_cast<int>(matcher)) +
                      " is not a Matcher");
  }
  const bool bounds = options.epipolar == EpipolarRule::kRowOverlap;
  auto left_summary = match_internal::Summarise(left, "left", bounds);
  if (!left_summary) return left_summary.error();
  auto right_summary = match_internal::Summarise(right, "right", bounds);
  if (!right_summary) return right_summary.error();

  MatchResult result;
  if (left.empty() || right.empty()) {
    result.empty_reason = left.empty() && right.empty() ? "no segments in either image"
                          : left.empty()                ? "no left segments"
                                                        : "no right segments";
    return result;
  }
  CandidateSet candidates = match_internal::Candidates(*left_summary, *right_summary, options);
  result.counts = candidates.counts;
  if (candidates.pairs.empty()) {
    result.empty_reason = "none of the " + std::to_string(candidates.counts.pairs) +
                          " pairs meets the epipolar and disparity constraints";
    return result;
  }
  std::vector<SegmentPair> on_support;
  if (options.support.enabled) {
    on_support = match_internal::SupportPlanePairs(*left_summary, *right_summary, candidates.pairs,
                                                   options.support);
    result.counts.on_support = static_cast<int>(on_support.size());
    std::vector<char> left_used(left.size(), 0), right_used(right.size(), 0);
    for (const SegmentPair& p : on_support) left_used[p.left] = right_used[p.right] = 1;
    std::erase_if(candidates.pairs, [&](const SegmentPair& c) {
      return left_used[c.left] != 0 || right_used[c.right] != 0;
    });
  }
  switch (matcher) {
    case Matcher::kPaper:
      result.pairs = AdjustToOneToOne(candidates.pairs, options.conflict);
      break;
    case Matcher::kAssignment:
      result.pairs = match_internal::AssignByComponents(candidates.pairs, options.no_match_gate,
                                                        &result.counts.components);
      break;
    case Matcher::kOrdered:
      result.pairs = match_internal::OrderedMatch(*left_summary, *right_summary, candidates.pairs,
                                                  options.no_match_gate, options.ordered_row_step,
                                                  options.uniqueness, &result.counts.components);
      break;
  }
  if (!on_support.empty()) {
    result.pairs.insert(result.pairs.end(), on_support.begin(), on_support.end());
    result.pairs = match_internal::SortedByLeft(std::move(result.pairs));
  }
  if (result.pairs.empty()) {
    result.empty_reason =
        matcher == Matcher::kOrdered
            ? "no candidate both shares rows and has a total penalty below no_match_gate = " +
                  Number(options.no_match_gate)
            : "no candidate's total penalty is below no_match_gate = " +
                  Number(options.no_match_gate);
  }
  return result;
}

}  // namespace stereo
