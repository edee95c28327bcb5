#include "dem_reference/gas/gas_vtk.hpp"

#include "common/atomic_file.hpp"

#include <sstream>

namespace nvs::dem::gas {

void write_gas_snapshot(const std::filesystem::path& path, const GasSolver& solver) {
  const GridShape& grid = solver.grid();
  const GasFields& f = solver.fields();
  const auto& n = grid.cells;
  const double p0 = solver.gas().pressure;
  std::ostringstream out;
  out.precision(9);
  std::ostringstream extent;
  extent << "0 " << n[0] << " 0 " << n[1] << " 0 " << n[2];
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<ImageData WholeExtent=\"" << extent.str() << "\" Origin=\"" << grid.lower.x << ' ' << grid.lower.y << ' '
      << grid.lower.z << "\" Spacing=\"" << grid.spacing.x << ' ' << grid.spacing.y << ' ' << grid.spacing.z << "\">\n"
      << "<Piece Extent=\"" << extent.str() << "\">\n<CellData Scalars=\"pressure\" Vectors=\"velocity\">\n";
  // Every cell in VTK's order: x fastest, then y, then z.
  const auto each_cell = [&](auto&& write) {
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) write(i, j, k);
  };
  out << "<DataArray type=\"Float64\" Name=\"porosity\" format=\"ascii\">\n";
  each_cell([&](int i, int j, int k) { out << f.porosity(i, j, k) << '\n'; });
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"pressure\" format=\"ascii\">\n";
  each_cell([&](int i, int j, int k) { out << p0 + f.pressure(i, j, k) << '\n'; });
  // p - p0 beside p: nine digits of 1e5 Pa would round away the millipascals that drive the flow.
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"gauge_pressure\" format=\"ascii\">\n";
  each_cell([&](int i, int j, int k) { out << f.pressure(i, j, k) << '\n'; });
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"density\" format=\"ascii\">\n";
  each_cell([&](int i, int j, int k) { out << f.density(i, j, k) << '\n'; });
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  each_cell([&](int i, int j, int k) {
    out << solver.cell_velocity(0, i, j, k) << ' ' << solver.cell_velocity(1, i, j, k) << ' '
        << solver.cell_velocity(2, i, j, k) << '\n';
  });
  out << "</DataArray>\n</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
  write_file_atomically(path, out.str());
}

}  // namespace nvs::dem::gas
