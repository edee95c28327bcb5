// Reading a DEM scene from TOML (toml++). Validated on load: a TOML syntax error, an unknown key, a
// value of the wrong type, a missing required value or one out of range is an InputError of the
// form `FILE:LINE: key 'table.key': reason`. data/scenes/ holds the shipped scenes; docs/dem.md
// lists every key.
#pragma once

#include "dem_reference/scene.hpp"

#include <filesystem>

namespace nvs::dem {

Scene load_scene(const std::filesystem::path& path);

}  // namespace nvs::dem
