// The stripe-scene/1 folder: reader and writer.
//
// A scene is one folder holding scene.yaml (image size, the two cameras' 3x4 matrices, the table
// height, the stripe and ambient image pairs, the laser-pointer frame sequence) and its PNG
// images. The format is the contract of DATASET.md / datasets/README.md; keys are only ever
// added. Images are 8-bit PNG, grey or colour. World = robot base frame, metres, Z up; paths in
// scene.yaml are relative to the scene folder.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereo/camera.hpp"
#include "stereo/expected.hpp"

namespace stereo {

struct SceneTruth;

inline constexpr const char* kSceneFormat = "stripe-scene/1";

// One image per camera: the file names (relative to the scene folder) and, once loaded, the
// pixels (CV_8UC1 or CV_8UC3, exactly image_size).
struct StereoImages {
  std::string left_file;
  std::string right_file;
  cv::Mat left;
  cv::Mat right;
};

// One laser-pointer frame: an off/on pair per camera, taken at time t (seconds, the clock shared
// with audio).
struct LaserFrame {
  double t = 0.0;
  StereoImages pointer_off;
  StereoImages pointer_on;
};

struct Scene {
  int width = 640;   // pixels
  int height = 486;  // pixels
  CameraModel left;
  CameraModel right;
  double table_z = 0.0;                 // table top, world Z (metres)
  StereoImages stripes;                 // projector on
  std::optional<StereoImages> ambient;  // projector off
  std::vector<LaserFrame> laser;
};

struct ReadSceneOptions {
  bool load_images = true;  // false: check that the image files exist, but read no pixels
};

// Reads SCENE/scene.yaml and (by default) its images. Refuses, with a message naming the file
// and key: a missing or malformed scene.yaml, a wrong format tag, a missing key, a P that is not
// 12 finite numbers or is rank-deficient, a missing, unreadable or wrong-size image.
Expected<Scene> ReadScene(const std::filesystem::path& folder,
                          const ReadSceneOptions& options = {});

struct WriteSceneOptions {
  bool overwrite = false;  // replace an existing folder (atomically); otherwise refuse it
};

// Writes a scene folder (scene.yaml, every loaded image, and truth.json when `truth` is given).
// The folder is built beside its destination and renamed into place, so a failure or a kill
// leaves either the old folder or the complete new one, never a half-written folder. Image file
// names left empty get the standard names (stripes_left.png, laser_on_l0.png, ...).
Expected<void> WriteScene(const std::filesystem::path& folder, const Scene& scene,
                          const SceneTruth* truth, const WriteSceneOptions& options = {});

// scene.yaml's text for `scene` (exposed for tests and for tools that print it).
std::string SceneYaml(const Scene& scene);

// Parses scene.yaml text; `source` names it in messages. Image files are not touched.
Expected<Scene> ParseSceneYaml(const std::string& text, const std::string& source);

}  // namespace stereo
