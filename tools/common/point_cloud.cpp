// The only translation unit that includes PCL.
#include "point_cloud.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <system_error>

namespace tools {

stereo::Expected<void> WritePointCloud(const std::filesystem::path& file,
                                       std::span<const stereo::StripePolyline> polylines,
                                       std::span<const int> labels) {
  const std::string extension = file.extension().string();
  if (extension != ".ply" && extension != ".pcd") {
    return stereo::Unexpected(file.string() + ": a point cloud file must end in .ply or .pcd");
  }
  pcl::PointCloud<pcl::PointXYZL> cloud;
  std::size_t flat = 0;
  for (const stereo::StripePolyline& polyline : polylines) {
    for (const auto& p : polyline.points) {
      pcl::PointXYZL q;
      q.x = static_cast<float>(p.x());
      q.y = static_cast<float>(p.y());
      q.z = static_cast<float>(p.z());
      const int blob = flat < labels.size() ? labels[flat] : -1;
      q.label = static_cast<std::uint32_t>(blob + 1);
      cloud.push_back(q);
      ++flat;
    }
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : ".";
  if (!std::filesystem::is_directory(folder)) {
    return stereo::Unexpected(file.string() + ": the folder does not exist");
  }
  const std::filesystem::path temporary =
      folder / ("." + file.filename().string() + ".tmp" + std::to_string(::getpid()));
  int status = 0;
  if (cloud.empty()) {
    // PCL refuses to write an empty cloud; an empty file of the format is still a valid answer.
    status = extension == ".ply" ? pcl::io::savePLYFileASCII(temporary.string(), cloud)
                                 : pcl::io::savePCDFileASCII(temporary.string(), cloud);
  } else {
    status = extension == ".ply" ? pcl::io::savePLYFileBinary(temporary.string(), cloud)
                                 : pcl::io::savePCDFileBinary(temporary.string(), cloud);
  }
  if (status != 0) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return stereo::Unexpected(file.string() + ": cannot be written");
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    return stereo::Unexpected(file.string() + ": cannot be written (" + error.message() + ")");
  }
  return {};
}

}  // namespace tools
