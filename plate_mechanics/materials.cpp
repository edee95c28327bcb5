#include "plate_mechanics/materials.hpp"

#include "common/error.hpp"

namespace nvs::plate {

const std::vector<Material>& material_presets() {
  static const std::vector<Material> presets{
      {"steel", 200e9, 0.30, 7850.0,
       "generic carbon steel, the values named in issue 4 (E = 200 GPa, nu = 0.3, rho = 7850 kg/m^3); they give "
       "the thesis's f_22 = 50 Hz for the 1 mm, 0.62 m plate"},
      {"stainless-steel", 193e9, 0.29, 8000.0, "AISI 304 annealed, typical values (ASM Handbook vol. 1; MatWeb AISI 304)"},
      {"aluminium", 68.9e9, 0.33, 2700.0, "aluminium 6061-T6, typical values (ASM Aerospace Specification Metals; MatWeb)"},
      {"brass", 110e9, 0.375, 8530.0, "cartridge brass C26000, typical values (Copper Development Association; MatWeb)"},
      {"glass", 70e9, 0.20, 2500.0, "soda-lime silicate float glass, EN 572-1 (E = 70 GPa, nu = 0.2, rho = 2500 kg/m^3)"},
      {"mylar", 4.8e9, 0.38, 1390.0,
       "DuPont Teijin Films, Mylar polyester film, physical-thermal properties bulletin H-37232-3: tensile modulus "
       "490 kg/mm^2 (4.8 GPa, ASTM D 882), density 1.390 g/cm^3 (ASTM D 1505), Poisson's ratio 0.38 before yield"},
  };
  return presets;
}

std::optional<Material> find_material(std::string_view name) {
  for (const auto& m : material_presets()) {
    if (m.name == name) return m;
  }
  return std::nullopt;
}

Material material_or_error(std::string_view name, std::string_view option) {
  if (auto m = find_material(name)) return *m;
  std::string names;
  for (const auto& m : material_presets()) names += (names.empty() ? "" : ", ") + m.name;
  throw InputError(std::string(option) + " = " + std::string(name) + ": unknown material (presets: " + names + ")");
}

}  // namespace nvs::plate
