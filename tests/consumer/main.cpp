// Renders a small scene, writes and reads it back through the installed libraries.
#include <cstdio>
#include <filesystem>

#include "plan/blobs.hpp"
#include "stereo/scene.hpp"
#include "stereo/truth.hpp"
#include "synth/render.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  synth::RenderOptions options;
  options.rig.width = 160;
  options.rig.height = 120;
  options.rig.focal_px = 175;
  options.imaging.supersample = 1;
  const auto rendered = synth::RenderScene(*synth::MakePresetScene("put-that-there", 1), options);
  if (auto written = stereo::WriteScene(argv[1], rendered.scene, &rendered.truth); !written) {
    std::fprintf(stderr, "%s\n", written.error().message.c_str());
    return 1;
  }
  const auto scene = stereo::ReadScene(argv[1]);
  if (!scene) {
    std::fprintf(stderr, "%s\n", scene.error().message.c_str());
    return 1;
  }
  const auto blobs = plan::ParseBlobsJson(R"({"blobs": []})", "inline");
  std::printf("consumer: %dx%d scene with %zu laser frames, %zu blobs\n", scene->width,
              scene->height, scene->laser.size(), blobs->size());
  return blobs ? 0 : 1;
}
