add_library(nvs_common
  atomic_file.cpp brent_solver.cpp csv_table.cpp ensemble_folder.cpp merge_times_file.cpp gsl_errors.cpp number_format.cpp power_law_fit.cpp progress.cpp
  random_streams.cpp statistics.cpp tau_statistics.cpp thread_pool.cpp worker_team.cpp figures.cpp batch_journal.cpp ensemble_shards.cpp)
add_library(nvs::common ALIAS nvs_common)
target_include_directories(nvs_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nvs_common PUBLIC nlohmann_json::nlohmann_json Threads::Threads PRIVATE GSL::gsl nvs_warnings)
target_compile_definitions(nvs_common PRIVATE
  NVS_FIGURE_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts/figures"
  NVS_GNUPLOT="${NVS_GNUPLOT}")
