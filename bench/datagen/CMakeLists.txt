# Training-data generator (datagen) pieces, Google Benchmark: the tabletop view by sim::Render and
# by datagen's renderer, a view and an annotated copy encoded (PNG bands, JPEG), a house's
# distance field by solvers and by datagen's buckets. Figures: docs/datagen.md, "Speed and size".
add_executable(datagen_bench datagen_bench.cc)
target_link_libraries(datagen_bench PRIVATE spatialcot::datagen spatialcot::sim spatialcot::solvers
                      benchmark::benchmark)
target_include_directories(datagen_bench PRIVATE ${PROJECT_SOURCE_DIR}/datagen/src)
spatialcot_set_warnings(datagen_bench)
