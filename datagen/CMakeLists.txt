spatialcot_add_module(datagen SOURCES
  src/alignment.cc
  src/check.cc
  src/cot.cc
  src/cot_tabletop.cc
  src/driver.cc
  src/dataset_io.cc
  src/forms.cc
  src/geodesic.cc
  src/house_frame.cc
  src/house_samples.cc
  src/image_codec.cc
  src/jpeg_rows.cc
  src/merge.cc
  src/object_samples.cc
  src/table_render.cc
  src/tabletop_samples.cc
  src/views.cc
)
# Public headers include only core; the worlds, solvers and prompts are private.
target_link_libraries(spatialcot_datagen
  PUBLIC spatialcot::core
  PRIVATE spatialcot::sim spatialcot::solvers spatialcot::vlm spatialcot::planner Threads::Threads
          PkgConfig::STB ZLIB::ZLIB)
# The renderers' copies of sim's arithmetic and the JPEG encoder's DCT: never fused into FMAs
# (GCC contracts a * b + c in C++ whenever the target has FMA, e.g. -march=native), so that
# their doubles and bytes do not depend on the target; sim's own build has no FMA (no -march).
# The rays' square roots never see a negative: without errno to set, the loops over a row
# vectorize (the values are the same, IEEE square roots are correctly rounded).
set_source_files_properties(src/table_render.cc PROPERTIES
    COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
set_source_files_properties(src/house_frame.cc src/jpeg_rows.cc src/image_codec.cc
    PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
