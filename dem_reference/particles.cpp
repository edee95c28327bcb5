#include "dem_reference/particles.hpp"

#include "common/random_streams.hpp"

#include <cmath>
#include <numbers>

namespace nvs::dem {

namespace {

// Moment of inertia of a solid sphere, I = (2/5) m R^2 (thesis, below eq. 2.3).
constexpr double sphere_inertia_factor = 2.0 / 5.0;

template <class T>
void permute_array(aligned_vector<T>& values, const std::vector<std::uint32_t>& order) {
  aligned_vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = values[order[k]];
  values.swap(out);
}

}  // namespace

void Particles::add(const Vec3& p, const Vec3& v, const Vec3& w, double r, double density) {
  x.push_back(p.x); y.push_back(p.y); z.push_back(p.z);
  vx.push_back(v.x); vy.push_back(v.y); vz.push_back(v.z);
  wx.push_back(w.x); wy.push_back(w.y); wz.push_back(w.z);
  for (auto* f : {&fx, &fy, &fz, &tx, &ty, &tz}) f->push_back(0.0);
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (sphere_inertia_factor * m * r * r));
  id.push_back(static_cast<std::int64_t>(id.size()));
}

void Particles::permute(const std::vector<std::uint32_t>& order) {
  for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius, &mass,
                  &inv_mass, &inv_inertia}) {
    permute_array(*a, order);
  }
  permute_array(id, order);
}

std::vector<double> polydisperse_diameters(std::size_t count, double mean, double sd, double clip_sigma,
                                           std::mt19937_64& stream) {
  std::vector<double> d(count, mean);
  if (sd <= 0.0) return d;
  for (auto& value : d) {
    double z = 0.0;
    do z = standard_normal(stream);
    while (std::abs(z) > clip_sigma);
    value = mean + sd * z;
  }
  return d;
}

}  // namespace nvs::dem
