spatialcot_add_module(planner SOURCES
  src/charts.cc
  src/eval.cc
  src/objectnav/acting.cc
  src/objectnav/execute.cc
  src/objectnav/metrics.cc
  src/objectnav/pictures.cc
  src/objectnav/records.cc
  src/objectnav/subgoals.cc
  src/objectnav/view.cc
  src/objectnav_eval.cc
  src/objectnav_loop.cc
  src/objectnav_report.cc
  src/perception.cc
  src/reasoner_call.cc
  src/report_util.cc
  src/tabletop/grounding.cc
  src/tabletop/hidden_zones.cc
  src/tabletop/revalidation.cc
  src/tabletop/stacking.cc
  src/tabletop/target_layout.cc
  src/tabletop_loop.cc
)
# Public headers include vlm/reasoner.h (and through it core) and, for the object-goal loop, the
# house world (sim); the rest is private.
target_link_libraries(spatialcot_planner
  PUBLIC spatialcot::core spatialcot::vlm spatialcot::sim
  PRIVATE spatialcot::scenegraph spatialcot::solvers PkgConfig::CAIRO)
# The loops' private parts include each other from src/ ("objectnav/acting.h").
target_include_directories(spatialcot_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
