spatialcot_add_module(core SOURCES
  src/camera.cc
  src/coord_text.cc
  src/footprint.cc
  src/free_space.cc
  src/geometry.cc
  src/geometry_cgal.cc
  src/image.cc
  src/io.cc
  src/random.cc
  src/relations.cc
  src/scene_graph.cc
  src/shard.cc
  src/status.cc
  src/tabletop.cc
  src/vocabulary.cc
  src/version.cc
  src/words.cc
)
target_link_libraries(spatialcot_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::STB ZLIB::ZLIB
          # CGAL in src/free_space.cc (exact free space) and src/geometry_cgal.cc (hulls)
          # only: no CGAL type in a header.
          CGAL::CGAL)
target_compile_definitions(spatialcot_core PRIVATE
  SPATIALCOT_VERSION_STRING="${PROJECT_VERSION}"
  SPATIALCOT_DEFAULT_SHARED_DATA_DIR="${SPATIALCOT_SHARED_DATA_DIR}"
  SPATIALCOT_REPOSITORY_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# CGAL's arrangements (Boolean operations of the free space) downcast their DCEL records in a way
# UBSan's vptr check reports ("downcast of address ... which does not point to an object of type
# 'Face'", Arrangement_2_iterators.h): CGAL's design, not ours; the other checks stay on.
if(SPATIALCOT_SANITIZE OR SPATIALCOT_BUILD_FUZZERS)
  set_source_files_properties(src/free_space.cc PROPERTIES COMPILE_OPTIONS "-fno-sanitize=vptr")
endif()
