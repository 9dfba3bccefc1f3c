// stripe-synth marker-run: renders the arm's marker run through the renderer's rig and writes
// what `stereo-calib dlt --points` reads, with the truth to check its matrices against.
//
//   stripe-synth marker-run --out /tmp/run --seed 1
//   stereo-calib dlt --points /tmp/run/marker_run.csv --json /tmp/dlt.json
//
// The folder holds marker_run.csv (X,Y,Z,u_left,v_left,u_right,v_right: the marker's centre in
// the robot frame and the pixels DetectMarker found, one row per position found in both
// cameras), marker_run.json (the true cameras, P_left and P_right, every position with its true
// and detected pixels or why it was not found, and the settings), and images/ (each rendered
// image, unless --no-images). It is built beside its destination and renamed into place.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "synth/marker_run.hpp"

namespace tools {

struct MarkerRunArgs {
  std::filesystem::path out;
  std::uint64_t seed = 1;
  synth::MarkerRunOptions options;
  bool images = true;
  bool overwrite = false;
  bool quiet = false;
  std::vector<std::string> command;  // the command line, recorded in marker_run.json
};

// Renders and writes the run; returns the tool's exit code (2 with one line on stderr for bad
// options or an unusable folder, nothing written then).
int RunMarkerRun(const MarkerRunArgs& args);

}  // namespace tools
