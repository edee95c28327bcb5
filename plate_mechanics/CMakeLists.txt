add_library(nvs_plate_mechanics
  plate.cpp materials.cpp deflection.cpp navier_series.cpp membrane_series.cpp natural_frequency.cpp bending_ratio.cpp work_precision.cpp)
add_library(nvs::plate_mechanics ALIAS nvs_plate_mechanics)
target_include_directories(nvs_plate_mechanics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nvs_plate_mechanics PUBLIC nvs::common PRIVATE GSL::gsl nvs_warnings)
