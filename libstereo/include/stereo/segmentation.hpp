// 3D segmentation: the triangulated stripe points grouped into objects ("blobs") standing on the
// table, each with its pose and size.
//
// Paper, "Post-matching processing and 3D segmentation": the 3D segments are clustered with a
// Euclidean measure into objects, and the angle of each object to the world X axis is computed.
// The paper clusters the end points E+- of each 3D segment; here every point above the table is
// clustered (end points alone lose thin objects whose stripes are a few rows long), with the
// points of one polyline that are consecutive and close joined from the start; points of
// different stripes are joined only side by side (cluster_max_along_stripe_m: two objects in a
// row along the stripes stay apart). Table points are removed by the known table height.
// Neighbours are found through a hash grid whose cell is the clustering radius, and joined with
// union-find: O(n) for the few thousand points of a frame.
// Per blob: the minimum-area rectangle of its points' footprint on the table (OpenCV's
// minAreaRect) gives the yaw (its own x axis to world X, in (-pi/2, pi/2]) and the size along
// its own x and y; the height above the table is the highest point's. World frame, metres,
// radians (docs/conventions.md).
//
// Thin objects lying on the table (a straw, 5 to 8 mm thick) stay below `above_table_m`, which
// must clear the table's noise at the far side of the workspace. A second pass finds them from
// the points the first left over: a point is raised when its height exceeds k times the table's
// noise at its distance from the cameras (the robust spread of the table points in bands of
// range, measured in the frame itself: the noise grows with range). Points near a polyline's ends
// are never raised (most outliers of the table lie within a few rows of a stripe's end), nor
// points near a blob (the foot of an object's side). The raised points are clustered with a wider
// radius (crossings of a thin object by neighbouring stripes are several centimetres apart); of
// each cluster, the points along its best line (a thin object lying on the table is straight)
// are a thin object when there are enough of them, from several polylines, over enough length.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "stereo/expected.hpp"
#include "stereo/triangulate.hpp"

namespace stereo {

struct SegmentationOptions {
  double table_z = 0.0;          // world Z of the table top, metres
  double above_table_m = 0.006;  // points lower than this above the table are the table
  // Two points closer than this are one object. It must exceed the spacing of neighbouring
  // stripes on a surface (about 2 cm at 1 m for the renderer's projector, over 3 cm on the far
  // side of a cylinder 1.3 m away), or an object falls apart stripe by stripe. On the
  // 100-scene tuning set 3.5 cm splits 5 objects of 458 and merges 10, against 25 and 7 at 3 cm.
  double cluster_radius_m = 0.035;
  // Two points of different stripes (or of one stripe's pieces either side of a gap) are joined
  // only when side by side: the offset from one to the other along each one's stripe (the 3D
  // direction of its polyline over 2 rows either way) is at most this. Neighbouring stripes on
  // one surface run side by side; two objects in a row along the stripes, or a tall object in
  // front of another, come within cluster_radius_m only end to end or across a corner, and stay
  // apart. 0: plain Euclidean clustering (the paper's). Chosen on the tuning set (seeds
  // 5000..5199): every value from 2 to 10 mm gave the same 179 scenes whole (175 at 0); 6 mm is the
  // middle.
  double cluster_max_along_stripe_m = 0.006;
  double max_range_m = 3.0;  // points farther from the origin are dropped as outliers
  int min_points = 40;       // smaller clusters are noise, unless ...
  // ... they have at least min_points_wide points and a footprint at least min_width_m across
  // both ways: two stripes or more (a small ball far away). The points of one stripe, or of
  // pieces of one, make a line on the table, as do most stray pairs.
  int min_points_wide = 25;
  double min_width_m = 0.02;
  // A blob's points come from at least this many polylines: the points of one stripe alone are
  // a wrong pair strung through the air, or a piece of an object the other stripes make a blob of
  // (on the tuning set, 2 drops 4 spurious blobs and 4 splits, and loses 2 objects).
  int min_polylines = 2;
  // A point farther than this from its polyline's points on both neighbouring rows (or on the
  // one there is) is dropped before clustering. Where a stripe runs over a depth edge without a
  // break in the image, the rows at the edge triangulate to points strung across the gap, 1 cm
  // or more apart row by row, that chain the objects on either side into one blob. A row spans
  // 1.1 to 1.9 mm of a surface facing the cameras at the workspace's 0.8 to 1.3 m; 4 mm is a
  // surface turned to within about 25 degrees of the line of sight. 0 keeps every point.
  double max_row_step_m = 0.004;

  // Thin objects below above_table_m (see the top of this file). The defaults were chosen on
  // 200 scenes with renderer seeds 5000..5199; with them, on held-out seeds, see
  // docs/perception.md.
  bool find_thin_objects = true;
  // The cameras' centre (world frame, metres): the noise is measured in bands of distance from
  // it. Without it, one band (the whole table).
  std::optional<Eigen::Vector3d> viewpoint;
  double thin_noise_k = 2.5;  // raised: height > max(min height, k sigma(range))
  double thin_min_height_m = 0.002;
  double thin_max_height_m = 0.03;  // taller left-over points are noise, not a thin object
  int thin_end_rows = 5;            // rows at either end of a polyline that are never raised
  // Raised points this close (XY) to a blob are its foot: a low object's edge (a book's) leaves
  // raised table points 2 to 3 cm out, which made thin objects of 12 to 17 points (tuning sets
  // 5000.., 6000.., 6200..: 2 cm 183 + 186 + 184 scenes whole, 2.5 cm 184 + 187 + 184, 3 cm the
  // same with one spurious blob fewer, 3.5 cm 181 on the third).
  double thin_clearance_m = 0.025;
  double thin_cluster_radius_m = 0.06;
  int thin_min_points = 12;
  int thin_min_polylines = 3;            // stripes crossing it
  double thin_max_polyline_share = 0.8;  // no one polyline holds more of its points, unless
  double thin_whole_polyline_share =
      0.8;                          // ... that share of the polyline's inner points is raised
  double thin_min_length_m = 0.06;  // extent along its principal axis
  double thin_line_band_m = 0.005;  // its points lie this close to one line (it is straight)
  // 80 % of its points lie lower than this: a thin object lying on the table is no thicker,
  // while a cluster of wrong pairs' points or an object's tail scatters higher (tuning set: the
  // straws' 80th percentiles 7.4 mm at most, the false thin objects' 8.3 to 11.4 mm but one).
  double thin_max_typical_height_m = 0.008;

