# The studio (docs/studio.md): a local web app served by the `spatialcot` binary. The server is a
# static library of apps (it sees every module); the page's files (web/) are compiled into it.
file(GLOB _studio_web RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/web CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/web/*.html ${CMAKE_CURRENT_SOURCE_DIR}/web/*.js
     ${CMAKE_CURRENT_SOURCE_DIR}/web/*.css)
list(SORT _studio_web)
set(_studio_web_paths "")
foreach(_f IN LISTS _studio_web)
  list(APPEND _studio_web_paths ${CMAKE_CURRENT_SOURCE_DIR}/web/${_f})
endforeach()
list(JOIN _studio_web "|" _studio_web_joined)
set(_studio_assets ${CMAKE_CURRENT_BINARY_DIR}/studio_assets.cc)
add_custom_command(
  OUTPUT ${_studio_assets}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_studio_assets} -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/web
          "-DFILES=${_studio_web_joined}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${_studio_web_paths} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  VERBATIM
  COMMENT "Embedding the studio's page (${CMAKE_CURRENT_SOURCE_DIR}/web)")

add_library(spatialcot_studio STATIC
  src/files.cc
  src/house_api.cc
  src/jobs.cc
  src/reasoners.cc
  src/reply.cc
  src/server.cc
  src/solvers_api.cc
  src/table_api.cc
  ${_studio_assets}
)
target_include_directories(spatialcot_studio
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(spatialcot_studio
  PUBLIC spatialcot::core
  PRIVATE spatialcot::planner spatialcot::sim spatialcot::vlm spatialcot::solvers
          spatialcot::scenegraph PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
spatialcot_set_warnings(spatialcot_studio)
