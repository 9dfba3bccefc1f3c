// Scoring a whole perception frame against a renderer's truth.json: the pairs (match_score.hpp),
// the 3D error of the points of correct pairs, and the blobs against the objects.
//
// 3D error: for each pair whose sides follow one stripe on one surface, each triangulated row
// whose two points lie on those truth segments (within the score's tolerance) against the
// triangulation (same two matrices) of the truth segments' x on that row: the error of the
// recovered geometry, with the renderer's surface as the reference, needing nothing beyond
// truth.json.
//
// Blobs: a blob belongs to the object whose footprint (the rectangle of its size and yaw, grown
// by footprint_margin_m) holds the blob's centroid; a blob on no object is spurious. An object is
// found whole when exactly one blob belongs to it and that blob's footprint hull holds no other
// object's centre (that would be a merge); with no blob it is missed, with several it is split.
// Errors are those of the blobs of whole objects: centroid (XY distance to the object's centre),
// height above the table (highest point against size z) and, for boxes and books, yaw modulo a
// quarter turn (a rectangle's axes are interchangeable). World frame, metres and degrees.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "stereo/match_score.hpp"
#include "stereo/perception.hpp"
#include "stereo/truth.hpp"

namespace stereo {

// An object class's share of a BlobScore (the truth's class names: box, book, cup, ...).
struct ClassBlobScore {
  int objects = 0;
  int whole = 0;
  int missed = 0;
  int split = 0;
  int merged = 0;
};

// One object not found whole, or one spurious blob, of a scene: what a person looks at first.
struct BlobFailure {
  std::string kind;        // "missed", "split", "merged" or "spurious"
  int object = -1;         // its index in truth.objects (-1 for a spurious blob)
  std::string class_name;  // the object's class ("" for a spurious blob)
  int blobs = 0;           // blobs on the object (missed: 0, split: 2 or more, merged: 1)
  int blob = -1;           // the spurious blob's id (-1 for an object)
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // the object's centre, or the blob's centroid
  // How much of the object the stripes show in both images (truth.json): its stripe pairs, and
  // their rows that both sides cover. An object hidden behind another, or crossed by one stripe
  // for a few rows, is beyond any matcher (a blob needs segmentation's min_points or, wide,
  // min_points_wide points, from min_polylines stripes).
  int truth_pairs = 0;
  int truth_rows = 0;
};

struct BlobScore {
  int objects = 0;
  int whole = 0;
  int missed = 0;
  int split = 0;
  int merged = 0;  // objects whose only blob also covers another object's centre
  int spurious = 0;
  int scenes = 0;
  int scenes_whole = 0;  // every object whole and no spurious blob
  std::vector<double> centroid_error_m;
  std::vector<double> height_error_m;
  std::vector<double> yaw_error_deg;  // boxes and books
  std::map<std::string, ClassBlobScore> by_class;
  std::vector<BlobFailure> failures;  // in object order, then the spurious blobs
  BlobScore& operator+=(const BlobScore& other);
};

struct FrameScore {
  PairScore pairs;                   // ScoreRows: judged row by row
  PointScore points;                 // ScoreRows: the matched rows
  PairScore pairs_followed;          // ScorePairs: by the truth segment each side follows
  double squared_error_3d_m2 = 0.0;  // summed over the points of correct pairs
  long points_3d = 0;
  double squared_error_1m_m2 = 0.0;  // those of them 0.9 .. 1.1 m from the left camera
  long points_1m = 0;
  BlobScore blobs;
  double rms_3d_m() const;
  double rms_1m_m() const;
  FrameScore& operator+=(const FrameScore& other);
};

struct FrameScoreOptions {
  MatchScoreOptions match;
  double footprint_margin_m = 0.0;
};

FrameScore ScoreFrame(const Scene& scene, const SceneStripes& stripes, const Perception& frame,
                      const SceneTruth& truth, const FrameScoreOptions& options = {});

// ScoreFrame for many frames recovered from one extraction (a weight sweep): what depends only
// on the extraction and the truth is looked up once, and each pair's 3D error is computed once
// (a pair's polyline depends on its two segments only, for frames recovered with one
// triangulation option). The scene, stripes and truth must
// outlive the scorer; Score is not thread-safe (one scorer per thread).
class FrameScorer {
 public:
  FrameScorer(const Scene& scene, const SceneStripes& stripes, const SceneTruth& truth,
              const FrameScoreOptions& options = {});
  FrameScore Score(const Perception& frame) const;

 private:
  struct State;
  std::shared_ptr<const State> state_;
};

// Just the blobs (objects whole, merges, splits, errors) of one scene.
BlobScore ScoreBlobs(const std::vector<Blob>& blobs, const SceneTruth& truth,
                     double footprint_margin_m = 0.0);

// The median of a list (0 for an empty one).
double Median(std::vector<double> values);

}  // namespace stereo
