// stripe-scene/1 folders: ReadScene loads scene.yaml and checks and reads every image;
// WriteScene checks everything first, then builds the folder beside its destination and renames
// it into place.
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "scene_images.hpp"
#include "stereo/file_io.hpp"
#include "stereo/scene.hpp"
#include "stereo/truth.hpp"

namespace stereo {
namespace fs = std::filesystem;
namespace {

using internal::AssignStandardFileNames;
using internal::ForEachImage;

std::string SizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

// The message for an image: "FILE: what is wrong (KEY in scene.yaml)".
Error ImageError(const fs::path& file, const std::string& what, const std::string& key) {
  // A file name from scene.yaml may hold any character; the message stays one line.
  return Unexpected(internal::Printable(file.string(), 1000) + ": " + what + " (" + key +
                    " in scene.yaml)");
}

// A PNG's chunk structure: the signature, IHDR first, each chunk's length inside the file and
// its CRC right, IEND last. Checked before decoding so that a truncated or corrupt file gets one
// clear message instead of libpng's own lines on stderr. Empty when sound.
std::string PngProblem(const std::string& bytes) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kSignature, 8) != 0)
    return "is not a PNG file (stripe-scene/1 images are 8-bit PNG)";
  auto u32 = [&bytes](std::size_t at) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + at;
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
           std::uint32_t{p[3]};
  };
  std::size_t at = 8;
  for (int chunk = 0;; ++chunk) {
    if (bytes.size() - at < 12)
      return "is a truncated PNG (chunk " + std::to_string(chunk) + " cut off)";
    const std::uint32_t length = u32(at);
    if (length > bytes.size() - at - 12) {
      return "is a truncated PNG (chunk " + std::to_string(chunk) +
             " runs past the end of the file)";
    }
    const std::string type = bytes.substr(at + 4, 4);
    if (chunk == 0 && type != "IHDR") return "is a corrupt PNG (no IHDR chunk first)";
    const auto* data = reinterpret_cast<const Bytef*>(bytes.data() + at + 4);
    if (crc32(0L, data, length + 4) != u32(at + 8 + length)) {
      return "is a corrupt PNG (CRC mismatch in " + internal::Printable(type, 4) + " chunk " +
             std::to_string(chunk) + ")";
    }
    at += 12 + length;
    if (type == "IEND") return "";
  }
}

Expected<cv::Mat> ReadImage(const fs::path& file, const std::string& key, const Scene& scene,
                            bool load) {
  std::error_code error;
  const fs::file_status status = fs::status(file, error);
  if (!fs::exists(status)) return ImageError(file, "image file does not exist", key);
  if (!fs::is_regular_file(status)) return ImageError(file, "is not a regular file", key);
  if (!load) return cv::Mat();

  Expected<std::string> bytes = ReadTextFile(file);
  if (!bytes) return ImageError(file, "cannot be read", key);
  if (const std::string problem = PngProblem(*bytes); !problem.empty()) {
    return ImageError(file, problem, key);
  }
  cv::Mat image;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes->size()), CV_8UC1, bytes->data());
    image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();  // a decoder that throws on a corrupt file: same as one that returns empty
  }
  if (image.empty()) {
    return ImageError(file, "cannot be read as an image (corrupt, truncated or not an image)", key);
  }
  if (image.depth() != CV_8U) {
    const char* depth = image.depth() == CV_16U || image.depth() == CV_16S ? "16-bit" : "not 8-bit";
    return ImageError(file, std::string("is ") + depth + "; images must be 8-bit", key);
  }
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  if (image.channels() != 1 && image.channels() != 3) {
    return ImageError(
        file,
        "has " + std::to_string(image.channels()) + " channels; images must be grey or colour",
        key);
  }
  if (image.cols != scene.width || image.rows != scene.height) {
    return ImageError(file,
                      "is " + SizeText(image.cols, image.rows) + " pixels but image_size is " +
                          SizeText(scene.width, scene.height),
                      key);
  }
  return image;
}

