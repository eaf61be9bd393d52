spatialcot_add_test(scenegraph_test
  SOURCES scenegraph_test.cc
  LIBS spatialcot::scenegraph)
