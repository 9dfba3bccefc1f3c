# GoogleTest suites, one per library concept, and end-to-end runs of the tools.
# Everything here builds under the `hmi_tests` target; `ctest` runs it.
find_package(GTest REQUIRED)
include(GoogleTest)

add_custom_target(hmi_tests)

# hmi_add_test(NAME SOURCES... LIBS libs... [TIMEOUT seconds] [COST c]): one GoogleTest binary,
# its tests known to ctest, each allowed TIMEOUT seconds (default 300). ctest -j starts the tests
# of highest COST (default 0) first, so that a long suite does not run alone at the end while the
# other core waits (without a cost file from an earlier run, as on a fresh clone, tests otherwise
# start in the order they are declared).
function(hmi_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;COST" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    HMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HMI_BINARY_DIR="${PROJECT_BINARY_DIR}")
  hmi_project_target(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT} COST ${ARG_COST})
  add_dependencies(hmi_tests ${name})
endfunction()

foreach(suite test_scene_yaml test_scene_folder test_truth)
  hmi_add_test(${suite} SOURCES ${suite}.cpp
    LIBS stereo::stereo opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
endforeach()

hmi_add_test(test_synth SOURCES test_synth.cpp
  LIBS synth::synth stereo::stereo opencv_calib3d opencv_imgproc)
hmi_add_test(test_camera SOURCES test_camera.cpp LIBS stereo::stereo)
hmi_add_test(test_file_io SOURCES test_file_io.cpp LIBS stereo::stereo)
hmi_add_test(test_speed_equivalence SOURCES test_speed_equivalence.cpp LIBS stereo::stereo)

# End-to-end runs of the tools.
hmi_add_test(test_tools SOURCES test_tools.cpp
  LIBS stereo::stereo opencv_imgcodecs nlohmann_json::nlohmann_json)
target_compile_definitions(test_tools PRIVATE STRIPE_SYNTH="$<TARGET_FILE:stripe-synth>"
  SCENE_VIEW="$<TARGET_FILE:scene-view>" STRIPE_MATCH="$<TARGET_FILE:stripe-match>"
  STRIPE_EVAL="$<TARGET_FILE:stripe-eval>")
add_dependencies(test_tools stripe-synth scene-view stripe-match stripe-eval)

# The installed libraries work from another project through find_package(StripeHMI).
add_test(NAME Install.FindPackageFromAnotherProject
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/consumer-scratch
          "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}")
set_tests_properties(Install.FindPackageFromAnotherProject PROPERTIES TIMEOUT 600)
hmi_add_test(test_stripes SOURCES test_stripes.cpp LIBS stereo::stereo synth::synth)
# The row scan's versions against each other: an internal header of libstereo.
hmi_add_test(test_stripe_scan SOURCES test_stripe_scan.cpp LIBS stereo::stereo)
target_include_directories(test_stripe_scan PRIVATE ${PROJECT_SOURCE_DIR}/libstereo/src)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_definitions(test_stripe_scan PRIVATE HMI_STRIPE_SCAN_AVX2)
endif()
hmi_add_test(test_triangulate SOURCES test_triangulate.cpp LIBS stereo::stereo synth::synth)
foreach(suite test_match test_match_candidates test_match_accuracy test_match_pieces)
  hmi_add_test(${suite} SOURCES ${suite}.cpp LIBS stereo::stereo synth::synth)
endforeach()
hmi_add_test(test_laser SOURCES test_laser.cpp LIBS stereo::stereo synth::synth opencv_imgproc)
hmi_add_test(test_laser_tool SOURCES test_laser_tool.cpp LIBS stereo::stereo synth::synth nlohmann_json::nlohmann_json)
target_compile_definitions(test_laser_tool PRIVATE LASER_SPOT="$<TARGET_FILE:laser-spot>")
add_dependencies(test_laser_tool laser-spot)
hmi_add_test(test_laser_location SOURCES test_laser_location.cpp LIBS stereo::stereo synth::synth)
hmi_add_test(test_laser_accuracy SOURCES test_laser_accuracy.cpp
  LIBS stereo::stereo synth::synth opencv_imgproc)
hmi_add_test(test_gesture SOURCES test_gesture.cpp LIBS stereo::stereo synth::synth)
hmi_add_test(test_perception SOURCES test_perception.cpp LIBS stereo::stereo synth::synth)
hmi_add_test(test_rectify SOURCES test_rectify.cpp LIBS stereo::stereo synth::synth opencv_core)
hmi_add_test(test_perception_input SOURCES test_perception_input.cpp
  LIBS stereo::stereo synth::synth opencv_imgproc)
hmi_add_test(test_segmentation SOURCES test_segmentation.cpp LIBS stereo::stereo)
target_include_directories(test_segmentation PRIVATE ${PROJECT_SOURCE_DIR}/libstereo/src)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_definitions(test_segmentation PRIVATE HMI_STRIPE_SCAN_AVX2)
endif()
hmi_add_test(test_cross_ridges SOURCES test_cross_ridges.cpp LIBS stereo::stereo)

# Calibration (stereo::calib) and stereo-calib; OpenCV's sample images come from opencv-doc.
set(HMI_OPENCV_SAMPLE_DIR /usr/share/doc/opencv-doc/examples/data)
hmi_add_test(test_calibrate SOURCES test_calibrate.cpp
  LIBS stereo::calib stereo::stereo opencv_calib3d opencv_imgcodecs ZLIB::ZLIB)
hmi_add_test(test_calibrate_synthetic SOURCES test_calibrate_synthetic.cpp
  LIBS stereo::calib stereo::stereo opencv_calib3d opencv_imgcodecs ZLIB::ZLIB)
hmi_add_test(test_calibrate_tool SOURCES test_calibrate_tool.cpp
  LIBS stereo::calib stereo::stereo opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json
       ZLIB::ZLIB)
foreach(suite test_calibrate test_calibrate_synthetic test_calibrate_tool)
  target_compile_definitions(${suite} PRIVATE OPENCV_SAMPLE_DIR="${HMI_OPENCV_SAMPLE_DIR}")
endforeach()
target_compile_definitions(test_calibrate_tool PRIVATE STEREO_CALIB="$<TARGET_FILE:stereo-calib>"
  STRIPE_SYNTH="$<TARGET_FILE:stripe-synth>")
add_dependencies(test_calibrate_tool stereo-calib stripe-synth)
hmi_add_test(test_dlt SOURCES test_dlt.cpp LIBS stereo::calib stereo::stereo)

# libplan: knowledge bases, the planner on the paper's examples, and the plan tool end to end.
hmi_add_test(test_plan_knowledge SOURCES test_plan_knowledge.cpp LIBS plan::plan)
hmi_add_test(test_plan SOURCES test_plan.cpp LIBS plan::plan)
hmi_add_test(test_plan_pddl SOURCES test_plan_pddl.cpp LIBS plan::plan)
hmi_add_test(test_plan_tool SOURCES test_plan_tool.cpp LIBS plan::plan nlohmann_json::nlohmann_json)
target_compile_definitions(test_plan_tool PRIVATE PLAN_TOOL="$<TARGET_FILE:plan-tool>")
add_dependencies(test_plan_tool plan-tool)

# plan::speech and plan::arm, and their tools end to end.
include(speech.cmake)
include(arm.cmake)
# Fusion and hmi-run end to end.
include(hmi.cmake)
