# plan::plan: knowledge bases and the planner. It consumes libstereo's plain result types and
# file formats, never its internals.
hmi_library(plan
  src/blobs.cpp
)
target_link_libraries(plan PUBLIC stereo::stereo Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
