set(GRASPSYNTH_APP_SOURCES
  main.cpp
  common.cpp
  quality_command.cpp
)
add_executable(graspsynth ${GRASPSYNTH_APP_SOURCES})
target_link_libraries(graspsynth PRIVATE graspsynth::quality nlohmann_json::nlohmann_json
  CLI11::CLI11 graspsynth_warnings)
