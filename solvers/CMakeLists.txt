# spatialcot::solvers — placement refinement (Ceres, Ipopt), rearrangement sequencing, navigation
# (grid distances, OMPL). Depends on core only; the solver libraries stay PRIVATE.
spatialcot_add_module(solvers SOURCES
  src/grid.cc
  src/maze.cc
  src/path_ompl.cc
  src/path_planning.cc
  src/placement.cc
  src/placement_ceres.cc
  src/placement_fast.cc
  src/placement_ipopt.cc
  src/placement_json.cc
  src/placement_se2.cc
  src/placement_se2_model.cc
  src/placement_se2_solvers.cc
  src/sequencer.cc
  src/placement_generator.cc
)
target_link_libraries(spatialcot_solvers
  PUBLIC spatialcot::core
  PRIVATE Ceres::ceres spatialcot_dep_ompl spatialcot_dep_ipopt)
