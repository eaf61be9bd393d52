add_executable(spatialcot
  spatialcot/main.cc
)
target_link_libraries(spatialcot PRIVATE spatialcot::core CLI11::CLI11)
spatialcot_set_warnings(spatialcot)