// Everything WriteScene can refuse before touching the disk: each image present, 8-bit grey or
// colour, image_size, and its file used once (and not scene.yaml or truth.json).
Expected<void> CheckImagesToWrite(const fs::path& folder, const Scene& scene) {
  std::map<std::string, std::string> users = {{"scene.yaml", "scene.yaml"},
                                              {"truth.json", "truth.json"}};
  return ForEachImage(
      scene,
      [&](const std::string& key, const std::string& name, const cv::Mat& image,
          const std::string&) -> Expected<void> {
        const fs::path file = folder / name;
        if (image.empty())
          return ImageError(file, "has no pixels: an empty image cannot be written", key);
        if (image.type() != CV_8UC1 && image.type() != CV_8UC3) {
          return ImageError(file, "must be 8-bit grey or colour (CV_8UC1 or CV_8UC3)", key);
        }
        if (image.cols != scene.width || image.rows != scene.height) {
          return ImageError(file,
                            "is " + SizeText(image.cols, image.rows) +
                                " pixels but image_size is " + SizeText(scene.width, scene.height),
                            key);
        }
        const auto [it, fresh] = users.emplace(fs::path(name).lexically_normal().string(), key);
        if (!fresh) return ImageError(file, "is also the file of " + it->second, key);
        return {};
      });
}

Expected<void> WriteImage(const fs::path& file, const cv::Mat& image) {
  std::vector<unsigned char> png;
  bool encoded = false;
  try {
    // zlib level 6 with PNG row filters: 15 % smaller than OpenCV's default on noisy images.
    encoded = cv::imencode(".png", image, png,
                           {cv::IMWRITE_PNG_COMPRESSION, 6, cv::IMWRITE_PNG_STRATEGY,
                            cv::IMWRITE_PNG_STRATEGY_FILTERED});
  } catch (const cv::Exception& e) {
    return Unexpected(file.string() + ": cannot be encoded as PNG: " + e.what());
  }
  if (!encoded) return Unexpected(file.string() + ": cannot be encoded as PNG");
  std::error_code error;
  fs::create_directories(file.parent_path(), error);  // names may have subfolders
  if (error)
    return Unexpected(file.parent_path().string() + ": cannot be created: " + error.message());
  return WriteFileAtomically(
      file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace

Expected<Scene> ReadScene(const fs::path& folder, const ReadSceneOptions& options) {
  const fs::path yaml_file = folder / "scene.yaml";
  std::error_code error;
  if (!fs::exists(folder, error)) return Unexpected(folder.string() + ": no such scene folder");
  if (!fs::is_directory(folder, error)) {
    return Unexpected(folder.string() + ": is not a folder (a scene is a folder with scene.yaml)");
  }
  if (!fs::exists(yaml_file, error)) {
    return Unexpected(yaml_file.string() + ": no such file (a scene folder holds scene.yaml)");
  }
  Expected<std::string> text = ReadTextFile(yaml_file);
  if (!text) return text.error();
  Expected<Scene> scene = ParseSceneYaml(*text, yaml_file.string());
  if (!scene) return scene;
  auto loaded = ForEachImage(*scene,
                             [&](const std::string& key, const std::string& name, cv::Mat& pixels,
                                 const std::string&) -> Expected<void> {
                               Expected<cv::Mat> image =
                                   ReadImage(folder / name, key, *scene, options.load_images);
                               if (!image) return image.error();
                               pixels = std::move(*image);
                               return {};
                             });
  if (!loaded) return loaded.error();
  return scene;
}

Expected<void> WriteScene(const fs::path& folder, const Scene& input, const SceneTruth* truth,
                          const WriteSceneOptions& options) {
  Scene scene = input;
  AssignStandardFileNames(scene);
  const std::string yaml = SceneYaml(scene);
  // The writer refuses whatever the reader would refuse, by reading its own text back.
  if (auto readable = ParseSceneYaml(yaml, (folder / "scene.yaml").string()); !readable) {
    return readable.error();
  }
  if (auto images = CheckImagesToWrite(folder, scene); !images) return images;
  if (truth != nullptr) {
    if (auto valid = ValidateTruth(*truth, (folder / "truth.json").string()); !valid) return valid;
  }
  // Commit refuses a non-empty destination atomically; checking here as well saves encoding
  // every image only to be refused at the end.
  std::error_code error;
  if (!options.overwrite && fs::exists(folder, error) &&
      !(fs::is_directory(folder, error) && fs::is_empty(folder, error))) {
    return Unexpected(
        folder.string() +
        ": already exists and is not empty; refusing to replace it (not overwriting)");
  }

  StagingFolder staging(folder);
  if (!staging.ok()) return Unexpected(staging.error());
  if (auto written = WriteFileAtomically(staging.path() / "scene.yaml", yaml); !written) {
    return written;
  }
  auto images = ForEachImage(
      scene, [&](const std::string&, const std::string& name, const cv::Mat& image,
                 const std::string&) { return WriteImage(staging.path() / name, image); });
  if (!images) return images;
  if (truth != nullptr) {
    if (auto written = WriteTruth(staging.path() / "truth.json", *truth); !written) return written;
  }
  return staging.Commit(options.overwrite);
}

}  // namespace stereo
