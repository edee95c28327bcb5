// Options every `nvs plate` verb shares: the plate's size and material (a preset by name, any of
// whose values can be overridden, or E, nu and rho given directly), its tension and kind, and the
// air loading of --in-air. Checked values become a plate::Plate.
#pragma once

#include "plate_mechanics/natural_frequency.hpp"
#include "plate_mechanics/plate.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <string>

namespace nvs::cli {

struct PlateOptions {
  double a = NAN, b = NAN, h = NAN;
  std::string material;
  double E = NAN, nu = NAN, rho = NAN;
  double T = 0.0;
  std::string kind = "plate";
  bool in_air = false;
  plate::AirLoading air;
  std::string air_wavenumber = "mode";
};

// --a --b --h --material --E --nu --rho --T --kind; with_air adds --in-air and its options.
void add_plate_options(CLI::App* verb, PlateOptions& o, bool with_air);

// The checked plate (InputError naming any missing or invalid value).
plate::Plate plate_from_options(const PlateOptions& o);

// The checked air loading, or nothing without --in-air.
std::optional<plate::AirLoading> air_from_options(const PlateOptions& o);

// The plate's inputs as echoed in --json output.
nlohmann::json plate_json(const plate::Plate& p, const PlateOptions& o);

}  // namespace nvs::cli
