cmake_minimum_required(VERSION 3.16)
project(graspsynth VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRASPSYNTH_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(GRASPSYNTH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRASPSYNTH_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(GRASPSYNTH_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang++-16 only; scripts/fuzz.sh)" OFF)

# Every executable (graspsynth, tests, benchmarks) lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_library(graspsynth_warnings INTERFACE)
target_compile_options(graspsynth_warnings INTERFACE -Wall -Wextra)
if(GRASPSYNTH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen switches to its own aligned malloc when __SANITIZE_ADDRESS__ is defined, while the
  # prebuilt OMPL and FCL libraries use plain malloc: blocks allocated in one and freed in the
  # other abort ("free on address which was not malloc()-ed"). ASan's malloc is 16-byte aligned,
  # so keep Eigen on plain malloc everywhere.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(GRASPSYNTH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRASPSYNTH_FUZZ needs clang (CXX=clang++-16; scripts/fuzz.sh sets it up)")
  endif()
  # All of our code carries libFuzzer's coverage instrumentation plus ASan and UBSan; the system
  # libraries (assimp, urdfdom, Qhull, FCL) are gcc-built and uninstrumented. Eigen on plain
  # malloc as in the sanitizer build above.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Qhull REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fcl REQUIRED)
find_package(ccd REQUIRED)
find_package(assimp REQUIRED)
find_package(ompl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(Threads REQUIRED)
# HDF5 (libhdf5-dev) for `dataset merge` into .h5 files: on when found (FindHDF5 probes with a
# C compiler).
enable_language(C)
find_package(HDF5 COMPONENTS C QUIET)
option(GRASPSYNTH_HDF5 "HDF5 output of graspsynth dataset merge (libhdf5-dev)" ${HDF5_FOUND})
if(GRASPSYNTH_HDF5 AND NOT HDF5_FOUND)
  message(FATAL_ERROR "GRASPSYNTH_HDF5 is on but HDF5 was not found (apt-get install libhdf5-dev)")
endif()

# graspsynth_add_library(NAME SOURCES src... [PUBLIC deps...] [PRIVATE deps...]): the library
# target of one room, graspsynth::NAME, with its public headers in NAME/include. The one place
# that also installs it: `cmake --install` puts libgraspsynth_NAME.a and the room's headers under
# the prefix and exports the target as graspsynth::NAME (find_package(graspsynth), README
# "Installing the C++ library"). Position-independent, so that the Python module (a shared
# object) can link the static libraries.
include(GNUInstallDirs)
set(GRASPSYNTH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/graspsynth)
function(graspsynth_add_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} ${L_SOURCES})
  add_library(graspsynth::${name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES OUTPUT_NAME graspsynth_${name} EXPORT_NAME ${name}
                                           POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE} $<BUILD_INTERFACE:graspsynth_warnings>)
  install(TARGETS ${name} EXPORT graspsynthTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(quality)
add_subdirectory(planner)
add_subdirectory(io)
add_subdirectory(bench)
add_subdirectory(viewer)
add_subdirectory(exporters)

# MuJoCo (Debian libmujoco-dev 2.2.2) for `graspsynth validate`: optional, on when found. Found
# by header and library, since not every package ships a CMake config.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  set(GRASPSYNTH_MUJOCO_FOUND ON)
else()
  set(GRASPSYNTH_MUJOCO_FOUND OFF)
endif()
option(GRASPSYNTH_WITH_MUJOCO "Build graspsynth validate with MuJoCo (libmujoco-dev)" ${GRASPSYNTH_MUJOCO_FOUND})
if(GRASPSYNTH_WITH_MUJOCO)
  if(NOT GRASPSYNTH_MUJOCO_FOUND)
    message(FATAL_ERROR "GRASPSYNTH_WITH_MUJOCO is ON but mujoco/mujoco.h or libmujoco was not found (apt-get install libmujoco-dev)")
  endif()
  set(GRASPSYNTH_MUJOCO_TARGET ${MUJOCO_LIBRARY})
  add_subdirectory(sim)
  message(STATUS "graspsynth: MuJoCo found (${MUJOCO_LIBRARY}): validate simulates grasps")
else()
  message(STATUS "graspsynth: without MuJoCo: validate only says how to install it")
endif()

add_subdirectory(dataset)
add_subdirectory(apps)

# The installed CMake package (README "Installing the C++ library"): every room's target, as
# graspsynth_add_library exported it, plus graspsynthConfig.cmake with its dependencies.
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/graspsynthConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/graspsynthConfig.cmake
  INSTALL_DESTINATION ${GRASPSYNTH_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/graspsynthConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT graspsynthTargets NAMESPACE graspsynth:: DESTINATION ${GRASPSYNTH_INSTALL_CMAKEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/graspsynthConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/graspsynthConfigVersion.cmake
        DESTINATION ${GRASPSYNTH_INSTALL_CMAKEDIR})

if(GRASPSYNTH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The fuzz harnesses: replay tests in every build with tests, libFuzzer binaries with
# GRASPSYNTH_FUZZ.
if(GRASPSYNTH_BUILD_TESTS OR GRASPSYNTH_FUZZ)
  add_subdirectory(fuzz)
endif()
# The Python module `graspsynth` (python/, pybind11): on when pybind11 and Python's development
# files are found. Debian's /usr/bin/python3 is preferred (its numpy and pybind11); set
# Python_EXECUTABLE for another interpreter (pip install . does).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
# Not in sanitizer or fuzz builds: an instrumented extension does not load into an
# uninstrumented interpreter.
if(Python_FOUND AND pybind11_FOUND AND NOT GRASPSYNTH_SANITIZE AND NOT GRASPSYNTH_FUZZ)
  set(GRASPSYNTH_PYTHON_FOUND ON)
else()
  set(GRASPSYNTH_PYTHON_FOUND OFF)
endif()
option(GRASPSYNTH_WITH_PYTHON "Build the Python module graspsynth into build/python (pybind11-dev, python3-dev)"
       ${GRASPSYNTH_PYTHON_FOUND})
if(GRASPSYNTH_WITH_PYTHON)
  if(NOT GRASPSYNTH_PYTHON_FOUND)
    message(FATAL_ERROR "GRASPSYNTH_WITH_PYTHON is ON but pybind11 or Python's development files were not found "
                        "(apt-get install pybind11-dev python3-dev), or this is a sanitizer or fuzz build")
  endif()
  add_subdirectory(python)
  message(STATUS "graspsynth: Python module with ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")
else()
  message(STATUS "graspsynth: without the Python module (GRASPSYNTH_WITH_PYTHON off)")
endif()
if(GRASPSYNTH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
