# Fuzz targets (docs/reliability.md). The bodies are plain libraries, one per module fuzzed, that
# the corpus replay test (tests/fuzz_replay_test.cc) links in the normal build; with
# SPATIALCOT_BUILD_FUZZERS (clang) each target is also a libFuzzer executable
# spatialcot_fuzz_<target> linking only its module (so that one builds without the others).
add_library(spatialcot_fuzz_common STATIC src/scratch.cc)
target_include_directories(spatialcot_fuzz_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spatialcot_fuzz_common PUBLIC spatialcot::core)
spatialcot_set_warnings(spatialcot_fuzz_common)

foreach(_module core vlm solvers scenegraph sim)
  add_library(spatialcot_fuzz_${_module} STATIC src/${_module}_targets.cc)
  target_link_libraries(spatialcot_fuzz_${_module} PUBLIC spatialcot_fuzz_common spatialcot::${_module})
  spatialcot_set_warnings(spatialcot_fuzz_${_module})
endforeach()

# The studio's request bodies (apps/studio; its private handlers).
add_library(spatialcot_fuzz_studio STATIC src/studio_targets.cc)
target_link_libraries(spatialcot_fuzz_studio PUBLIC spatialcot_fuzz_common spatialcot_studio)
target_include_directories(spatialcot_fuzz_studio PRIVATE ${PROJECT_SOURCE_DIR}/apps/studio/src)
spatialcot_set_warnings(spatialcot_fuzz_studio)

# Every target, with the registry AllFuzzTargets().
add_library(spatialcot_fuzz_targets STATIC src/registry.cc)
target_link_libraries(spatialcot_fuzz_targets PUBLIC
  spatialcot_fuzz_core spatialcot_fuzz_vlm spatialcot_fuzz_solvers spatialcot_fuzz_scenegraph
  spatialcot_fuzz_sim spatialcot_fuzz_studio)
spatialcot_set_warnings(spatialcot_fuzz_targets)

# target:module of each fuzzer (fuzz/<target>_fuzzer.cc, seeds in fuzz/corpus/<target>/).
set(_fuzzers
  coord_text:core scene_json:core
  vlm_answer:vlm replay_file:vlm room_priors:vlm
  placement_json:solvers movingai_map:solvers movingai_scenario:solvers
  cloud_pcd:scenegraph cloud_ply:scenegraph
  task_json:sim house_json:sim asset_database:sim
  studio_request:studio)

if(SPATIALCOT_BUILD_FUZZERS)
  add_custom_target(spatialcot_fuzzers)
  foreach(_entry ${_fuzzers})
    string(REPLACE ":" ";" _pair ${_entry})
    list(GET _pair 0 _target)
    list(GET _pair 1 _module)
    add_executable(spatialcot_fuzz_${_target} ${_target}_fuzzer.cc)
    target_link_libraries(spatialcot_fuzz_${_target} PRIVATE spatialcot_fuzz_${_module})
    target_link_options(spatialcot_fuzz_${_target} PRIVATE -fsanitize=fuzzer)
    spatialcot_set_warnings(spatialcot_fuzz_${_target})
    add_dependencies(spatialcot_fuzzers spatialcot_fuzz_${_target})
  endforeach()
endif()
