# Thin command-line programs: argument parsing, file I/O, progress; the work is in the libraries.
add_library(tool_common STATIC common/bundled.cpp common/perception_flags.cpp common/picture.cpp
  common/progress.cpp)
# The source tree's knowledge base, used when the tools run from the build tree (common/bundled).
target_compile_definitions(tool_common PRIVATE PLAN_SOURCE_KB_DIR="${PROJECT_SOURCE_DIR}/libplan/kb")
target_include_directories(tool_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tool_common PUBLIC CLI11::CLI11 stereo::stereo opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs)
hmi_project_target(tool_common)

# hmi_add_tool(NAME LIBS...): tools/NAME/main.cpp -> the NAME executable.
function(hmi_add_tool name)
  add_executable(${name} ${name}/main.cpp)
  target_link_libraries(${name} PRIVATE tool_common ${ARGN})
  hmi_project_target(${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# PCL's PLY and PCD writers, in one translation unit of their own (PCL's headers are slow to
# compile); PCL's config needs the C language enabled (it finds MPI through VTK).
find_package(PCL 1.10 REQUIRED COMPONENTS common io)
add_library(point_cloud_io STATIC common/point_cloud.cpp)
target_include_directories(point_cloud_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(point_cloud_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(point_cloud_io PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(point_cloud_io PUBLIC stereo::stereo PRIVATE ${PCL_LIBRARIES})
hmi_project_target(point_cloud_io)

find_package(Threads REQUIRED)
hmi_add_tool(stripe-synth synth::synth stereo::stereo nlohmann_json::nlohmann_json Threads::Threads)
target_sources(stripe-synth PRIVATE stripe-synth/marker_run_command.cpp)
hmi_add_tool(scene-view stereo::stereo opencv_imgproc opencv_imgcodecs)
hmi_add_tool(laser-spot stereo::stereo opencv_imgproc nlohmann_json::nlohmann_json)
hmi_add_tool(stripe-match stereo::stereo point_cloud_io opencv_imgproc opencv_imgcodecs
  nlohmann_json::nlohmann_json)
hmi_add_tool(stripe-eval stereo::stereo nlohmann_json::nlohmann_json Threads::Threads)
target_sources(stripe-eval PRIVATE stripe-eval/report.cpp)
hmi_add_tool(stereo-calib stereo::calib opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
target_sources(stereo-calib PRIVATE stereo-calib/residual_plot.cpp stereo-calib/dlt_command.cpp)
# The planner (tools/plan/main.cpp): target plan-tool, because the library target is `plan`;
# the executable is `plan`. It finds the bundled knowledge base (common/bundled.hpp) by default.
add_executable(plan-tool plan/main.cpp)
set_target_properties(plan-tool PROPERTIES OUTPUT_NAME plan)
target_link_libraries(plan-tool PRIVATE tool_common plan::plan nlohmann_json::nlohmann_json)
hmi_project_target(plan-tool)
install(TARGETS plan-tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# hmi-listen and hmi-enroll (speech); the arm's tools.
include(speech.cmake)
include(arm.cmake)
# hmi-run: the full pipeline.
include(hmi.cmake)
