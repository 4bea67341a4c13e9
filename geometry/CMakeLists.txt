# geometry: meshes (own readers for OBJ/STL/PLY/OFF, assimp for the rest), mass properties,
# surface sampling, FCL proximity. Knows nothing of grasps. assimp, Qhull and FCL stay private:
# no public header includes them.
graspsynth_add_library(geometry
  SOURCES
    src/mesh.cpp
    src/mesh_loader.cpp
    src/mesh_text.cpp
    src/polygon_triangulation.cpp
    src/mesh_reader_obj.cpp
    src/mesh_reader_stl.cpp
    src/mesh_reader_ply.cpp
    src/mesh_reader_off.cpp
    src/mass_properties.cpp
    src/sampling.cpp
    src/primitives.cpp
    src/triangle_bvh.cpp
    src/box_sweep.cpp
    src/convex_sweep.cpp
    src/proximity.cpp
    src/stable_poses.cpp
  PUBLIC Eigen3::Eigen graspsynth::core
  PRIVATE assimp::assimp fcl)
# The readers round numbers and triangulate polygons in assimp's float arithmetic, which a fused
# multiply-add would change.
set_source_files_properties(src/mesh_text.cpp src/polygon_triangulation.cpp src/mesh_reader_obj.cpp
  src/mesh_reader_stl.cpp src/mesh_reader_ply.cpp src/mesh_reader_off.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
