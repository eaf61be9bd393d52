spatialcot_add_test(planner_test
  SOURCES charts_test.cc cli_loop_test.cc loop_test.cc objectnav_test.cc perception_test.cc
  LIBS spatialcot::planner spatialcot::sim spatialcot::vlm spatialcot::solvers spatialcot::scenegraph)
# objectnav_test.cc tests the loop's private parts (acting, metrics) too.
target_include_directories(planner_test PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
