# The `spatialcot` command line: main.cc plus one cmd_<module>.cc per module, each registering its
# subcommands with SPATIALCOT_REGISTER_COMMANDS.
add_executable(spatialcot
  spatialcot/main.cc
)
target_link_libraries(spatialcot PRIVATE spatialcot::core CLI11::CLI11)
spatialcot_set_warnings(spatialcot)
