# synth::synth: the stripe-scene renderer behind stripe-synth. It uses libstereo only for the
# scene format and camera models; the perception code never depends on it.
add_library(synth
  src/render.cpp
  src/rig.cpp
  src/scene_spec.cpp
  src/shapes.cpp
  src/stripe_truth.cpp
)
add_library(synth::synth ALIAS synth)
set_target_properties(synth PROPERTIES EXPORT_NAME synth POSITION_INDEPENDENT_CODE ON)
target_include_directories(synth PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(synth PUBLIC stereo::stereo PRIVATE opencv_imgproc)
hmi_project_target(synth)

install(TARGETS synth EXPORT StripeHMI-synth
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/synth DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
