# synth::synth: the stripe-scene renderer behind stripe-synth. It uses libstereo only for the
# scene format and camera models; the perception code never depends on it.
hmi_library(synth
  src/marker_run.cpp
  src/render.cpp
  src/rig.cpp
  src/scene_spec.cpp
  src/shapes.cpp
  src/stripe_truth.cpp
)
target_link_libraries(synth PUBLIC stereo::stereo PRIVATE opencv_imgproc)
