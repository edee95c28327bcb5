// Material presets for plates and membranes: Young's modulus, Poisson's ratio and density, each with
// where the value comes from. A preset is only a starting point: every value can be overridden.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace nvs::plate {

struct Material {
  std::string name;
  double E = 0.0;    // Pa
  double nu = 0.0;   // -
  double rho = 0.0;  // kg/m^3
  std::string source;
};

const std::vector<Material>& material_presets();

std::optional<Material> find_material(std::string_view name);

// InputError listing the presets when the name is unknown.
Material material_or_error(std::string_view name, std::string_view option);

}  // namespace nvs::plate
