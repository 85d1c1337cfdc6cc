# Google Benchmark executables: bench_<topic>.cpp, plus the dense + octree baseline.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE polyfab::polyfab benchmark::benchmark polyfab_warnings)
endforeach()
