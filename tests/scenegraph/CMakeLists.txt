# egocentric_test.cc renders ProcTHOR houses, so this executable (not the scenegraph library)
# links sim.
spatialcot_add_test(scenegraph_test
  SOURCES scenegraph_test.cc egocentric_test.cc
  LIBS spatialcot::scenegraph spatialcot::sim)
