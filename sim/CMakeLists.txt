# spatialcot::sim — the tabletop rearrangement world: categories, goal predicates, task generator,
# analytic ray-cast rendering (RGB, depth, organized cloud), Cairo overlays, the move/done world.
spatialcot_add_module(sim SOURCES
  src/categories.cc
  src/generator.cc
  src/overlay.cc
  src/predicates.cc
  src/render.cc
  src/task_io.cc
  src/world.cc
)
target_link_libraries(spatialcot_sim
  PUBLIC spatialcot::core
  PRIVATE PkgConfig::CAIRO)
