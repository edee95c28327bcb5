add_library(nvs_coarsen1d
  landscape.cpp slope_rhs.cpp slope_model_state.cpp merge_events.cpp area_model.cpp
  integrator.cpp stepping_integrator.cpp integrator_cvode.cpp integrator_arkode.cpp integrator_gsl.cpp integrator_dopri5.cpp root_bracket.cpp
  simulate.cpp initial_states.cpp ensemble.cpp ensemble_statistics.cpp
  fit_c.cpp work_precision.cpp)
add_library(nvs::coarsen1d ALIAS nvs_coarsen1d)
target_include_directories(nvs_coarsen1d PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nvs_coarsen1d
  PUBLIC nvs::common
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsolband_shared
          SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunnonlinsolfixedpoint_shared
          GSL::gsl Eigen3::Eigen nvs_warnings)
