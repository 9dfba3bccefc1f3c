// StripeSegment: one nearly vertical run of stripe pixels in one image, the unit the paper's
// line-segment pair match works on.
//
// Paper, "Line-segment pair match": the segment sets L^l = {L^l_s} (s = 1..S) and L^r = {L^r_t}
// (t = 1..T). A segment covers the consecutive rows y_first .. y_last and keeps one sub-pixel x
// per row (pixel (0, 0) is the centre of the top-left pixel; docs/conventions.md). Rows are
// epipolar lines of a parallel (or rectified) rig, so the rows of a true pair overlap.
#pragma once

#include <vector>

namespace stereo {

struct StripeSegment {
  int id = 0;               // index in its image's segment list
  int y_first = 0;          // first row
  std::vector<float> x;     // sub-pixel x of rows y_first, y_first + 1, ...
  std::vector<float> peak;  // stripe brightness above the background at each row (DN)

  int length() const { return static_cast<int>(x.size()); }  // rows
  int y_last() const { return y_first + length() - 1; }
  float x_at(int y) const { return x[y - y_first]; }
  bool covers(int y) const { return y >= y_first && y <= y_last(); }
};

}  // namespace stereo
