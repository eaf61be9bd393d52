spatialcot_add_test(sim_test
  SOURCES generator_test.cc predicates_test.cc relations_agreement_test.cc render_test.cc
          world_test.cc cli_test.cc
          house_test.cc house_render_test.cc house_episodes_test.cc
  LIBS spatialcot::sim)
