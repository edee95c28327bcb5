// Recording and replaying one cycle of a particle-free gas (gas_cycle.hpp).
#include "dem_reference/coupling/gas_cycle.hpp"

#include "common/elapsed.hpp"
#include "common/error.hpp"
#include "common/number_format.hpp"
#include "common/whole_count.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace nvs::dem::coupling {

namespace {

// The most memory the kept cycle may take.
constexpr double largest_cycle_bytes = 4.0 * 1024 * 1024 * 1024;

// The fields a level holds, in order.
template <class Fields, class Visit>
void each_level_field(Fields& f, const Visit& visit) {
  visit(f.pressure);
  for (int c = 0; c < 3; ++c) visit(f.velocity[c]);
}

}  // namespace

GasCycle::GasCycle(gas::GasSolver& gas, const GasCycleSettings& settings) : settings_(settings) {
  const auto start = std::chrono::steady_clock::now();
  const double dt = settings.gas_time_step;
  if (!(settings.period > 0.0) || !(dt > 0.0)) {
    throw InputError("one-way coupling: the period " + format_double(settings.period) + " s and the gas step " +
                     format_double(dt) + " s must be positive");
  }
  const double ratio = settings.period / dt;
  double whole = 0.0;
  if (!is_whole_count(ratio, whole)) {
    throw InputError("one-way coupling: the period " + format_double(settings.period) + " s is not a whole number of gas steps of " +
                     format_double(dt) + " s (" + format_double(ratio) + "); choose the gas step as the period over a whole number");
  }
  const auto m = static_cast<long long>(whole);
  std::size_t values = 0;
  each_level_field(gas.fields(), [&](const gas::Field& f) { values += f.values().size(); });
  const double bytes = static_cast<double>(m) * static_cast<double>(values) * sizeof(double);
  if (bytes > largest_cycle_bytes) {
    throw InputError("one-way coupling: keeping " + std::to_string(m) + " gas levels of " + std::to_string(values) + " values takes " +
                     format_double(bytes / (1024.0 * 1024 * 1024)) + " GiB, more than " +
                     format_double(largest_cycle_bytes / (1024.0 * 1024 * 1024)) + " GiB (a longer gas step or a coarser grid)");
  }
  levels_.assign(static_cast<std::size_t>(m), std::vector<double>(values, 0.0));
  long long n = 0;
  double speed = 0.0, departure = 0.0;
  for (cycles_ = 1;; ++cycles_) {
    double velocity_change = 0.0, pressure_change = 0.0;
    for (long long l = 0; l < m; ++l) {
      ++n;
      const double t = static_cast<double>(n) * dt;
      try {
        gas.step(dt, settings.body_acceleration(t), t - dt);
      } catch (const SolverError& e) {
        throw SolverError("one-way coupling, recording the particle-free gas, cycle " + std::to_string(cycles_) + ": " + e.what());
      }
      std::vector<double>& kept = levels_[static_cast<std::size_t>(n % m)];
      std::size_t at = 0;
      int field = 0;
      each_level_field(gas.fields(), [&](const gas::Field& f) {
        for (double v : f.values()) {
          const double change = std::abs(v - kept[at]);
          if (field == 0) {
            departure = std::max(departure, std::abs(v));
            pressure_change = std::max(pressure_change, change);
          } else {
            speed = std::max(speed, std::abs(v));
            velocity_change = std::max(velocity_change, change);
          }
          kept[at++] = v;
        }
        ++field;
      });
    }
    if (cycles_ == 1) continue;  // nothing to compare with yet
    auto relative = [](double change, double scale) { return change == 0.0 ? 0.0 : change / scale; };
    change_ = std::max(relative(velocity_change, speed), relative(pressure_change, departure));
    if (change_ <= settings.tolerance) break;
    if (cycles_ >= settings.max_cycles) {
      throw SolverError("one-way coupling: the particle-free gas did not repeat within " + std::to_string(settings.max_cycles) +
                        " cycles of " + format_double(settings.period) + " s: the last cycle changed by " + format_double(change_) +
                        " of its scale (tolerance " + format_double(settings.tolerance) + ")");
    }
  }
  seconds_ = seconds_since(start);
}

long long GasCycle::level_of(double t) const {
  const long long m = levels();
  const long long n = std::llround(t / settings_.gas_time_step);
  return ((n % m) + m) % m;
}

void GasCycle::load(double t, gas::GasSolver& gas) const {
  const std::vector<double>& kept = levels_[static_cast<std::size_t>(level_of(t))];
  std::size_t at = 0;
  each_level_field(gas.fields(), [&](gas::Field& f) {
    std::copy(kept.begin() + static_cast<std::ptrdiff_t>(at), kept.begin() + static_cast<std::ptrdiff_t>(at + f.values().size()),
              f.values().begin());
    at += f.values().size();
  });
  gas.refresh_ghosts();
}

}  // namespace nvs::dem::coupling
