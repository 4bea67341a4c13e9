include(GoogleTest)

# graspsynth_add_test(NAME SOURCES... LIBS ...): one GoogleTest binary in build/bin.
function(graspsynth_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main graspsynth_warnings)
  target_compile_definitions(${name} PRIVATE
    GRASPSYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRASPSYNTH_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

graspsynth_add_test(test_wrench SOURCES test_wrench.cpp LIBS graspsynth::quality)
graspsynth_add_test(test_gws SOURCES test_gws.cpp LIBS graspsynth::quality)
graspsynth_add_test(test_qhull SOURCES test_qhull.cpp LIBS graspsynth::quality)
graspsynth_add_test(test_cross_check SOURCES test_cross_check.cpp LIBS graspsynth::quality)
graspsynth_add_test(test_geometry SOURCES test_geometry.cpp LIBS graspsynth::geometry)
graspsynth_add_test(test_mesh_readers SOURCES test_mesh_readers.cpp LIBS graspsynth::geometry)
graspsynth_add_test(test_proximity SOURCES test_proximity.cpp LIBS graspsynth::geometry)
# Also the sweep's internal separating-axis classification against its GJK ray cast.
target_include_directories(test_proximity PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)
graspsynth_add_test(test_inspect_cli SOURCES test_inspect_cli.cpp
  LIBS graspsynth::geometry nlohmann_json::nlohmann_json)
add_dependencies(test_inspect_cli graspsynth)
graspsynth_add_test(test_cli_quality SOURCES test_cli_quality.cpp
  LIBS graspsynth::quality nlohmann_json::nlohmann_json)
add_dependencies(test_cli_quality graspsynth)
graspsynth_add_test(test_planner SOURCES test_planner.cpp
  LIBS graspsynth::planner graspsynth::io graspsynth::bench nlohmann_json::nlohmann_json)
add_dependencies(test_planner graspsynth)
graspsynth_add_test(test_bench SOURCES test_bench.cpp
  LIBS graspsynth::bench nlohmann_json::nlohmann_json)
add_dependencies(test_bench graspsynth)
graspsynth_add_test(test_io SOURCES test_io.cpp LIBS graspsynth::io nlohmann_json::nlohmann_json)
graspsynth_add_test(test_hostile_inputs SOURCES test_hostile_inputs.cpp LIBS graspsynth::planner)
add_dependencies(test_hostile_inputs graspsynth)
graspsynth_add_test(test_conventions SOURCES test_conventions.cpp LIBS)
graspsynth_add_test(test_physical_quality SOURCES test_physical_quality.cpp LIBS graspsynth::quality)
graspsynth_add_test(test_sim SOURCES test_sim.cpp
  LIBS graspsynth::planner graspsynth::io nlohmann_json::nlohmann_json $<$<BOOL:${GRASPSYNTH_WITH_MUJOCO}>:graspsynth::sim>)
add_dependencies(test_sim graspsynth)
if(GRASPSYNTH_WITH_MUJOCO)
  target_compile_definitions(test_sim PRIVATE GRASPSYNTH_HAVE_MUJOCO=1)
endif()
graspsynth_add_test(test_output SOURCES test_output.cpp LIBS graspsynth::core)
add_dependencies(test_output graspsynth)
# The viewer's pages, also in headless chromium when it is installed (the PNG screenshot is
# decoded with zlib).
find_package(ZLIB REQUIRED)
graspsynth_add_test(test_viewer SOURCES test_viewer.cpp
  LIBS graspsynth::viewer graspsynth::io ZLIB::ZLIB nlohmann_json::nlohmann_json)
add_dependencies(test_viewer graspsynth)
graspsynth_add_test(test_export SOURCES test_export.cpp
  LIBS graspsynth::exporters graspsynth::io nlohmann_json::nlohmann_json)
add_dependencies(test_export graspsynth)
# The exported files read back by PyYAML and json: Debian's python3 (its python3-yaml and
# python3-numpy), before any other python3 on PATH.
find_program(GRASPSYNTH_TEST_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(GRASPSYNTH_TEST_PYTHON python3)
if(GRASPSYNTH_TEST_PYTHON)
  add_test(NAME ExportRoundTrip.ReadBackByPython
    COMMAND ${GRASPSYNTH_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/export_roundtrip.py
            $<TARGET_FILE:graspsynth> ${PROJECT_SOURCE_DIR})
  set_tests_properties(ExportRoundTrip.ReadBackByPython PROPERTIES SKIP_RETURN_CODE 77)
  # The ACRONYM HDF5 export read back by h5py (python3-h5py); skipped without HDF5.
  add_test(NAME ExportRoundTrip.AcronymByH5py
    COMMAND ${GRASPSYNTH_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/export_roundtrip.py
            $<TARGET_FILE:graspsynth> ${PROJECT_SOURCE_DIR} acronym)
  set_tests_properties(ExportRoundTrip.AcronymByH5py PROPERTIES SKIP_RETURN_CODE 77)
endif()
graspsynth_add_test(test_dataset SOURCES test_dataset.cpp
  LIBS graspsynth::dataset graspsynth::planner graspsynth::geometry nlohmann_json::nlohmann_json)
add_dependencies(test_dataset graspsynth)
if(GRASPSYNTH_HDF5)  # reads the merged .h5 back
  target_link_libraries(test_dataset PRIVATE hdf5::hdf5)
  target_compile_definitions(test_dataset PRIVATE GRASPSYNTH_TEST_HDF5=1)
endif()

# The installed package as a user sees it: `cmake --install` into a temporary prefix, then the
# consumer project of consumer/ configured with find_package(graspsynth), built and run (one
# small executable). Not in sanitizer or fuzz builds: the consumer is built without their flags.
if(NOT GRASPSYNTH_SANITIZE AND NOT GRASPSYNTH_FUZZ)
# The core, geometry, quality and planner sources compile for aarch64 (scripts/check-aarch64.sh:
# Debian's cross compiler, which `scripts/setup.sh --test` installs; skipped without it).
add_test(NAME portability.aarch64_compiles
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-aarch64.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(portability.aarch64_compiles PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cmake_package
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer -DGENERATOR=${CMAKE_GENERATOR}
          -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
endif()
