// Ground truth for stripe extraction and matching, computed from the geometry (not the pixels).
//
// For every image row, the sub-pixel x where each projector stripe plane meets the visible,
// projector-lit surface; these crossings are linked across rows into segments the way figural
// continuity links stripe pixels (same stripe, same object, no jump in x or in depth), and left
// and right segments that cover the same stretch of the same stripe on the same object are the
// true pairs.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "stereo/truth.hpp"
#include "synth/rig.hpp"
#include "synth/shapes.hpp"

namespace synth {

struct StripeCrossing {
  int stripe = 0;
  int object = 0;
  int primitive = 0;
  int y = 0;                                        // image row
  double x = 0.0;                                   // sub-pixel column
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // the surface point (world)
};

struct SegmentLinking {
  double max_dx_px = 1.5;     // largest x step between consecutive rows of one segment
  double max_step_m = 0.008;  // largest 3D step between consecutive rows (a depth jump splits)
  int min_rows = 2;           // shorter segments are left out of the truth
};

// A truth segment with the surface point of each of its rows.
struct SegmentWithPoints {
  stereo::TruthSegment segment;
  std::vector<Eigen::Vector3d> points;
};

// Every stripe crossing visible in `camera`, row by row, left to right.
std::vector<StripeCrossing> FindStripeCrossings(const PinholeCamera& camera, const World& world,
                                                const StripeProjector& projector);

// Links crossings (sorted by row, then x) into segments; ids are first_id, first_id + 1, ...
std::vector<SegmentWithPoints> LinkCrossings(const std::vector<StripeCrossing>& crossings,
                                             const SegmentLinking& linking, int first_id);

// Left/right segments on the same stripe and object whose stretches along the stripe overlap
// by at least `min_overlap` of the shorter one.
std::vector<stereo::TruthPair> TruePairs(const std::vector<SegmentWithPoints>& left,
                                         const std::vector<SegmentWithPoints>& right,
                                         const StripeProjector& projector,
                                         double min_overlap = 0.3);

}  // namespace synth
