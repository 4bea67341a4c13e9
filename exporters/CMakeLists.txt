# exporters: `graspsynth export` (issue 13): a grasps file as MoveIt, Isaac, GraspGen or ACRONYM
# (HDF5 through io::Hdf5Image) read grasps. Depends on io (the grasps file and the hand it names) and planner (the hand model).
graspsynth_add_library(exporters
  SOURCES
    src/export.cpp
    src/acronym.cpp
  PUBLIC graspsynth::io graspsynth::planner graspsynth::geometry graspsynth::core
  PRIVATE nlohmann_json::nlohmann_json)
