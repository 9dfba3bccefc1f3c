// The triangulated stripe points as a point cloud file, written with PCL's own writers: PLY or
// PCD by the file's extension (.ply, .pcd), binary, x y z and a label: the point's blob id + 1
// (0: the table or noise), so that a viewer can colour the objects. Atomic: the file is written
// beside its destination under a temporary name and renamed over it.
#pragma once

#include <filesystem>
#include <span>

#include "stereo/expected.hpp"
#include "stereo/triangulate.hpp"

namespace tools {

// `labels` as stereo::Segmentation::labels (one per point, polylines in order), or empty.
stereo::Expected<void> WritePointCloud(const std::filesystem::path& file,
                                       std::span<const stereo::StripePolyline> polylines,
                                       std::span<const int> labels);

}  // namespace tools
