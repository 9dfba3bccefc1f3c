# A project outside the toolkit that uses its installed libraries through find_package: the
# check that the exported targets and their dependencies resolve.
cmake_minimum_required(VERSION 3.25)
project(HmiConsumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(StripeHMI REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE stereo::stereo synth::synth plan::plan)
