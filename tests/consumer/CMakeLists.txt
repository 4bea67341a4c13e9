# A project outside graspsynth that uses its installed CMake package (tests/CMakeLists.txt,
# test cmake_package: install into a temporary prefix, configure and build this, run it).
cmake_minimum_required(VERSION 3.16)
project(graspsynth_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(graspsynth 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE graspsynth::quality graspsynth::planner graspsynth::io)
