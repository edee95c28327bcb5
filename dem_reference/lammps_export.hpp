// A scene as a LAMMPS input deck, for vacuum scenes too big for one machine and for the benchmark
// against LAMMPS: atom_style sphere, pair gran/hooke/history and fix wall/gran hooke/history with
// the same k_n, k_t, mu and time step, a data file with the particles (the scene's placement, or the
// state of a checkpoint), fix nve/sphere and gravity.
//   - LAMMPS's damping is m_eff gamma times the velocity; ours is 2 beta sqrt(m_eff k)
//     (docs/design.md section 8.2). They agree for a given m_eff; the deck uses the m_eff of two mean
//     particles (and of one for the walls), exact for a monodisperse scene. The notes say so.
//   - A box moving as a whole is exported in its own frame when the scene asks for it (gravity
//     magnitude an equal-style variable g - a_box(t), walls fixed), otherwise the floor and lid
//     wiggle along z (LAMMPS's wiggle moves a wall along its own normal only).
//   - The flexible plate has no LAMMPS counterpart and is refused.
#pragma once

#include "dem_reference/scene.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace nvs::dem {

struct LammpsDeck {
  std::string input;  // the .in file
  std::string data;   // the data file it reads (written beside it as FILE.in.data)
  std::string notes;  // what differs from the nvs run, for stderr
};

// `data_file_name` is how the input refers to the data file; `state` optionally a checkpoint whose
// particles are exported instead of the scene's placement.
LammpsDeck lammps_deck(const Scene& scene, const std::string& data_file_name,
                       const std::optional<std::filesystem::path>& state = std::nullopt, long long run_steps = -1);

}  // namespace nvs::dem
