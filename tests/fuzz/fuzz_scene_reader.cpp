// Fuzzes the two text parsers of a scene folder, scene.yaml (ParseSceneYaml) and truth.json
// (ParseTruthJson), with the same bytes. Neither may crash, hang or trip a sanitizer, whatever
// the input; and whatever they accept must survive a round trip: written back (SceneYaml,
// TruthJson) and read again it must be accepted and give the same text, which is what the
// writers' promise of exact round trips means. No file is read or written.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "stereo/scene.hpp"
#include "stereo/truth.hpp"

namespace {

[[noreturn]] void Broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "%s\n%s\n", what, detail.c_str());
  std::abort();
}

void FuzzScene(const std::string& text) {
  const stereo::Expected<stereo::Scene> scene = stereo::ParseSceneYaml(text, "fuzz/scene.yaml");
  if (!scene) {
    if (scene.error().message.find('\n') != std::string::npos) {
      Broken("scene.yaml error message is not one line:", scene.error().message);
    }
    return;
  }
  const std::string written = stereo::SceneYaml(*scene);
  const stereo::Expected<stereo::Scene> again = stereo::ParseSceneYaml(written, "fuzz/again.yaml");
  if (!again) Broken("SceneYaml wrote text its own reader refuses:", again.error().message);
  if (stereo::SceneYaml(*again) != written) Broken("SceneYaml text did not settle:", written);
}

void FuzzTruth(const std::string& text) {
  const stereo::Expected<stereo::SceneTruth> truth =
      stereo::ParseTruthJson(text, "fuzz/truth.json");
  if (!truth) {
    if (truth.error().message.find('\n') != std::string::npos) {
      Broken("truth.json error message is not one line:", truth.error().message);
    }
    return;
  }
  const std::string written = stereo::TruthJson(*truth);
  const stereo::Expected<stereo::SceneTruth> again =
      stereo::ParseTruthJson(written, "fuzz/again.json");
  if (!again) Broken("TruthJson wrote text its own reader refuses:", again.error().message);
  if (stereo::TruthJson(*again) != written) Broken("TruthJson text did not settle:", written);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  FuzzScene(text);
  FuzzTruth(text);
  return 0;
}
