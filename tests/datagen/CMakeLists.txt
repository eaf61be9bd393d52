spatialcot_add_test(datagen_test
  SOURCES datagen_test.cc cluster_files_test.cc fast_paths_test.cc rationale_server_test.cc
  LIBS spatialcot::datagen spatialcot::sim spatialcot::solvers spatialcot::core PkgConfig::HTTPLIB
       PkgConfig::STB)
# The cluster files (scripts/cluster/) that cluster_files_test.cc runs.
target_compile_definitions(datagen_test PRIVATE SPATIALCOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
