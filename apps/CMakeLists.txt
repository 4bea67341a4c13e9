set(GRASPSYNTH_APP_SOURCES
  main.cpp
  common.cpp
  quality_command.cpp
  inspect_command.cpp
  plan_command.cpp
  bench_command.cpp
  stable_poses_command.cpp
  validate_command.cpp
  view_command.cpp
  export_command.cpp
  dataset_command.cpp
)
add_executable(graspsynth ${GRASPSYNTH_APP_SOURCES})
target_link_libraries(graspsynth PRIVATE graspsynth::quality graspsynth::geometry
  graspsynth::planner graspsynth::io graspsynth::bench graspsynth::viewer graspsynth::exporters
  graspsynth::dataset
  nlohmann_json::nlohmann_json
  CLI11::CLI11 graspsynth_warnings)
if(GRASPSYNTH_WITH_MUJOCO)
  target_link_libraries(graspsynth PRIVATE graspsynth::sim)
  target_compile_definitions(graspsynth PRIVATE GRASPSYNTH_HAVE_MUJOCO=1)
endif()

target_compile_definitions(graspsynth PRIVATE GRASPSYNTH_VERSION="${PROJECT_VERSION}")
install(TARGETS graspsynth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Writes the bundled meshes/ (see apps/make_meshes.cpp).
add_executable(make_meshes make_meshes.cpp)
target_link_libraries(make_meshes PRIVATE graspsynth::geometry graspsynth_warnings)
