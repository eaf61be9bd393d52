# install() rules and an exported CMake package: find_package(SpatialCoT) -> SpatialCoT::core, ...
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(_modules GLOBAL PROPERTY SPATIALCOT_MODULES)
set_target_properties(${_modules} PROPERTIES
    INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS ${_modules} EXPORT SpatialCoTTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(_m core scenegraph solvers vlm sim planner)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${_m}/include)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_m}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
install(EXPORT SpatialCoTTargets NAMESPACE SpatialCoT::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SpatialCoT)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/SpatialCoTConfig.cmake.in
    ${PROJECT_BINARY_DIR}/SpatialCoTConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SpatialCoT)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/SpatialCoTConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/SpatialCoTConfig.cmake
              ${PROJECT_BINARY_DIR}/SpatialCoTConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/SpatialCoT)
if(TARGET spatialcot)
  install(TARGETS spatialcot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set_target_properties(spatialcot PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
