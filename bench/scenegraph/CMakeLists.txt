# Scene-graph benchmarks: Google Benchmark timing and the C++ side of the Open3D comparison.
add_executable(scenegraph_bench scenegraph_bench.cc)
target_link_libraries(scenegraph_bench PRIVATE spatialcot::scenegraph benchmark::benchmark
                      pcl_common pcl_io)
spatialcot_set_warnings(scenegraph_bench)

add_executable(scenegraph_compare scenegraph_compare.cc)
target_link_libraries(scenegraph_compare PRIVATE spatialcot::scenegraph)
spatialcot_set_warnings(scenegraph_compare)

# Egocentric perception + navigation map on ProcTHOR tiny-val turn-in-place views (renders with
# sim): CPU time per frame and map precision/recall against the house's ground truth.
add_executable(egonav_bench egonav_bench.cc)
target_link_libraries(egonav_bench PRIVATE spatialcot::scenegraph spatialcot::sim)
spatialcot_set_warnings(egonav_bench)
