# plan::plan: knowledge bases and the planner. It consumes libstereo's plain result types and
# file formats, never its internals.
add_library(plan
  src/blobs.cpp
)
add_library(plan::plan ALIAS plan)
set_target_properties(plan PROPERTIES EXPORT_NAME plan POSITION_INDEPENDENT_CODE ON)
target_include_directories(plan PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(plan PUBLIC stereo::stereo Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
hmi_project_target(plan)

install(TARGETS plan EXPORT StripeHMI-plan
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/plan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
