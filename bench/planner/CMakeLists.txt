add_executable(planner_bench loop_bench.cc)
target_link_libraries(planner_bench PRIVATE spatialcot::planner spatialcot::sim spatialcot::vlm benchmark::benchmark)
spatialcot_set_warnings(planner_bench)
