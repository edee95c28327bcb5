# Catch2 tests, one file per concept; each physical result is checked against an independent value.
include(Catch)
file(GLOB NVS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
add_executable(nvs_tests test_main.cpp ${NVS_TEST_SOURCES})
target_link_libraries(nvs_tests PRIVATE nvs::coarsen1d nvs::coarsen2d nvs::plate_mechanics nvs::chladni_theory nvs::dem_reference nvs::validation nvs::common
                      Catch2::Catch2 GSL::gsl Eigen3::Eigen nvs_warnings)
target_include_directories(nvs_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(nvs_tests PRIVATE NVS_BINARY="$<TARGET_FILE:nvs>"
                           NVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(nvs_tests nvs)
catch_discover_tests(nvs_tests)
