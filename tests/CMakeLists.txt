find_package(GTest REQUIRED)
include(GoogleTest)

# Tests locate ../shared/data relative to the source tree and skip where it is absent.
set(POLYFAB_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Shared third-party test pairs")
set(POLYFAB_TEST_DATA "${CMAKE_CURRENT_SOURCE_DIR}/data")

add_library(polyfab_test_common STATIC ${CMAKE_CURRENT_SOURCE_DIR}/common/test_common.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/common/voxels.cpp)
target_include_directories(polyfab_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(polyfab_test_common PUBLIC polyfab::polyfab GTest::gtest polyfab_warnings)
target_compile_definitions(polyfab_test_common PUBLIC
  POLYFAB_SHARED_DATA="${POLYFAB_SHARED_DATA}" POLYFAB_TEST_DATA="${POLYFAB_TEST_DATA}"
  POLYFAB_CLI="$<TARGET_FILE:polyfab_cli>")

# One executable per module folder: tests/<module>/*_test.cpp
function(polyfab_test_suite module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT TARGET polyfab_baseline)
    list(FILTER sources EXCLUDE REGEX "/baseline_test\\.cpp$")
  endif()
  if(NOT sources)
    return()
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE polyfab_test_common GTest::gtest_main ${ARGN})
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

polyfab_test_suite(io)
polyfab_test_suite(examples)
polyfab_test_suite(vdbcore OpenVDB::openvdb TBB::tbb)
polyfab_test_suite(sweep OpenVDB::openvdb TBB::tbb)
# The dense baseline of the benchmarks is checked against the engine in test_sweep.
if(TARGET polyfab_baseline AND TARGET test_sweep)
  target_link_libraries(test_sweep PRIVATE polyfab_baseline)
endif()
polyfab_test_suite(mapping)
polyfab_test_suite(fabrication)
if(TARGET test_fabrication)
  # The hull filter (private header hull_points.h) is checked against CGAL's exact hull.
  target_include_directories(test_fabrication PRIVATE ${PROJECT_SOURCE_DIR}/fabrication/src)
  target_link_libraries(test_fabrication PRIVATE CGAL::CGAL)
endif()
polyfab_test_suite(output)
polyfab_test_suite(facade)
polyfab_test_suite(tools)
if(TARGET test_tools)
  add_dependencies(test_tools polyfab_cli)
endif()

# The installed package works from another project, with the README's example as its code.
add_test(NAME Consumer.BuildsAgainstTheInstallTree
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
          -DCLI=$<TARGET_FILE:polyfab_cli> -DPYTHON=$<$<TARGET_EXISTS:polyfab_python>:${Python_EXECUTABLE}>
          -DPYTHON_SITE=${POLYFAB_PYTHON_SITE} -DPYTEST_DIR=${CMAKE_CURRENT_SOURCE_DIR}/python -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(Consumer.BuildsAgainstTheInstallTree PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME Readme.LibraryExampleIsTheConsumer
  COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
          -DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_readme.cmake)

# White-box tests of the mapping module's quadding and Embree wrappers (private headers).
if(TARGET test_mapping)
  target_include_directories(test_mapping PRIVATE ${PROJECT_SOURCE_DIR}/mapping/src)
  target_link_libraries(test_mapping PRIVATE TBB::tbb polyfab_detail embree)
endif()
# White-box tests of the renderer's OBJ reader (private header).
if(TARGET test_output)
  target_include_directories(test_output PRIVATE ${PROJECT_SOURCE_DIR}/output/src)
endif()

# The Python module from the build tree (pytest from Debian's python3-pytest).
if(TARGET polyfab_python)
  add_test(NAME Python.FromTheBuildTree
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.FromTheBuildTree PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;POLYFAB_CLI=$<TARGET_FILE:polyfab_cli>")
endif()

# The parallel OBJ reader is checked against its one-pass twin (private header readers.h).
if(TARGET test_io)
  target_include_directories(test_io PRIVATE ${PROJECT_SOURCE_DIR}/io/src)
  target_link_libraries(test_io PRIVATE TBB::tbb)
endif()

# Fuzz regression files are replayed through the fuzz targets' own input code (fuzz/).
if(TARGET test_vdbcore)
  target_include_directories(test_vdbcore PRIVATE ${PROJECT_SOURCE_DIR}/fuzz
                                                 ${PROJECT_SOURCE_DIR}/vdbcore/src)
endif()
