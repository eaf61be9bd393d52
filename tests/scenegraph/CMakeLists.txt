# egocentric_test.cc renders ProcTHOR houses, so this executable (not the scenegraph library)
# links sim.
# pcd_reader_test.cc compares our PCD reader with PCL's, which it replaced: PCL's io is linked
# here as the reference only.
spatialcot_add_test(scenegraph_test
  SOURCES scenegraph_test.cc egocentric_test.cc pcd_reader_test.cc range_fit_test.cc
  LIBS spatialcot::scenegraph spatialcot::sim pcl_common pcl_io)
