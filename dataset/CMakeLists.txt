# dataset: grasp datasets at scale (`graspsynth dataset`): manifests (a folder of meshes or JSON
# Lines), shards (I/N or a Slurm job array), one atomically written result file per object and
# hand (the plan's grasps file plus labelled negatives), resume, merge (JSON Lines; HDF5 in
# ACRONYM's layout when GRASPSYNTH_HDF5) and status. Depends on io (the grasps file) and bench
# (mesh folders, peak memory); nothing below depends on it. HDF5 stays private.
graspsynth_add_library(dataset
  SOURCES
    src/manifest.cpp
    src/dataset.cpp
    $<IF:$<BOOL:${GRASPSYNTH_HDF5}>,src/hdf5.cpp,src/no_hdf5.cpp>
  PUBLIC graspsynth::io graspsynth::planner graspsynth::core
  PRIVATE graspsynth::bench graspsynth::geometry)
# HDF5 by its library files and include folder rather than FindHDF5's hdf5::hdf5 target, so that
# the installed package (find_package(graspsynth)) links it without FindHDF5 (which needs C).
if(GRASPSYNTH_HDF5)
  target_link_libraries(dataset PRIVATE ${HDF5_C_LIBRARIES})
  target_include_directories(dataset SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_compile_definitions(dataset PRIVATE ${HDF5_C_DEFINITIONS})
endif()
