# stereo::stereo: scene format, camera models, and (later) the stripe perception pipeline.
hmi_library(stereo
  src/camera.cpp
  src/file_io.cpp
  src/gesture.cpp
  src/laser.cpp
  src/laser_location.cpp
  src/laser_stereo.cpp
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
  src/segmentation_ridges.cpp
  src/segmentation_thin.cpp
  src/stripe_scan.cpp
  src/stripes.cpp
  src/triangulate.cpp
  src/truth.cpp
)
# The AVX2 row scan of stripe extraction, rectified triangulation and the thin-object pass's line
# count, used where the CPU has AVX2
# (chosen at run time).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(stereo PRIVATE src/stripe_scan_avx2.cpp src/triangulate_avx2.cpp
                                src/segmentation_avx2.cpp)
  set_source_files_properties(src/stripe_scan_avx2.cpp src/triangulate_avx2.cpp
                              src/segmentation_avx2.cpp PROPERTIES COMPILE_OPTIONS -mavx2)
  target_compile_definitions(stereo PRIVATE HMI_STRIPE_SCAN_AVX2)
endif()
target_link_libraries(stereo
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE opencv_calib3d opencv_imgcodecs opencv_imgproc yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB)

# stereo::calib: chessboard calibration (stereo/calibrate.hpp) and the DLT (stereo/dlt.hpp). A
# library of its own so that only its users link Ceres, whose headers stay inside
# src/calibrate_ceres.cpp. Built for the project's tools and tests; not installed (the installed
# package does not depend on Ceres).
find_package(Ceres 2 REQUIRED)
add_library(stereo_calib STATIC src/calibrate.cpp src/calibrate_ceres.cpp src/calibrate_merit.cpp
  src/calibrate_outliers.cpp src/calibrate_output.cpp src/chessboard.cpp src/dlt.cpp)
add_library(stereo::calib ALIAS stereo_calib)
set_target_properties(stereo_calib PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(stereo_calib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stereo_calib PUBLIC stereo::stereo opencv_core
  PRIVATE Ceres::ceres opencv_calib3d opencv_imgproc)
hmi_project_target(stereo_calib)

# Under AddressSanitizer Eigen stops trusting malloc's 16-byte alignment (its Memory.h tests
# __SANITIZE_ADDRESS__) and allocates with its own offset scheme, while Debian's prebuilt
# libceres.a allocates with plain malloc: an Eigen template instantiated on both sides then frees
# the other side's memory the wrong way (ASan: "attempting free on address which was not
# malloc()-ed" in BDCSVD). ASan's allocator returns 16-byte aligned blocks on x86-64, so every
# translation unit of the project is told so and agrees with Ceres.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  target_compile_definitions(stereo PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
