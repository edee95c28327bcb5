// Checkpoints: the engine's whole state (particles in their current memory order, forces, the
// neighbour list with every tangential spring, the wall springs, the list's reference positions,
// time, step count and energy accumulators) in a binary file, so that a restart continues bit for
// bit. The file starts with a magic string and a format version and records the particle and
// surface counts and the time step, which must match the scene it is restarted with (the particles
// may be fewer: those removed beyond the plate's rim).
#pragma once

#include "dem_reference/simulation.hpp"

#include <filesystem>

namespace nvs::dem {

void write_checkpoint(const std::filesystem::path& path, const Simulation& simulation);

// What a restart does with the gas of a checkpoint written with one when the scene has none.
enum class GasOnRestart {
  refuse,  // InputError: the scene is not the one the checkpoint was written for
  drop,    // the gas is switched off: the particles go on in vacuum (its work so far stays in the energy budget)
};

// Reads a checkpoint and restores it into `simulation` (built from the same scene, or from its
// vacuum twin with GasOnRestart::drop). InputError naming the file when it is not a checkpoint, is
// truncated, or belongs to another scene.
void restore_checkpoint(const std::filesystem::path& path, Simulation& simulation, GasOnRestart gas = GasOnRestart::refuse);

}  // namespace nvs::dem
