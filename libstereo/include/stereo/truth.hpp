// truth.json: the ground truth a renderer writes beside a scene, so that matching, 3D recovery,
// segmentation and the laser spot can be scored.
//
// Objects (class, centre, yaw, size in the object's own x, y, z), laser targets (3D point and
// pixel in each image), and per image the stripe segments (id, stripe index, object, per-row
// sub-pixel x) with the true left/right pairs. Object id 0 is the table. Pixels follow
// docs/conventions.md: (0, 0) is the centre of the top-left pixel.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "stereo/expected.hpp"

namespace stereo {

struct TruthObject {
  int id = 0;              // >= 1; 0 is the table
  std::string class_name;  // "box", "book", "cup", "mug", "can", "straw", "ball"
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // world, metres
  double yaw = 0.0;  // angle of the object's own x axis to world X about Z, radians
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // extent along own x, y, z, metres
};

struct TruthLaser {
  double t = 0.0;                        // seconds
  std::optional<Eigen::Vector3d> point;  // where the pointer ray first hits (null: it hits nothing)
  std::optional<Eigen::Vector2d> left;   // the spot's pixel; null where that camera cannot see it
  std::optional<Eigen::Vector2d> right;
  int object = -1;  // object id hit, 0 for the table, -1 for nothing
};

// One stripe segment in one image: rows y_first .. y_first + x.size() - 1, one sub-pixel x each.
struct TruthSegment {
  int id = 0;      // unique within the scene's truth (left and right together)
  int stripe = 0;  // projector stripe index
  int object = 0;  // object id the stripe lies on, 0 for the table
  int y_first = 0;
  std::vector<double> x;
};

struct TruthPair {
  int left = 0;   // TruthSegment::id in segments_left
  int right = 0;  // TruthSegment::id in segments_right
};

struct SceneTruth {
  std::vector<TruthObject> objects;
  std::vector<TruthLaser> laser;
  std::vector<TruthSegment> segments_left;
  std::vector<TruthSegment> segments_right;
  std::vector<TruthPair> pairs;
};

// Checks what the JSON types cannot: every number finite, sizes non-negative, object ids >= 1
// and unique, segment ids unique across left and right, y_first >= 0, laser object >= -1, and
// every pair naming a left id in segments_left and a right id in segments_right. The message is
// "SOURCE: JSON.PATH what is wrong" ("truth.json: segments.left[4].x[2] is not a finite
// number").
Expected<void> ValidateTruth(const SceneTruth& truth, const std::string& source);

// truth.json's text: one object, laser frame, segment or pair per line; numbers in the shortest
// form that reads back to the same double.
std::string TruthJson(const SceneTruth& truth);

// Parses and validates (ValidateTruth) truth.json text; `source` names it in messages. Missing
// top-level lists read as empty (a real capture may know only some of them).
Expected<SceneTruth> ParseTruthJson(const std::string& text, const std::string& source);

// Reads FILE (usually SCENE/truth.json).
Expected<SceneTruth> ReadTruth(const std::filesystem::path& file);

// Validates (ValidateTruth), then writes FILE atomically (temporary file, then rename).
Expected<void> WriteTruth(const std::filesystem::path& file, const SceneTruth& truth);

}  // namespace stereo
