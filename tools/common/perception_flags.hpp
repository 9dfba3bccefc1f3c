// The perception pipeline's command-line options, shared by stripe-match and stripe-eval: the
// same flag means the same thing in both, with the library's defaults (stereo/perception.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "stereo/expected.hpp"
#include "stereo/perception.hpp"

namespace tools {

struct PerceptionFlags {
  stereo::PerceptionOptions options;
  std::vector<double> weights;  // empty: the defaults
  bool table_first = false;
  bool paper_window = false;
};

// Adds --weights, --epipolar, --conflict, --penalties, --uniqueness, --max-height,
// --disparity-margin, --paper-window, --table-first and the extraction and segmentation options.
// (--matcher is the tool's own: stripe-eval takes several.)
void AddPerceptionFlags(CLI::App& app, PerceptionFlags& flags);

// The options the flags describe, or an Error naming the bad flag and value.
stereo::Expected<stereo::PerceptionOptions> PerceptionOptionsFrom(const PerceptionFlags& flags);

}  // namespace tools
