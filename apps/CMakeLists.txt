# The `spatialcot` command line: main.cc plus one cmd_<module>.cc per module, each registering its
# subcommands with SPATIALCOT_REGISTER_COMMANDS.
add_executable(spatialcot
  spatialcot/main.cc
  spatialcot/cmd_sim.cc
  spatialcot/cmd_vlm.cc
  spatialcot/cmd_vlm_priors.cc
  spatialcot/cmd_scenegraph.cc
  spatialcot/cmd_planner.cc
  spatialcot/cmd_solvers.cc
)
target_link_libraries(spatialcot PRIVATE spatialcot::core CLI11::CLI11)
target_link_libraries(spatialcot PRIVATE spatialcot::sim)
target_link_libraries(spatialcot PRIVATE spatialcot::scenegraph)
target_link_libraries(spatialcot PRIVATE spatialcot::vlm)
target_link_libraries(spatialcot PRIVATE spatialcot::planner)
target_link_libraries(spatialcot PRIVATE spatialcot::solvers)
spatialcot_set_warnings(spatialcot)
