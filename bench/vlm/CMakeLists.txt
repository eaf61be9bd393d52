# VLM benchmarks: answers parsed per second (docs/bench-vlm.md).
add_executable(vlm_bench vlm_bench.cc)
target_link_libraries(vlm_bench PRIVATE spatialcot::vlm benchmark::benchmark)
target_compile_definitions(vlm_bench PRIVATE
    SPATIALCOT_VLM_CORPUS_DIR="${PROJECT_SOURCE_DIR}/tests/vlm/corpus")
spatialcot_set_warnings(vlm_bench)
