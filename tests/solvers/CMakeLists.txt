spatialcot_add_test(solvers_test
  SOURCES navigation_test.cc narrow_passage_test.cc placement_test.cc rotation_test.cc sequencer_test.cc
          cli_test.cc
  LIBS spatialcot::solvers)
# The CLI test runs the spatialcot binary.
if(TARGET spatialcot)
  add_dependencies(solvers_test spatialcot)
endif()
