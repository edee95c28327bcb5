add_library(nvs_chladni_theory
  plate_mode.cpp averaged_acceleration.cpp trajectory_prediction.cpp dimensionless_numbers.cpp plate_driven_flow.cpp work_precision.cpp)
add_library(nvs::chladni_theory ALIAS nvs_chladni_theory)
target_include_directories(nvs_chladni_theory PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nvs_chladni_theory
  PUBLIC nvs::common
  PRIVATE GSL::gsl SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunnonlinsolfixedpoint_shared nvs_warnings)
