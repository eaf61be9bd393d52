# The studio's server (a static library; its page is compiled in): apps/studio.
add_subdirectory(studio)

# The `spatialcot` command line: main.cc plus one cmd_<module>.cc per module, each registering its
# subcommands with SPATIALCOT_REGISTER_COMMANDS.
add_executable(spatialcot
  spatialcot/main.cc
  spatialcot/cmd_house.cc
  spatialcot/cmd_house_render.cc
  spatialcot/cmd_house_episodes.cc
  spatialcot/cmd_sim.cc
  spatialcot/cmd_vlm.cc
  spatialcot/cmd_vlm_priors.cc
  spatialcot/cmd_scenegraph.cc
  spatialcot/cmd_planner.cc
  spatialcot/cmd_objectnav.cc
  spatialcot/cmd_solvers.cc
  spatialcot/cmd_datagen.cc
  spatialcot/cmd_studio.cc
)
# apps sees every module.
target_link_libraries(spatialcot PRIVATE
  spatialcot::core spatialcot::scenegraph spatialcot::solvers spatialcot::vlm spatialcot::sim
  spatialcot::planner spatialcot::datagen spatialcot_studio CLI11::CLI11)
spatialcot_set_warnings(spatialcot)
