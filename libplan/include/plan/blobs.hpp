// Blobs: what the planner knows of an object before the user names it.
//
// Paper, "DomainBase": prior to interaction the system holds a collection of blobs of different
// sizes and shapes whose position in the world is known; there is no object recognition. A
// blob comes from libstereo's segmentation, or from the "blobs" array of a stripe-match result
// file (DATASET.md), so the planner can run on saved perception results. World frame, metres,
// radians.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "stereo/expected.hpp"
#include "stereo/segmentation.hpp"

namespace plan {

using stereo::Expected;

struct Blob {
  int id = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // world, metres
  double yaw = 0.0;                                    // own x axis to world X about Z
  Eigen::Vector3d size = Eigen::Vector3d::Zero();      // extent along own x, y, z, metres
  int points = 0;                                      // 3D points that support it
};

// Parses the "blobs" array of a stripe-match result (or any JSON object holding one); `source`
// names the text in messages. Ids must be unique, numbers finite, sizes non-negative.
Expected<std::vector<Blob>> ParseBlobsJson(const std::string& text, const std::string& source);

// The blobs of libstereo's segmentation (stereo/segmentation.hpp), taken as they are.
std::vector<Blob> BlobsFromSegmentation(const std::vector<stereo::Blob>& blobs);

// Reads FILE and parses it as above.
Expected<std::vector<Blob>> ReadBlobsJson(const std::filesystem::path& file);

}  // namespace plan
