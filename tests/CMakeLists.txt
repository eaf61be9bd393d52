include(GoogleTest)

# spatialcot_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable per module.
function(spatialcot_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
      SPATIALCOT_TEST_DATA_DIR="${SPATIALCOT_SHARED_DATA_DIR}"
      SPATIALCOT_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
  spatialcot_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "unit;${name}")
endfunction()

spatialcot_add_test(core_test
  SOURCES core/camera_test.cc core/coord_text_test.cc core/footprint_test.cc core/free_space_test.cc core/geometry_test.cc core/io_test.cc
          core/random_test.cc core/relations_test.cc core/scene_graph_test.cc core/shard_test.cc core/status_test.cc core/tabletop_test.cc
          core/vocabulary_test.cc core/words_test.cc
  LIBS spatialcot::core)
# vocabulary_test reads docs/tasks.md's category table.
target_compile_definitions(core_test PRIVATE SPATIALCOT_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")

# The fuzz corpus replay (fuzz/, docs/reliability.md): every corpus file through its target.
spatialcot_add_test(fuzz_replay_test
  SOURCES fuzz_replay_test.cc
  LIBS spatialcot_fuzz_targets)
target_compile_definitions(fuzz_replay_test PRIVATE
    SPATIALCOT_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/fuzz/corpus")

# One folder (and one test executable) per module.
foreach(_module sim scenegraph solvers vlm planner datagen apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_module}/CMakeLists.txt)
    add_subdirectory(${_module})
  endif()
endforeach()

# The studio's page in headless Chromium (Playwright; docs/studio.md).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/studio/CMakeLists.txt)
  add_subdirectory(studio)
endif()

# A downstream project builds against a staged install: find_package(SpatialCoT).
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                 -DCXX=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS "integration" TIMEOUT 600)
