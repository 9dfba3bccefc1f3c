#include "plan/blobs.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "stereo/file_io.hpp"

namespace plan {
namespace {

using nlohmann::json;

// Reads a fixed-length array of finite numbers at `path`; false with `why` set otherwise.
template <int N>
bool ReadVector(const json& value, Eigen::Matrix<double, N, 1>& out, std::string& why) {
  if (!value.is_array() || value.size() != N) {
    why = "must be an array of " + std::to_string(N) + " numbers";
    return false;
  }
  for (int i = 0; i < N; ++i) {
    if (!value[i].is_number() || !std::isfinite(value[i].get<double>())) {
      why = "must hold finite numbers";
      return false;
    }
    out[i] = value[i].get<double>();
  }
  return true;
}

}  // namespace

Expected<std::vector<Blob>> ParseBlobsJson(const std::string& text, const std::string& source) {
  const json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return stereo::Unexpected(source + ": not valid JSON");
  if (!doc.is_object() || !doc.contains("blobs") || !doc["blobs"].is_array()) {
    return stereo::Unexpected(source + ": key 'blobs' (an array) is missing");
  }
  std::vector<Blob> blobs;
  std::set<int> ids;
  const json& array = doc["blobs"];
  for (std::size_t i = 0; i < array.size(); ++i) {
    const json& b = array[i];
    const std::string at = source + ": blobs[" + std::to_string(i) + "]";
    if (!b.is_object()) return stereo::Unexpected(at + " is not an object");
    for (const char* key : {"id", "centroid", "yaw", "size"}) {
      if (!b.contains(key)) return stereo::Unexpected(at + "." + key + " is missing");
    }
    Blob blob;
    if (!b["id"].is_number_integer()) return stereo::Unexpected(at + ".id must be an integer");
    blob.id = b["id"].get<int>();
    if (!ids.insert(blob.id).second) {
      return stereo::Unexpected(at + ".id " + std::to_string(blob.id) + " is used twice");
    }
    std::string why;
    if (!ReadVector<3>(b["centroid"], blob.centroid, why)) {
      return stereo::Unexpected(at + ".centroid " + why);
    }
    if (!ReadVector<3>(b["size"], blob.size, why)) return stereo::Unexpected(at + ".size " + why);
    if ((blob.size.array() < 0.0).any()) {
      return stereo::Unexpected(at + ".size must not be negative");
    }
    if (!b["yaw"].is_number() || !std::isfinite(b["yaw"].get<double>())) {
      return stereo::Unexpected(at + ".yaw must be a finite number");
    }
    blob.yaw = b["yaw"].get<double>();
    if (b.contains("points")) {
      if (!b["points"].is_number_integer() || b["points"].get<long long>() < 0) {
        return stereo::Unexpected(at + ".points must be a non-negative integer");
      }
      blob.points = b["points"].get<int>();
    }
    blobs.push_back(blob);
  }
  return blobs;
}

std::vector<Blob> BlobsFromSegmentation(const std::vector<stereo::Blob>& blobs) {
  std::vector<Blob> out;
  for (const stereo::Blob& b : blobs) out.push_back({b.id, b.centroid, b.yaw, b.size, b.points});
  return out;
}

Expected<std::vector<Blob>> ReadBlobsJson(const std::filesystem::path& file) {
  auto text = stereo::ReadTextFile(file);
  if (!text) return text.error();
  return ParseBlobsJson(*text, file.string());
}

}  // namespace plan
