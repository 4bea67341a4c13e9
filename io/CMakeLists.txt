# io: the project's file formats, read and written in one place: the grasps file
# ("graspsynth.grasps/1": plan writes it; view, export, validate and dataset merge read it) and
# the inputs of `graspsynth quality`, and HDF5 images (io/hdf5.hpp, libhdf5 private, when
# GRASPSYNTH_HDF5) for the dataset merge and the ACRONYM export. Depends on planner (the plan a grasps file is made from) and
# quality; nothing below depends on it.
graspsynth_add_library(io
  SOURCES
    src/grasps_file.cpp
    src/grasps_inputs.cpp
    src/quality_input.cpp
    $<IF:$<BOOL:${GRASPSYNTH_HDF5}>,src/hdf5.cpp,src/no_hdf5.cpp>
  PUBLIC graspsynth::planner graspsynth::quality graspsynth::core)
# HDF5 by its library files and include folder rather than FindHDF5's hdf5::hdf5 target, so that
# the installed package (find_package(graspsynth)) links it without FindHDF5 (which needs C).
if(GRASPSYNTH_HDF5)
  target_link_libraries(io PRIVATE ${HDF5_C_LIBRARIES})
  target_include_directories(io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_compile_definitions(io PRIVATE ${HDF5_C_DEFINITIONS})
endif()
