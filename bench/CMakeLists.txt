# Benchmark programs (Google Benchmark or comparison scripts), one folder per module. Their figures
# go into docs/benchmarks.md, never into tests.
foreach(_module core sim scenegraph solvers vlm planner datagen)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_module}/CMakeLists.txt)
    add_subdirectory(${_module})
  endif()
endforeach()
