add_library(nvs_dem_reference
  contact_parameters.cpp particles.cpp plane_wall.cpp flexible_plate.cpp neighbour_list.cpp simulation.cpp
  scene.cpp scene_file.cpp vtk_output.cpp checkpoint.cpp scene_run.cpp lammps_export.cpp)
add_library(nvs::dem_reference ALIAS nvs_dem_reference)
target_include_directories(nvs_dem_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nvs_dem_reference PUBLIC nvs::common PRIVATE nvs::plate_mechanics tomlplusplus::tomlplusplus nvs_warnings)
