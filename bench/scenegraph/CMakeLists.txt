# Scene-graph benchmarks: Google Benchmark timing and the C++ side of the Open3D comparison.
add_executable(scenegraph_bench scenegraph_bench.cc)
target_link_libraries(scenegraph_bench PRIVATE spatialcot::scenegraph benchmark::benchmark)
spatialcot_set_warnings(scenegraph_bench)

add_executable(scenegraph_compare scenegraph_compare.cc)
target_link_libraries(scenegraph_compare PRIVATE spatialcot::scenegraph)
spatialcot_set_warnings(scenegraph_compare)
