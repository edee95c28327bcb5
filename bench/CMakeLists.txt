# Benchmarks are run by hand (`cmake --build build --target bench`), never by the tests.
add_executable(nvs_plate_chladni_bench EXCLUDE_FROM_ALL plate_chladni_bench.cpp)
target_link_libraries(nvs_plate_chladni_bench PRIVATE nvs::plate_mechanics nvs::chladni_theory nvs_warnings)
add_executable(nvs_coarsen2d_bench EXCLUDE_FROM_ALL coarsen2d_bench.cpp)
target_link_libraries(nvs_coarsen2d_bench PRIVATE nvs::coarsen2d nvs_warnings)
add_executable(nvs_gas_linear_solvers_bench EXCLUDE_FROM_ALL gas_linear_solvers.cpp)
target_link_libraries(nvs_gas_linear_solvers_bench PRIVATE nvs::gas nvs_warnings)
add_custom_target(bench-gas-linear-solvers
  COMMAND $<TARGET_FILE:nvs_gas_linear_solvers_bench>
  DEPENDS nvs_gas_linear_solvers_bench
  USES_TERMINAL
  COMMENT "the gas pressure correction: Cholesky factor against ICCG")
add_custom_target(bench
  COMMAND ${PROJECT_SOURCE_DIR}/bench/coarsen1d_bench.sh
  COMMAND $<TARGET_FILE:nvs_plate_chladni_bench>
  COMMAND ${PROJECT_SOURCE_DIR}/bench/coarsen2d_bench.sh
  DEPENDS nvs nvs_plate_chladni_bench nvs_coarsen2d_bench
  USES_TERMINAL
  COMMENT "1D coarsening, 2D cone model, plate mechanics and Chladni theory benchmarks")
add_custom_target(bench-coarsen2d
  COMMAND ${PROJECT_SOURCE_DIR}/bench/coarsen2d_bench.sh
  DEPENDS nvs nvs_coarsen2d_bench
  USES_TERMINAL
  COMMENT "2D cone model benchmarks")
add_custom_target(bench-plate-chladni
  COMMAND $<TARGET_FILE:nvs_plate_chladni_bench>
  DEPENDS nvs_plate_chladni_bench
  USES_TERMINAL
  COMMENT "plate mechanics and Chladni theory benchmarks")