  // Ridges (AddRidgeObjects): a triangulated ridge of the ambient images is a thin object when
  // at least ridge_min_share of its points from the first to the last between the two heights,
  // and ridge_min_points, lie between them, along one line (thin_line_band_m) over at least
  // ridge_min_length_m, and none comes within thin_clearance_m of a solid blob's footprint (a
  // highlight on a can). A thin blob within thin_clearance_m of it and within 20 degrees of its
  // direction is the same object, found already, and the ridge is dropped; one that runs across
  // it is dropped instead.
  double ridge_min_height_m = 0.001;
  double ridge_max_height_m = 0.015;
  int ridge_min_points = 15;
  double ridge_min_share = 0.8;
  double ridge_min_length_m = 0.04;
  // Pieces of one ridge (or cross ridge) that lie on one line (thin_line_band_m) with at most
  // this gap between them end to end are one object. A faint straw's ridge breaks where the
  // table's texture or a stripe's edge masks it, and the rows a piece keeps are only those both
  // images cover, so gaps of 4 to 6 cm are common (tuning set 6000..: 3 cm left 2 straws split
  // that 7 cm joins, 5 cm one of them; 10 cm joins nothing more).
  double ridge_join_gap_m = 0.07;

  Expected<void> Validate() const;
};

// Cross ridges (AddCrossRidgeObjects): a thin object lying across the stripes is a bright line
// of the ambient image running from column to column, which the stripes cross. Found column by
// column (ExtractCrossRidges: the ridge extraction on the transposed image), a ridge whose mean
// brightness stands min_contrast_dn above the pixels 3 rows away on both sides (a line, not the
// edge of a bright face) is a thin object when the stripe points on it (within max_rows rows of
// it in the left image, in no blob) come from at least min_crossings polylines, the median of
// the crossings' points lies between min_height_m and the segmentation's ridge_max_height_m,
// those points lie along one line (thin_line_band_m) over at least
// ridge_min_length_m, and none comes within thin_clearance_m of a blob. A crossing's point is the
// one on the row nearest the ridge's centre there. Chosen on 200 scenes with renderer seeds
// 5000..5199; the crossing's point, the join gap and the clearance on 600 (5000.., 6000..,
// 6200..).
struct CrossRidgeOptions {
  double min_contrast_dn = 4.0;  // mean over the ridge, against the pixels 3 rows away each side
  double max_rows = 2.5;
  int min_crossings = 3;
  double min_height_m = 0.002;

  Expected<void> Validate() const;
};

struct Blob {
  int id = 0;
  // Centre of the fitted box: the footprint rectangle's centre at half the height.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double yaw = 0.0;                                // own x axis to world X, (-pi/2, pi/2]
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // along own x, own y, and the height
  double height = 0.0;                             // highest point above the table
  int points = 0;
  std::vector<Eigen::Vector2d> footprint_hull;  // convex hull of the footprint (world XY)
};

struct Segmentation {
  std::vector<Blob> blobs;  // largest first, then the thin objects; ids 0, 1, ...
  int table_points = 0;
  int outliers = 0;
  int jump_points = 0;          // dropped by max_row_step_m
  int thin_objects = 0;         // blobs found by the thin-object pass (counted in `blobs`)
  int ridge_objects = 0;        // of those, found from the ambient images' ridges
  int cross_ridge_objects = 0;  // of those, from the left ambient image's cross ridges
  // For each input point (polylines in order, then their points): its blob id, or -1 (table,
  // outlier or noise cluster).
  std::vector<int> labels;
};

Expected<Segmentation> SegmentObjects(std::span<const StripePolyline> polylines,
                                      const SegmentationOptions& options);

// Thin objects from triangulated ridges of the ambient images (see ridge_* above), appended to
// out.blobs and counted in out.thin_objects and out.ridge_objects; pieces of one ridge that lie
// on one line within ridge_join_gap_m of each other end to end are one object. The thin pass's
// blobs that a ridge object runs across are removed (their points labelled -1, the later blobs'
// ids one less). `out` holds the thin pass's blobs last (as SegmentObjects leaves them);
// `options` as given to SegmentObjects (valid).
void AddRidgeObjects(std::span<const StripePolyline> ridges, const SegmentationOptions& options,
                     Segmentation& out);

// Thin objects across the stripes (see CrossRidgeOptions): `cross_ridges` from
// ExtractCrossRidges of the left ambient image (rows are its columns), `left` the left image's
// stripe segments and `polylines` their triangulated pairs (in the same pixels), `out` their
// segmentation. The objects are appended to out.blobs, their stripe points labelled, and counted
// in out.thin_objects and out.cross_ridge_objects; pieces of one line are joined as in
// AddRidgeObjects. `options` as given to SegmentObjects (valid).
void AddCrossRidgeObjects(std::span<const StripeSegment> cross_ridges,
                          std::span<const StripeSegment> left,
                          std::span<const StripePolyline> polylines, const CrossRidgeOptions& cross,
                          const SegmentationOptions& options, Segmentation& out);

}  // namespace stereo
