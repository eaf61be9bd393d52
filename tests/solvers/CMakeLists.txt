spatialcot_add_test(solvers_test
  SOURCES navigation_test.cc
  LIBS spatialcot::solvers)
