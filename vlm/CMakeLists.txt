# spatialcot::vlm: prompts, answer parsing, reasoner backends. One source per line.
spatialcot_add_module(vlm SOURCES
  src/heuristic.cc
  src/heuristic_navigation.cc
  src/heuristic_room_priors.cc
  src/heuristic_room_priors_data.cc
  src/heuristic_tabletop.cc
  src/implied_relations.cc
  src/instruction.cc
  src/instruction_paraphrase.cc
  src/instruction_words.cc
  src/noise.cc
  src/openai.cc
  src/parse.cc
  src/prompts.cc
  src/replay.cc
)
target_link_libraries(spatialcot_vlm
  PUBLIC spatialcot::core
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
