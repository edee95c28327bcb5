#include "dem_reference/checkpoint.hpp"

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

#include <zlib.h>

namespace nvs::dem {

namespace {

constexpr char magic[8] = {'N', 'V', 'S', 'D', 'E', 'M', 'C', 'K'};
// Format 3 adds the particles removed beyond the plate's rim (count and energy); format 2, which
// lacks them, is read as having removed none. Format 4 adds the force field (the gas): a flag, the
// work it did, its force on each particle and its own state; a checkpoint without one restarts a
// scene with gas from a gas at rest (the vacuum-settled bed of faraday_box_settle.toml). Format 5
// ends with the CRC-32 (zlib's) of every byte before it: a bit flipped on disk or in a copy is
// refused as damage, whatever value it hit (the checks of check_state catch only values that
// cannot be, not a velocity changed into one that blows the run up).
constexpr std::uint32_t format_version = 5;
constexpr std::uint32_t first_checksummed_format = 5;
constexpr std::uint32_t oldest_readable_format = 2;
constexpr double max_position = 1e100;  // m

std::uint32_t checksum(const char* data, std::size_t size) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes lengths as uInt: a checkpoint of more than 4 GB goes in pieces.
  constexpr std::size_t piece = 1u << 30;
  for (std::size_t at = 0; at < size; at += piece) {
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data + at), static_cast<uInt>(std::min(piece, size - at)));
  }
  return static_cast<std::uint32_t>(crc);
}

class Writer {
 public:
  template <class T>
  void value(const T& v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T, class A>
  void array(const std::vector<T, A>& v) {
    value(static_cast<std::uint64_t>(v.size()));
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string bytes_;
};

class Reader {
 public:
  Reader(std::string bytes, std::string file) : bytes_(std::move(bytes)), file_(std::move(file)) {}
  template <class T>
  T value() {
    T v;
    take(&v, sizeof(T));
    return v;
  }
  template <class T, class A = std::allocator<T>>
  std::vector<T, A> array() {
    const auto n = value<std::uint64_t>();
    if (n > (bytes_.size() - at_) / sizeof(T)) fail("truncated");
    std::vector<T, A> v(n);
    take(v.data(), n * sizeof(T));
    return v;
  }
  [[noreturn]] void fail(const std::string& why) const { throw InputError("checkpoint " + file_ + ": " + why); }
  bool at_end() const { return at_ == bytes_.size(); }
  // Checks the trailing CRC-32 against the bytes before it and leaves those to be read.
  void take_checksum_trailer() {
    std::uint32_t stored = 0;
    if (bytes_.size() - at_ < sizeof stored) fail("truncated");
    const std::size_t body = bytes_.size() - sizeof stored;
    std::memcpy(&stored, bytes_.data() + body, sizeof stored);
    if (stored != checksum(bytes_.data(), body)) fail("damaged: its CRC-32 does not match its contents");
    bytes_.resize(body);
  }

 private:
  void take(void* out, std::size_t n) {
    if (bytes_.size() - at_ < n) fail("truncated");
    if (n == 0) return;  // an empty array's data() may be null, and memcpy from or to null is undefined
    std::memcpy(out, bytes_.data() + at_, n);
    at_ += n;
  }
  std::string bytes_;
  std::string file_;
  std::size_t at_ = 0;
};

template <class Io, class P>
void each_particle_array(P& p, Io&& io) {
  for (auto* a : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz,
                  &p.radius, &p.mass, &p.inv_mass, &p.inv_inertia}) {
    io(*a);
  }
}

template <class Array>
bool all_finite(const Array& values) {
  return std::all_of(values.begin(), values.end(), [](const auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, Vec3>) {
      return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    } else {
      return std::isfinite(v);
    }
  });
}

// Compressed rows (start of size n + 1 from 0, not decreasing, ending at the entry count).
bool valid_rows(const std::vector<std::uint32_t>& start, std::size_t n, std::size_t entries) {
  if (start.size() != n + 1 || start.front() != 0 || start.back() != entries) return false;
  return std::is_sorted(start.begin(), start.end());
}

