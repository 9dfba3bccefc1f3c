# stereo::stereo: scene format, camera models, and (later) the stripe perception pipeline.
hmi_library(stereo
  src/camera.cpp
  src/file_io.cpp
  src/match.cpp
  src/match_assignment.cpp
  src/match_candidates.cpp
  src/match_geometry.cpp
  src/match_ordered.cpp
  src/match_paper.cpp
  src/match_score.cpp
  src/perception.cpp
  src/perception_score.cpp
  src/rectify.cpp
  src/scene.cpp
  src/scene_folder.cpp
  src/segmentation.cpp
  src/stripes.cpp
  src/triangulate.cpp
  src/truth.cpp
)
target_link_libraries(stereo
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE opencv_calib3d opencv_imgcodecs opencv_imgproc yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB)
