#include "cli/plate_options.hpp"

#include "common/error.hpp"
#include "plate_mechanics/materials.hpp"

namespace nvs::cli {

void add_plate_options(CLI::App* verb, PlateOptions& o, bool with_air) {
  verb->add_option("--a", o.a, "side along x (m)")->required();
  verb->add_option("--b", o.b, "side along y (m)")->required();
  verb->add_option("--h", o.h, "thickness (m)")->required();
  verb->add_option("--material", o.material, "preset: steel, stainless-steel, aluminium, brass, glass, mylar");
  verb->add_option("--E", o.E, "Young's modulus (Pa); overrides the preset");
  verb->add_option("--nu", o.nu, "Poisson's ratio, in (-1, 0.5); overrides the preset");
  verb->add_option("--rho", o.rho, "density (kg/m^3); overrides the preset");
  verb->add_option("--T", o.T, "in-plane tension per unit length (N/m)")->capture_default_str();
  verb->add_option("--kind", o.kind, "plate (bending stiffness D) or membrane (D = 0, needs T > 0)")->capture_default_str();
  if (!with_air) return;
  verb->add_flag("--in-air", o.in_air, "add the air's mass of eq. 6.10, omega solved self-consistently");
  verb->add_option("--rho-air", o.air.rho_air, "air density (kg/m^3)")->capture_default_str();
  verb->add_option("--bulk-modulus", o.air.bulk_modulus, "air bulk modulus (Pa)")->capture_default_str();
  verb->add_option("--air-sides", o.air.sides, "faces in contact with air: 1 (eq. 6.10) or 2")->capture_default_str();
  verb->add_option("--air-wavenumber", o.air_wavenumber,
                   "wavenumber in eq. 6.10: mode (pi sqrt(k^2/a^2 + l^2/b^2)) or thesis (twice that)")
      ->capture_default_str();
}

plate::Plate plate_from_options(const PlateOptions& o) {
  plate::Plate p;
  p.E = p.nu = p.rho = NAN;
  p.kind = plate::parse_plate_kind(o.kind, "--kind");
  p.a = o.a;
  p.b = o.b;
  p.h = o.h;
  p.T = o.T;
  if (!o.material.empty()) {
    const plate::Material m = plate::material_or_error(o.material, "--material");
    p.E = m.E;
    p.nu = m.nu;
    p.rho = m.rho;
  }
  if (!std::isnan(o.E)) p.E = o.E;
  if (!std::isnan(o.nu)) p.nu = o.nu;
  if (!std::isnan(o.rho)) p.rho = o.rho;
  const bool needs_elastic = p.kind == plate::PlateKind::plate;
  if (std::isnan(p.rho) || (needs_elastic && (std::isnan(p.E) || std::isnan(p.nu)))) {
    throw InputError(needs_elastic ? "the plate's material is missing: give --material NAME or all of --E, --nu, --rho"
                                   : "the membrane's density is missing: give --material NAME or --rho");
  }
  plate::validate_plate(p, "plate");
  return p;
}

std::optional<plate::AirLoading> air_from_options(const PlateOptions& o) {
  if (!o.in_air) return std::nullopt;
  plate::AirLoading air = o.air;
  air.wavenumber = plate::parse_air_wavenumber(o.air_wavenumber, "--air-wavenumber");
  plate::validate_air_loading(air, "--in-air");
  return air;
}

nlohmann::json plate_json(const plate::Plate& p, const PlateOptions& o) {
  nlohmann::json j{{"a", p.a}, {"b", p.b}, {"h", p.h}, {"E", p.E}, {"nu", p.nu}, {"rho", p.rho}, {"T", p.T},
                   {"kind", plate::to_string(p.kind)}, {"D", plate::bending_stiffness(p)}};
  if (!o.material.empty()) j["material"] = o.material;
  return j;
}

}  // namespace nvs::cli
