# All third-party dependencies come from Debian packages (scripts/install-deps.sh).
# Heavy ones (PCL, CGAL, Ceres, Ipopt, OMPL) stay PRIVATE to the module that uses them.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

# PCL: scenegraph only, for what it uses: point types (common), the PLY reader (io) and the
# kd-tree of unorganized clouds (kdtree). Its segmentation, features and surface blocks were
# measured against the builder's own steps and lost on the real scans (docs/scenegraph.md, "PCL's
# building blocks"); bench/scenegraph asks for them for that benchmark alone.
find_package(PCL 1.12 REQUIRED COMPONENTS common io kdtree)
# CGAL 5.5 is header-only; Release avoids its debug warning.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
# Ceres: solvers only.
find_package(Ceres REQUIRED)
# OMPL 1.5 has no imported target: wrap its variables in one.
find_package(ompl REQUIRED)
if(NOT TARGET spatialcot_dep_ompl)
  add_library(spatialcot_dep_ompl INTERFACE IMPORTED)
  target_include_directories(spatialcot_dep_ompl INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(spatialcot_dep_ompl INTERFACE ${OMPL_LIBRARIES})
endif()
# Ipopt 3.11: pkg-config only; HAVE_CSTDDEF is required by its headers.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
if(NOT TARGET spatialcot_dep_ipopt)
  add_library(spatialcot_dep_ipopt INTERFACE IMPORTED)
  target_link_libraries(spatialcot_dep_ipopt INTERFACE PkgConfig::IPOPT)
  target_compile_definitions(spatialcot_dep_ipopt INTERFACE HAVE_CSTDDEF)
endif()
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(ZLIB REQUIRED)
# Embree 3 (ray tracing of the house world): sim only, in house_render.cc.
find_package(embree 3 REQUIRED)

if(SPATIALCOT_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SPATIALCOT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
