# spatialcot::scenegraph — point clouds to scene graphs (PCL inside, private).
spatialcot_add_module(scenegraph
  SOURCES
    src/builder.cc
    src/cloud_io.cc
    src/egocentric.cc
    src/egocentric_geometric.cc
    src/geometry2d.cc
    src/navigation_map.cc
    src/navigation_map_views.cc
    src/neighbours.cc
    src/pcd_reader.cc
    src/queries.cc
    src/range_fit.cc
    src/render.cc
    src/scoring.cc
)
target_link_libraries(spatialcot_scenegraph
  PUBLIC spatialcot::core
  PRIVATE pcl_common pcl_io pcl_kdtree PkgConfig::CAIRO)