// What the engine indexes and steps with, checked before it sees the state: sizes, the neighbour
// list's structure, finite values, counters that count. A checkpoint the engine wrote meets all of
// it; a damaged one must be refused here, naming the file, not crash or spin inside a step.
void check_state(const Reader& r, const EngineState& s, std::size_t n, std::size_t scene_particles, double dt,
                 bool particle_contacts) {
  const Particles& p = s.particles;
  each_particle_array(p, [&](const aligned_vector<double>& a) {
    if (a.size() != n) r.fail("a particle array holds " + std::to_string(a.size()) + " values, the header says " + std::to_string(n) + " particles");
    if (!all_finite(a)) r.fail("a particle array holds a value that is not finite");
  });
  for (std::size_t i = 0; i < n; ++i) {
    // Far beyond any scene, and where the neighbour grid's extent would overflow.
    if (std::max({std::abs(p.x[i]), std::abs(p.y[i]), std::abs(p.z[i])}) > max_position) {
      r.fail("particle " + std::to_string(i) + " lies at (" + format_double(p.x[i]) + ", " + format_double(p.y[i]) + ", " +
             format_double(p.z[i]) + ") m");
    }
    if (!(p.radius[i] > 0.0 && p.mass[i] > 0.0 && p.inv_mass[i] >= 0.0 && p.inv_inertia[i] >= 0.0)) {
      r.fail("particle " + std::to_string(i) + " has radius " + format_double(p.radius[i]) + " m and mass " +
             format_double(p.mass[i]) + " kg (both must be positive)");
    }
  }
  if (p.id.size() != n) r.fail(std::to_string(p.id.size()) + " particle ids for " + std::to_string(n) + " particles");
  std::vector<std::uint8_t> seen(scene_particles, 0);
  for (const std::int64_t id : p.id) {
    if (id < 0 || static_cast<std::uint64_t>(id) >= scene_particles || seen[static_cast<std::size_t>(id)]++ != 0) {
      r.fail("particle id " + std::to_string(id) + " is not one of the scene's " + std::to_string(scene_particles) +
             " particles or appears twice");
    }
  }
  const NeighbourList& nl = s.neighbours;
  const std::size_t pairs = nl.partner.size();
  // A scene without bead-bead contacts keeps no list at all.
  const bool unlisted = nl.row_start.empty() && nl.column_start.empty() && pairs == 0 && nl.stretch.empty() &&
                        nl.column_pair.empty() && nl.outer_shell_pairs == 0;
  if (!(unlisted && !particle_contacts) && (!valid_rows(nl.row_start, n, pairs) || nl.stretch.size() != pairs || !valid_rows(nl.column_start, n, pairs) ||
      nl.column_pair.size() != pairs || nl.outer_shell_pairs > pairs)) {
    r.fail("the neighbour list's arrays do not fit together (" + std::to_string(pairs) + " pairs of " +
           std::to_string(n) + " particles)");
  }
  for (std::size_t i = 0; i < n && !unlisted; ++i) {
    for (std::uint32_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
      if (nl.partner[q] <= i || nl.partner[q] >= n) r.fail("neighbour pair " + std::to_string(q) + " of particle " + std::to_string(i) + " has partner " + std::to_string(nl.partner[q]));
    }
    for (std::uint32_t k = nl.column_start[i]; k < nl.column_start[i + 1]; ++k) {
      if (nl.column_pair[k] >= pairs || nl.partner[nl.column_pair[k]] != i) {
        r.fail("the neighbour list's column of particle " + std::to_string(i) + " names pair " + std::to_string(nl.column_pair[k]) + ", not one of its own");
      }
    }
  }
  if (!all_finite(nl.stretch) || !all_finite(s.wall_stretch)) r.fail("a contact spring is not finite");
  for (const auto* reference : {&s.reference_x, &s.reference_y, &s.reference_z}) {
    if (reference->size() != n || !all_finite(*reference)) r.fail("the neighbour list's reference positions do not fit " + std::to_string(n) + " particles or are not finite");
  }
  // The engine sets time = steps dt after every step, so anything else is damage.
  if (s.steps < 0 || s.time != static_cast<double>(s.steps) * dt) {
    r.fail("time " + format_double(s.time) + " s is not step " + std::to_string(s.steps) + " of " + format_double(dt) + " s");
  }
  if (s.neighbour_builds < 0 || s.contacts < 0 || s.list_built_step < 0 || s.list_built_step > s.steps ||
      s.removed_particles < 0 || static_cast<std::uint64_t>(s.removed_particles) > scene_particles - n) {
    r.fail("a step, build, contact or removal count is out of range");
  }
  for (const double v : {s.dissipated, s.boundary_work, s.stored, s.removed_energy, s.gas_work}) {
    if (!std::isfinite(v)) r.fail("an energy accumulator is not finite");
  }
  for (const double v : {s.max_overlap_fraction, s.last_max_overlap_fraction, s.skin}) {
    if (!(v >= 0.0 && std::isfinite(v))) r.fail("an overlap fraction or the skin is negative or not finite");
  }
  if (!s.field_force.empty() && (s.field_force.size() != n || !all_finite(s.field_force))) {
    r.fail("the gas's forces do not fit " + std::to_string(n) + " particles or are not finite");
  }
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Simulation& sim) {
  const EngineState& s = sim.state();
  Writer w;
  w.bytes_.append(magic, sizeof magic);
  w.value(format_version);
  w.value(static_cast<std::uint64_t>(s.particles.size()));
  w.value(static_cast<std::uint64_t>(sim.surface_count()));
  w.value(sim.settings().time_step);
  each_particle_array(s.particles, [&](const aligned_vector<double>& a) { w.array(a); });
  w.array(s.particles.id);
  const NeighbourList& nl = s.neighbours;
  w.array(nl.row_start);
  w.array(nl.partner);
  w.array(nl.stretch);
  w.array(nl.column_start);
  w.array(nl.column_pair);
  w.array(s.wall_stretch);
  w.array(s.reference_x);
  w.array(s.reference_y);
  w.array(s.reference_z);
  w.value(static_cast<std::uint64_t>(nl.outer_shell_pairs));
  for (const double v : {s.time, s.dissipated, s.boundary_work, s.stored, s.max_overlap_fraction, s.last_max_overlap_fraction, s.skin}) w.value(v);
  for (const long long v : {s.steps, s.neighbour_builds, s.contacts, s.list_built_step}) w.value(v);
  w.value(static_cast<std::uint8_t>(s.forces_ready));
  w.value(s.removed_energy);
  w.value(s.removed_particles);
  const ParticleForceField* field = sim.force_field();
  w.value(static_cast<std::uint8_t>(field != nullptr));
  if (field) {
    w.value(s.gas_work);
    w.array(s.field_force);
    w.array(field->saved_state());
  }
  w.value(checksum(w.bytes_.data(), w.bytes_.size()));
  write_file_atomically(path, w.bytes_);
}

