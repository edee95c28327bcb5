// The gas snapshot (dem_reference/gas/gas_vtk.hpp): a VTK XML ImageData file whose extent, origin
// and spacing are the grid's, and whose cell arrays, read back here by an independent parser, hold
// each cell's porosity, absolute and gauge pressure, density and face-averaged velocity in VTK's cell order
// (cell (i, j, k) at i + nx (j + ny k)).
#include "cli_sandbox.hpp"

#include "dem_reference/gas/gas_solver.hpp"
#include "dem_reference/gas/gas_vtk.hpp"

#include <string>
#include <vector>

using namespace nvs::test;
using namespace nvs::dem::gas;

namespace {

// The value of attribute `name` in the first `<tag ...>` of the text.
std::string attribute(const std::string& text, const std::string& tag, const std::string& name) {
  const auto open = text.find("<" + tag + " ");
  REQUIRE(open != std::string::npos);
  const auto close = text.find('>', open);
  const std::string element = text.substr(open, close - open);
  const auto at = element.find(" " + name + "=\"");
  REQUIRE(at != std::string::npos);
  const auto start = at + name.size() + 3;
  return element.substr(start, element.find('"', start) - start);
}

// The numbers of the DataArray named `name`, and its NumberOfComponents (1 when absent).
struct Array {
  std::vector<double> values;
  int components = 1;
};

Array data_array(const std::string& text, const std::string& name) {
  const auto at = text.find("Name=\"" + name + "\"");
  INFO("DataArray " << name);
  REQUIRE(at != std::string::npos);
  const auto open = text.rfind("<DataArray", at);
  REQUIRE(open != std::string::npos);
  const auto close = text.find('>', at);
  const std::string element = text.substr(open, close - open);
  CHECK(element.find("type=\"Float64\"") != std::string::npos);
  CHECK(element.find("format=\"ascii\"") != std::string::npos);
  Array array;
  const auto comps = element.find("NumberOfComponents=\"");
  if (comps != std::string::npos) array.components = std::stoi(element.substr(comps + 20));
  const auto end = text.find("</DataArray>", close);
  REQUIRE(end != std::string::npos);
  std::istringstream numbers(text.substr(close + 1, end - close - 1));
  for (double v; numbers >> v;) array.values.push_back(v);
  CHECK(numbers.eof());  // nothing but numbers in the array
  return array;
}

// Known face velocities, different on every face and along every axis; what a no-slip box's
// boundary faces then hold (zero normal velocity) is applied by expected_face below.
double face_value(int c, int i, int j, int k) { return (c + 1) * (0.5 + 0.25 * i + 0.125 * j + 0.0625 * k) + 0.001 * c; }

double expected_face(const GridShape& g, int c, int i, int j, int k) {
  const int along = c == 0 ? i : c == 1 ? j : k;
  if (along == 0 || along == g.cells[c]) return 0.0;
  return face_value(c, i, j, k);
}

}  // namespace

TEST_CASE("gas snapshot: ImageData with the grid's geometry and cell arrays in VTK's order", "[gas][vtk]") {
  GridShape grid;
  grid.cells = {3, 2, 4};
  grid.lower = {0.5e-3, -1e-3, 2e-3};
  grid.spacing = {1e-3, 2e-3, 1e-3};
  const GasProperties gas;
  GasSolver solver(grid, Boundaries{}, gas);
  auto& f = solver.fields();
  const auto& n = grid.cells;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        f.pressure(i, j, k) = 10.0 * i + 100.0 * j + 1000.0 * k;
        f.porosity(i, j, k) = 0.4 + 0.01 * i + 0.03 * j + 0.06 * k;
      }
  for (int c = 0; c < 3; ++c) {
    const auto faces = face_points(grid, c);
    for (int k = 0; k < faces[2]; ++k)
      for (int j = 0; j < faces[1]; ++j)
        for (int i = 0; i < faces[0]; ++i) f.velocity[c](i, j, k) = face_value(c, i, j, k);
  }
  solver.refresh_ghosts();

  Sandbox box;
  const auto file = box.dir / "gas_000000.vti";
  write_gas_snapshot(file, solver);
  const std::string text = read_text(file);

  CHECK(attribute(text, "VTKFile", "type") == "ImageData");
  CHECK(attribute(text, "ImageData", "WholeExtent") == "0 3 0 2 0 4");
  CHECK(attribute(text, "Piece", "Extent") == "0 3 0 2 0 4");
  {
    std::istringstream origin(attribute(text, "ImageData", "Origin")), spacing(attribute(text, "ImageData", "Spacing"));
    double o[3], h[3];
    origin >> o[0] >> o[1] >> o[2];
    spacing >> h[0] >> h[1] >> h[2];
    REQUIRE_FALSE(origin.fail());
    REQUIRE_FALSE(spacing.fail());
    CHECK(o[0] == Approx(0.5e-3));
    CHECK(o[1] == Approx(-1e-3));
    CHECK(o[2] == Approx(2e-3));
    CHECK(h[0] == Approx(1e-3));
    CHECK(h[1] == Approx(2e-3));
    CHECK(h[2] == Approx(1e-3));
  }
  // The arrays are cell data, and the file is closed.
  const auto cell_data = text.find("<CellData");
  REQUIRE(cell_data != std::string::npos);
  CHECK(text.find("Name=\"pressure\"") > cell_data);
  CHECK(text.find("</CellData>") > text.find("Name=\"velocity\""));
  CHECK(text.find("</VTKFile>") != std::string::npos);

  const std::size_t cells = 3 * 2 * 4;
  const auto pressure = data_array(text, "pressure");
  const auto gauge = data_array(text, "gauge_pressure");
  const auto density = data_array(text, "density");
  const auto porosity = data_array(text, "porosity");
  const auto velocity = data_array(text, "velocity");
  REQUIRE(pressure.values.size() == cells);
  REQUIRE(gauge.values.size() == cells);
  REQUIRE(density.values.size() == cells);
  REQUIRE(porosity.values.size() == cells);
  CHECK(velocity.components == 3);
  REQUIRE(velocity.values.size() == 3 * cells);

  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        INFO("cell " << i << ' ' << j << ' ' << k);
        const std::size_t at = static_cast<std::size_t>(i + n[0] * (j + n[1] * k));
        const double p = 101325.0 + 10.0 * i + 100.0 * j + 1000.0 * k;  // absolute, Pa
        CHECK(pressure.values[at] == Approx(p).epsilon(1e-12));
        CHECK(gauge.values[at] == Approx(p - 101325.0).epsilon(1e-12));
        CHECK(density.values[at] == Approx(p * 0.029 / (8.314462618 * 293.0)).epsilon(1e-8));
        CHECK(porosity.values[at] == Approx(0.4 + 0.01 * i + 0.03 * j + 0.06 * k).epsilon(1e-8));
        const double u[3] = {0.5 * (expected_face(grid, 0, i, j, k) + expected_face(grid, 0, i + 1, j, k)),
                             0.5 * (expected_face(grid, 1, i, j, k) + expected_face(grid, 1, i, j + 1, k)),
                             0.5 * (expected_face(grid, 2, i, j, k) + expected_face(grid, 2, i, j, k + 1))};
        for (int c = 0; c < 3; ++c) CHECK(velocity.values[3 * at + c] == Approx(u[c]).epsilon(1e-8).margin(1e-12));
      }
}
