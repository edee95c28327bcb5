// ParaView-readable gas snapshots: one VTK XML ImageData file (.vti) per snapshot with the grid's
// cells as the image's cells (points at the cell corners: Origin the grid's lower corner, Spacing
// its cell size, WholeExtent "0 nx 0 ny 0 nz") carrying, per cell in VTK's order (x fastest, then y,
// then z), the porosity, the absolute pressure (p0 + the held p - p0, Pa), the gauge pressure
// `gauge_pressure` (p - p0, Pa: its small variations survive the output's nine digits), the
// density (kg/m^3) and the gas velocity averaged from the faces to the cell centre (m/s). Written
// atomically; a series is listed by the caller in a PvdCollection (vtk_output.hpp), as gas.pvd
// naming gas_NNNNNN.vti.
#pragma once

#include "dem_reference/gas/gas_solver.hpp"

#include <filesystem>

namespace nvs::dem::gas {

void write_gas_snapshot(const std::filesystem::path& path, const GasSolver& solver);

}  // namespace nvs::dem::gas