void restore_checkpoint(const std::filesystem::path& path, Simulation& sim, GasOnRestart gas) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("checkpoint " + path.string() + ": cannot be opened");
  Reader r(std::string(std::istreambuf_iterator<char>(in), {}), path.string());
  char head[sizeof magic];
  for (char& c : head) c = r.value<char>();
  if (std::memcmp(head, magic, sizeof magic) != 0) r.fail("not an nvs DEM checkpoint");
  const auto version = r.value<std::uint32_t>();
  if (version < oldest_readable_format || version > format_version) {
    r.fail("format version " + std::to_string(version) + ", expected " + std::to_string(oldest_readable_format) + " to " +
           std::to_string(format_version));
  }
  if (version >= first_checksummed_format) r.take_checksum_trailer();
  const auto n = r.value<std::uint64_t>(), surfaces = r.value<std::uint64_t>();
  const auto dt = r.value<double>();
  if (n > sim.particles().size() || surfaces != sim.surface_count() || dt != sim.settings().time_step) {
    r.fail("written for " + std::to_string(n) + " particles, " + std::to_string(surfaces) + " surfaces and time step " +
           format_double(dt) + "; the scene has " + std::to_string(sim.particles().size()) + ", " +
           std::to_string(sim.surface_count()) + " and " + format_double(sim.settings().time_step));
  }
  EngineState s;
  each_particle_array(s.particles, [&](aligned_vector<double>& a) { a = r.array<double, CacheAlignedAllocator<double>>(); });
  s.particles.id = r.array<std::int64_t, CacheAlignedAllocator<std::int64_t>>();
  s.neighbours.row_start = r.array<std::uint32_t>();
  s.neighbours.partner = r.array<std::uint32_t>();
  s.neighbours.stretch = r.array<Vec3>();
  s.neighbours.column_start = r.array<std::uint32_t>();
  s.neighbours.column_pair = r.array<std::uint32_t>();
  s.wall_stretch = r.array<Vec3, CacheAlignedAllocator<Vec3>>();
  s.reference_x = r.array<double, CacheAlignedAllocator<double>>();
  s.reference_y = r.array<double, CacheAlignedAllocator<double>>();
  s.reference_z = r.array<double, CacheAlignedAllocator<double>>();
  s.neighbours.outer_shell_pairs = r.value<std::uint64_t>();
  for (double* v : {&s.time, &s.dissipated, &s.boundary_work, &s.stored, &s.max_overlap_fraction, &s.last_max_overlap_fraction, &s.skin}) *v = r.value<double>();
  for (long long* v : {&s.steps, &s.neighbour_builds, &s.contacts, &s.list_built_step}) *v = r.value<long long>();
  s.forces_ready = r.value<std::uint8_t>() != 0;
  if (version >= 3) {
    s.removed_energy = r.value<double>();
    s.removed_particles = r.value<long long>();
  }
  std::vector<double> field_state;
  const bool has_field = version >= 4 && r.value<std::uint8_t>() != 0;
  if (has_field) {
    s.gas_work = r.value<double>();
    s.field_force = r.array<Vec3>();
    field_state = r.array<double>();
  }
  if (!r.at_end()) r.fail("trailing bytes");
  const bool drop_gas = has_field && !sim.force_field();
  if (drop_gas && gas == GasOnRestart::refuse) r.fail("holds a gas; the scene has none (--drop-gas switches it off)");
  check_state(r, s, n, sim.particles().size(), dt, sim.settings().particle_contacts);
  if (!all_finite(field_state)) r.fail("the gas state holds a value that is not finite");
  if (drop_gas) s.field_force.clear();
  try {
    sim.restore(std::move(s));
    if (has_field && !drop_gas) sim.force_field()->restore_state(field_state);
  } catch (const InputError& e) {
    r.fail(e.what());
  }
}

}  // namespace nvs::dem
