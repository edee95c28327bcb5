# Catch2 tests, one file per concept; each physical result is checked against an independent value.
include(Catch)
file(GLOB NVS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
# The exit status of a test that cannot run on this build (Catch2 2.x has no skip); CTest reports
# an entry that ends with it as skipped, not passed.
set(NVS_TEST_SKIP_EXIT_CODE 77)
add_executable(nvs_tests test_main.cpp ${NVS_TEST_SOURCES})
target_link_libraries(nvs_tests PRIVATE nvs::coarsen1d nvs::coarsen2d nvs::plate_mechanics nvs::chladni_theory nvs::dem_reference nvs::validation nvs::common
                      Catch2::Catch2 GSL::gsl Eigen3::Eigen nvs_warnings)
target_include_directories(nvs_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(nvs_tests PRIVATE NVS_BINARY="$<TARGET_FILE:nvs>"
                           NVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           NVS_TEST_SKIP_EXIT_CODE=${NVS_TEST_SKIP_EXIT_CODE})
add_dependencies(nvs_tests nvs)
# Every test case is its own CTest entry, except the hidden ones ([.]), registered below.
catch_discover_tests(nvs_tests)
# Needs the DEM engine's AVX-512 rows; skipped on a build without them (test_dem_engine.cpp).
# --warn NoTests: a name that matches no test case fails instead of passing with nothing run.
set(NVS_VECTOR_ROWS_TEST "vector rows: the end of a step on AVX-512 rows equals the scalar loop bit for bit")
add_test(NAME "${NVS_VECTOR_ROWS_TEST}" COMMAND nvs_tests "${NVS_VECTOR_ROWS_TEST}" --warn NoTests)
set_tests_properties("${NVS_VECTOR_ROWS_TEST}" PROPERTIES SKIP_RETURN_CODE ${NVS_TEST_SKIP_EXIT_CODE})
