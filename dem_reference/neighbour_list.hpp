// Verlet neighbour list of particle pairs, built by a cell grid (cells at least as wide as the
// largest pair cut-off 2 R_max + skin), with the tangential spring of every pair kept across
// rebuilds (thesis eq. 2.6 needs the contact's history).
//   - Pairs are (i, j) with i < j whose surfaces are closer than `skin`; rows by i, each row ascending
//     in j. The transposed index lists, for each particle, the pairs in which it is the j.
//   - `spatial_order` sorts particles by cell (the axis of fewest cells fastest), so that neighbours
//     are near in memory.
//   - The list stays valid while the particles' displacements since the build, less a common one,
//     stay below skin / 2 (Simulation::list_expired).
// Everything is deterministic: the same positions give the same list whatever the thread count.
#pragma once

#include "common/worker_team.hpp"
#include "dem_reference/particles.hpp"
#include "dem_reference/vec3.hpp"

#include <cstdint>
#include <vector>

namespace nvs::dem {

struct PairHistory {
  std::uint32_t i = 0, j = 0;
  Vec3 stretch;
};

class NeighbourList {
 public:
  std::vector<std::uint32_t> row_start;     // size N + 1
  std::vector<std::uint32_t> partner;       // j of each pair
  std::vector<Vec3> stretch;                // tangential spring of each pair, from i's side
  std::vector<std::uint32_t> column_start;  // size N + 1
  std::vector<std::uint32_t> column_pair;   // pairs in which the particle is the j

  // Pairs whose gap at the build lay in the outer half of the skin, (skin / 2, skin]: how many a
  // wider skin would add per unit of width (Simulation's adaptive skin reads it).
  std::size_t outer_shell_pairs = 0;

  std::size_t pair_count() const { return partner.size(); }

  // Permutation (new index k holds old particle order[k]) that sorts particles by grid cell.
  static std::vector<std::uint32_t> spatial_order(const Particles& p, double cell_width);

  // Builds the pairs for the current positions (cells of width pair_cutoff(p, skin)); springs of
  // pairs in `history` (indices in the current numbering, i < j) are carried over, all others start
  // at zero. With a team of threads the rows are built on all of them (the same list).
  void build(const Particles& p, double skin, std::vector<PairHistory> history, WorkerTeam* team = nullptr);

  // The pairs with a non-zero spring, for carrying across a reordering or into a checkpoint.
  std::vector<PairHistory> active_history() const;

 private:
  // A build's rows of one chunk of particles (build), before they are joined.
  struct RowChunk {
    std::vector<std::uint32_t> partner;
    std::vector<Vec3> stretch;
    std::size_t outer_shell_pairs = 0;
  };
  std::vector<RowChunk> chunks_;
};

// The largest pair cut-off, 2 R_max + skin: the smallest admissible cell width.
double pair_cutoff(const Particles& p, double skin);

}  // namespace nvs::dem
