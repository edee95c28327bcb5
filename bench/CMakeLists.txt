# Benchmarks are scripts (bench/*.sh), run by hand against the built nvs; they are not tests.
add_custom_target(bench
  COMMAND ${PROJECT_SOURCE_DIR}/bench/coarsen1d_bench.sh
  DEPENDS nvs
  USES_TERMINAL
  COMMENT "1D coarsening benchmarks")
