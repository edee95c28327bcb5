# newtonstokes (nvs): granular physics where air matters. One build; each module is nvs::<module>.
cmake_minimum_required(VERSION 3.20)
project(newtonstokes VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode arkode ida)
find_package(GSL REQUIRED)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Catch2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)

find_program(NVS_GNUPLOT gnuplot)
if(NOT NVS_GNUPLOT)
  message(WARNING "gnuplot not found: figures will not be rendered (run scripts/install-deps.sh)")
endif()

add_library(nvs_warnings INTERFACE)
target_compile_options(nvs_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

add_subdirectory(common)
add_subdirectory(plate_mechanics)
add_subdirectory(coarsen1d)
add_subdirectory(coarsen2d)
add_subdirectory(chladni_theory)
add_subdirectory(cli)

# A dependency's package configuration may turn CTest's BUILD_TESTING off; the tests have their own switch.
option(NVS_BUILD_TESTS "Build the Catch2 test suite" ON)
if(NVS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
