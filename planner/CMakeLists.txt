# planner: the hand model and its loaders, candidate evaluation and the OMPL grasp search. Joins geometry and
# quality. urdfdom, nlohmann_json and OMPL stay inside the .cpp files.
graspsynth_add_library(planner
  SOURCES
    src/builtin_hands.cpp
    src/hand_model.cpp
    src/hand_config.cpp
    src/urdf_reader.cpp
    src/grasp_evaluator.cpp
    src/grasp_sampler.cpp
    src/grasp_search.cpp
    src/planner.cpp
    src/plan_settings.cpp
  PUBLIC graspsynth::geometry graspsynth::quality Eigen3::Eigen
  PRIVATE ${OMPL_LIBRARIES} urdfdom::urdfdom_model nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
