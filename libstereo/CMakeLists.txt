# stereo::stereo: scene format, camera models, and (later) the stripe perception pipeline.
add_library(stereo
  src/camera.cpp
  src/file_io.cpp
  src/scene.cpp
  src/scene_folder.cpp
  src/truth.cpp
)
add_library(stereo::stereo ALIAS stereo)
set_target_properties(stereo PROPERTIES EXPORT_NAME stereo POSITION_INDEPENDENT_CODE ON)
target_include_directories(stereo PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(stereo
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE opencv_imgcodecs opencv_imgproc yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB)
hmi_project_target(stereo)

install(TARGETS stereo EXPORT StripeHMI-stereo
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/stereo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
