add_executable(nvs main.cpp coarsen1d_commands.cpp coarsen1d_ensemble.cpp coarsen1d_work_precision.cpp coarsen1d_fit_c.cpp)
target_link_libraries(nvs PRIVATE nvs::coarsen1d nvs::common CLI11::CLI11 nvs_warnings)
