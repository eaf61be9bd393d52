# vlm_test: one executable for the module. One source per line.
spatialcot_add_test(vlm_test
  SOURCES
    cli_test.cc
    heuristic_navigation_test.cc heuristic_relations_test.cc heuristic_room_priors_test.cc
    heuristic_test.cc
    implied_relations_test.cc
    instruction_test.cc
    noise_test.cc
    openai_test.cc
    parse_corpus_test.cc
    parse_test.cc
    prompts_test.cc
    replay_test.cc
  LIBS spatialcot::vlm PkgConfig::HTTPLIB)
target_compile_definitions(vlm_test PRIVATE
    SPATIALCOT_VLM_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
# cli_test runs the `spatialcot` binary.
if(TARGET spatialcot)
  add_dependencies(vlm_test spatialcot)
endif()
