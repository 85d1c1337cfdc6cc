# Google Benchmark executables: bench_<topic>.cpp, plus the dense + octree baseline.
find_package(benchmark REQUIRED)

# The paper's method done literally (dense array, per-voxel sweeps, BFS, octree): the yardstick.
add_library(polyfab_baseline STATIC ${CMAKE_CURRENT_SOURCE_DIR}/baseline/dense.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/baseline/octree.cpp ${CMAKE_CURRENT_SOURCE_DIR}/baseline/synthetic.cpp)
target_include_directories(polyfab_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/baseline)
target_link_libraries(polyfab_baseline PUBLIC polyfab::vdbcore PRIVATE polyfab::mapping polyfab::examples
  polyfab_warnings)

# Inputs shared by the benchmarks: the cherchi2016 pairs (loaded once) and synthetic polycubes.
set(POLYFAB_BENCH_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
  "Shared third-party pairs for the benchmarks (skipped where absent)")
add_library(polyfab_bench_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/bench_support.cpp)
target_include_directories(polyfab_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(polyfab_bench_support PUBLIC polyfab::polyfab polyfab_baseline
  benchmark::benchmark PRIVATE polyfab_warnings)
target_compile_definitions(polyfab_bench_support PRIVATE
  POLYFAB_BENCH_DATA="${POLYFAB_BENCH_DATA}")

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE polyfab::polyfab polyfab_bench_support TBB::tbb
    benchmark::benchmark polyfab_warnings)
  # Smoke: the smallest resolution once, so that no benchmark rots (benchmarks/run --smoke).
  if(POLYFAB_BUILD_TESTS)
    add_test(NAME bench_smoke_${name}
      COMMAND ${name} --benchmark_filter=/64/ --benchmark_min_time=0.01)
    set_tests_properties(bench_smoke_${name} PROPERTIES TIMEOUT 120 LABELS bench)
  endif()
endforeach()
# The bare-mesh benchmark reads the bunny's model surface from the shared data where present;
# bench_plan times the facade on every shared pair it finds there.
foreach(bench bench_bare bench_plan)
  if(TARGET ${bench})
    target_compile_definitions(${bench} PRIVATE POLYFAB_BENCH_DATA="${POLYFAB_BENCH_DATA}")
  endif()
endforeach()
# The mapping benchmark runs the mapping's own closest-point callback (private header
# mapping/src/point_query.h) in a bare Embree loop beside mapPieces.
if(TARGET bench_mapping)
  target_link_libraries(bench_mapping PRIVATE embree)
  target_include_directories(bench_mapping PRIVATE ${PROJECT_SOURCE_DIR}/mapping/src)
endif()
