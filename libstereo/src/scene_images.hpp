// Private to libstereo's scene code (scene.cpp: the text, scene_folder.cpp: the folder). The walk
// over every image of a scene with its key and standard file name is shared by the writer, the
// reader and SceneYaml, so that all three agree on the order, the keys and the names.
#pragma once

#include <cstddef>
#include <string>

#include "stereo/scene.hpp"

namespace stereo::internal {

// A value echoed into a one-line message: control characters escaped, text longer than
// MAX_LENGTH cut short.
std::string Printable(const std::string& text, std::size_t max_length = 60);

// Calls visit(key, file name, pixels, standard file name) for every image of the scene, in the
// order scene.yaml lists them, and stops at the first Error a visit returns.
template <typename SceneType, typename Visit>
Expected<void> ForEachImage(SceneType& scene, Visit visit) {
  const auto pair = [&visit](const std::string& key, auto& images, const std::string& left,
                             const std::string& right) -> Expected<void> {
    if (auto done = visit(key + ".left", images.left_file, images.left, left); !done) return done;
    return visit(key + ".right", images.right_file, images.right, right);
  };
  if (auto done = pair("images.stripes", scene.stripes, "stripes_left.png", "stripes_right.png");
      !done) {
    return done;
  }
  if (scene.ambient) {
    auto done = pair("images.ambient", *scene.ambient, "ambient_left.png", "ambient_right.png");
    if (!done) return done;
  }
  for (std::size_t i = 0; i < scene.laser.size(); ++i) {
    const std::string key = "laser[" + std::to_string(i) + "]";
    const std::string n = std::to_string(i);
    auto done = pair(key + ".pointer_off", scene.laser[i].pointer_off, "laser_off_l" + n + ".png",
                     "laser_off_r" + n + ".png");
    if (done) {
      done = pair(key + ".pointer_on", scene.laser[i].pointer_on, "laser_on_l" + n + ".png",
                  "laser_on_r" + n + ".png");
    }
    if (!done) return done;
  }
  return {};
}

// Gives every image whose file name is empty its standard name (stripes_left.png,
// laser_on_r0.png, ...).
void AssignStandardFileNames(Scene& scene);

}  // namespace stereo::internal
