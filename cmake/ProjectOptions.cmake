# hmi_project_target(TARGET): warnings (as errors when HMI_WERROR) for project code only.
# Third-party headers come in as SYSTEM includes through their imported targets, so their
# warnings do not count.
function(hmi_project_target target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual -Wnull-dereference)
  # g++ 12 reports -Wrestrict inside libstdc++'s std::string at -O3 (GCC bug 105329): not ours.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(HMI_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(HMI_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

# hmi_library(NAME SOURCES...): the project's library NAME as NAME::NAME, with its public headers
# in include/, project warnings, and install rules into the StripeHMI-NAME export set.
function(hmi_library name)
  add_library(${name} ${ARGN})
  add_library(${name}::${name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  hmi_project_target(${name})
  install(TARGETS ${name} EXPORT StripeHMI-${name}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/${name} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
