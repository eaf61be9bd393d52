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

# PCL's building blocks against the builder's own steps (issue 18): plane fitting, clustering and
# hulls on the real scans. PCL's segmentation, features and surface components are used here only
# (the library keeps its own steps, docs/scenegraph.md "PCL's building blocks"), so they are asked
# for here and this benchmark is left out when they are missing.
find_package(PCL 1.12 QUIET COMPONENTS segmentation features surface sample_consensus search)
if(PCL_FOUND)
  add_executable(scenegraph_pcl_blocks scenegraph_pcl_blocks.cc)
  target_link_libraries(scenegraph_pcl_blocks PRIVATE spatialcot::scenegraph pcl_common
                        pcl_segmentation pcl_features pcl_surface pcl_sample_consensus pcl_search)
  spatialcot_set_warnings(scenegraph_pcl_blocks)
endif()
