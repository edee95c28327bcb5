add_library(nvs_coarsen2d
  cone_landscape.cpp apollonius_neighbours.cpp cell_boundary.cpp apex_grid.cpp cell_integrals.cpp klu_factorisation.cpp volume_constraint.cpp cone_dynamics.cpp initial_cones.cpp cone_ensemble.cpp snapshots.cpp work_precision.cpp)
add_library(nvs::coarsen2d ALIAS nvs_coarsen2d)
target_include_directories(nvs_coarsen2d PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nvs_coarsen2d PUBLIC nvs::common PRIVATE CGAL::CGAL GSL::gsl Eigen3::Eigen SuiteSparse::KLU SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunnonlinsolfixedpoint_shared nvs_warnings)
