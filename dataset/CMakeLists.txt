# dataset: grasp datasets at scale (`graspsynth dataset`): manifests (a folder of meshes or JSON
# Lines), shards (I/N or a Slurm job array), one atomically written result file per object and
# hand (the plan's grasps file plus labelled negatives), resume, merge (JSON Lines; HDF5 in
# ACRONYM's layout when GRASPSYNTH_HDF5) and status. Depends on io (the grasps file) and bench
# (mesh folders, peak memory); nothing below depends on it. HDF5 through io::Hdf5Image.
graspsynth_add_library(dataset
  SOURCES
    src/manifest.cpp
    src/dataset.cpp
    src/merge_hdf5.cpp
  PUBLIC graspsynth::io graspsynth::planner graspsynth::core
  PRIVATE graspsynth::bench graspsynth::geometry)
