# python: the Python module `graspsynth` (pybind11; README "Python"): quality, load_mesh,
# Hand.load and plan, numpy in and out. Built into build/python (PYTHONPATH=build/python), or by
# `pip install .` (setup.py runs this CMake project). Depends on io (the grasps file a plan
# becomes) and everything below it; nothing depends on it.
pybind11_add_module(graspsynth_python MODULE src/module.cpp)
set_target_properties(graspsynth_python PROPERTIES
  OUTPUT_NAME graspsynth
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(graspsynth_python PRIVATE graspsynth::io graspsynth::planner graspsynth::geometry
  graspsynth::quality graspsynth::core nlohmann_json::nlohmann_json graspsynth_warnings)
target_compile_definitions(graspsynth_python PRIVATE GRASPSYNTH_VERSION="${PROJECT_VERSION}")

# pip install . passes GRASPSYNTH_PYTHON_INSTALL_DIR (where the wheel's files go).
if(GRASPSYNTH_PYTHON_INSTALL_DIR)
  install(TARGETS graspsynth_python LIBRARY DESTINATION ${GRASPSYNTH_PYTHON_INSTALL_DIR} COMPONENT python)
endif()

if(GRASPSYNTH_BUILD_TESTS)
  # pytest with the interpreter the module was built for (Debian's python3-pytest), against
  # build/python and the command line tool (the same-seed check).
  add_test(NAME python_module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRASPSYNTH_CLI=$<TARGET_FILE:graspsynth>;GRASPSYNTH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
