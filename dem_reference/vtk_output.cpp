#include "dem_reference/vtk_input.hpp"
#include "dem_reference/vtk_output.hpp"

#include "common/atomic_file.hpp"
#include "common/number_format.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

namespace nvs::dem {

std::vector<std::size_t> id_order(const Particles& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  return order;
}

void write_vtp_snapshot(const std::filesystem::path& path, const Particles& p) {
  const auto order = id_order(p);
  std::ostringstream out;
  out.precision(9);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << p.size() << "\" NumberOfVerts=\"" << p.size()
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n<Points>\n"
      << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto i : order) out << p.x[i] << ' ' << p.y[i] << ' ' << p.z[i] << '\n';
  out << "</DataArray>\n</Points>\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
      << "<DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">\n";
  for (const auto i : order) out << p.id[i] << '\n';
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (const auto i : order) out << p.radius[i] << '\n';
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto i : order) out << p.vx[i] << ' ' << p.vy[i] << ' ' << p.vz[i] << '\n';
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"angular_velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto i : order) out << p.wx[i] << ' ' << p.wy[i] << ' ' << p.wz[i] << '\n';
  out << "</DataArray>\n</PointData>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < p.size(); ++k) out << k << '\n';
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < p.size(); ++k) out << k + 1 << '\n';
  out << "</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_file_atomically(path, out.str());
}

PvdCollection PvdCollection::continuing(const std::filesystem::path& path, double before) {
  PvdCollection c(path);
  if (!std::filesystem::exists(path)) return c;
  for (const auto& e : read_pvd(path)) {
    if (e.time < before) c.entries_.emplace_back(e.time, e.file.lexically_relative(path.parent_path()).generic_string());
  }
  return c;
}

void PvdCollection::add(double time, const std::string& file) {
  entries_.emplace_back(time, file);
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& [t, f] : entries_) out << "<DataSet timestep=\"" << format_double(t) << "\" part=\"0\" file=\"" << f << "\"/>\n";
  out << "</Collection>\n</VTKFile>\n";
  write_file_atomically(path_, out.str());
}

}  // namespace nvs::dem
