#include "plan/fusion_scene.hpp"

#include <string>

namespace plan {

stereo::Expected<ScenePointing> PerceiveAndPoint(const stereo::Scene& scene,
                                                 const ScenePointingOptions& options) {
  ScenePointing out;
  auto stripes = stereo::ExtractScene(scene, options.perception);
  if (!stripes) return stripes.error();
  out.stripes = std::move(*stripes);
  auto perception = stereo::RecoverScene(scene, out.stripes, options.perception);
  if (!perception) return perception.error();
  out.perception = std::move(*perception);
  auto surfaces = stereo::SurfacesFromSegmentation(out.perception.polylines,
                                                   out.perception.segmentation, scene.table_z);
  if (!surfaces) return surfaces.error();
  out.surfaces = std::move(*surfaces);
  out.blobs = BlobsFromSegmentation(out.perception.segmentation.blobs);
  for (std::size_t f = 0; f < scene.laser.size(); ++f) {
    auto spot = stereo::DetectSpotStereo(scene.laser[f], scene.left.P, scene.right.P, options.spot);
    if (!spot)
      return stereo::Unexpected("laser[" + std::to_string(f) + "]: " + spot.error().message);
    out.spots.push_back(std::move(*spot));
    out.frame_times.push_back(scene.laser[f].t);
  }
  const auto samples = stereo::SamplesFromSpots(out.frame_times, out.spots);
  if (!samples) return samples.error();
  auto dwells = stereo::FindDwells(*samples, options.dwell);
  if (!dwells) return dwells.error();
  out.events = std::move(*dwells);
  if (auto located = stereo::LocateEvents(out.events, out.surfaces, options.location); !located)
    return located.error();
  return out;
}

}  // namespace plan
