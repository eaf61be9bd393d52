# The studio's server, in process: its API, limits, errors, jobs and event streams.
spatialcot_add_test(studio_test
  SOURCES studio_test.cc
  LIBS spatialcot_studio spatialcot::planner spatialcot::sim spatialcot::vlm spatialcot::solvers
       PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(studio_test PRIVATE
    SPATIALCOT_REPO_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
