#include "dem_reference/neighbour_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace nvs::dem {

namespace {

// At most this many cells per particle: a few particles far from the rest (thrown out of an open
// box) must not make the grid huge; the cells then grow, which only lengthens the search.
constexpr double max_cells_per_particle = 8.0;

// Chunks of rows per thread in a threaded build: several, so that a thread that draws the denser
// part of the bed does not hold the others up.
constexpr std::size_t chunks_per_thread = 4;

struct CellGrid {
  Vec3 origin;
  double width = 1.0;
  std::array<long long, 3> count{1, 1, 1};
  // Cells are numbered with the axis of fewest cells fastest and the one of most slowest. A cell's
  // neighbours then lie at most the two smaller counts' product away in the order (the pressed bed
  // of the Faraday box, 181 x 3 x 16 cells: 48 cells, against 543 with x fastest), and so does the boundary
  // between two threads' runs of particles: fewer particles there receive forces from both threads
  // (simulation.hpp).
  std::array<int, 3> axis{0, 1, 2};  // fastest first

  CellGrid(const Particles& p, double min_width) {
    // One cell at the origin when there are no particles (all of them may have left a plate).
    Vec3 lo = p.size() ? p.position(0) : Vec3{}, hi = lo;
    for (std::size_t i = 1; i < p.size(); ++i) {
      lo = {std::min(lo.x, p.x[i]), std::min(lo.y, p.y[i]), std::min(lo.z, p.z[i])};
      hi = {std::max(hi.x, p.x[i]), std::max(hi.y, p.y[i]), std::max(hi.z, p.z[i])};
    }
    origin = lo;
    width = min_width;
    const double cap = std::max(1.0, max_cells_per_particle * static_cast<double>(p.size()));
    for (;;) {
      for (int a = 0; a < 3; ++a) {
        const double extent = a == 0 ? hi.x - lo.x : a == 1 ? hi.y - lo.y : hi.z - lo.z;
        // Held at the cap before the conversion, which overflows (undefined) for a particle very
        // far away; above the cap the cells widen anyway.
        const double cells = std::floor(extent / width) + 1.0;
        count[a] = cells <= cap ? static_cast<long long>(cells) : static_cast<long long>(cap) + 1;
      }
      if (static_cast<double>(count[0]) * static_cast<double>(count[1]) * static_cast<double>(count[2]) <= cap) break;
      width *= 1.5;
    }
    std::stable_sort(axis.begin(), axis.end(), [&](int a, int b) { return count[a] < count[b]; });
  }
  std::array<long long, 3> coordinates(double x, double y, double z) const {
    auto c = [&](double v, double o, long long n) {
      return std::clamp(static_cast<long long>(std::floor((v - o) / width)), 0LL, n - 1);
    };
    return {c(x, origin.x, count[0]), c(y, origin.y, count[1]), c(z, origin.z, count[2])};
  }
  long long index(const std::array<long long, 3>& c) const {
    return (c[axis[2]] * count[axis[1]] + c[axis[1]]) * count[axis[0]] + c[axis[0]];
  }
  long long cells() const { return count[0] * count[1] * count[2]; }
};

}  // namespace

double pair_cutoff(const Particles& p, double skin) {
  const double r_max = p.size() ? *std::max_element(p.radius.begin(), p.radius.end()) : 0.0;
  return 2.0 * r_max + skin;
}

std::vector<std::uint32_t> NeighbourList::spatial_order(const Particles& p, double cell_width) {
  const CellGrid grid(p, cell_width);
  std::vector<long long> cell(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) cell[i] = grid.index(grid.coordinates(p.x[i], p.y[i], p.z[i]));
  std::vector<std::uint32_t> order(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return cell[a] < cell[b]; });
  return order;
}

void NeighbourList::build(const Particles& p, double skin, std::vector<PairHistory> history, WorkerTeam* team) {
  const std::size_t n = p.size();
  const CellGrid grid(p, pair_cutoff(p, skin));
  // Particles of each cell, in index order (counting sort).
  std::vector<std::uint32_t> cell_start(static_cast<std::size_t>(grid.cells()) + 1, 0), members(n);
  std::vector<std::array<long long, 3>> coords(n);
  for (std::size_t i = 0; i < n; ++i) {
    coords[i] = grid.coordinates(p.x[i], p.y[i], p.z[i]);
    ++cell_start[static_cast<std::size_t>(grid.index(coords[i])) + 1];
  }
  for (std::size_t c = 1; c < cell_start.size(); ++c) cell_start[c] += cell_start[c - 1];
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[fill[static_cast<std::size_t>(grid.index(coords[i]))]++] = static_cast<std::uint32_t>(i);
  }

  std::sort(history.begin(), history.end(),
            [](const PairHistory& a, const PairHistory& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });

  // The rows in chunks of consecutive particles, each chunk on any thread, then joined in order:
  // the same list whatever the number of threads. The chunks' buffers are kept from build to
  // build (fresh ones cost page faults at every build).
  const std::size_t chunks = team && team->size() > 1 ? chunks_per_thread * team->size() : 1;
  if (chunks_.size() != chunks) chunks_.resize(chunks);
  row_start.assign(n + 1, 0);
  auto build_rows = [&](std::size_t c) {
    const std::size_t first = n * c / chunks, last = n * (c + 1) / chunks;
    RowChunk& out = chunks_[c];
    out.partner.clear();
    out.stretch.clear();
    // Locals, not the captured references: the pushes below would make the compiler reload them.
    const double *const x = p.x.data(), *const y = p.y.data(), *const z = p.z.data(), *const radius = p.radius.data();
    const double pair_skin = skin;
    std::size_t outer = 0;
    auto carried = std::lower_bound(history.begin(), history.end(), first,
                                    [](const PairHistory& h, std::size_t i) { return h.i < i; });
    std::vector<std::uint32_t> row;
    for (std::size_t i = first; i < last; ++i) {
      row.clear();
      const auto& c3 = coords[i];
      for (long long dz = -1; dz <= 1; ++dz) {
        for (long long dy = -1; dy <= 1; ++dy) {
          for (long long dx = -1; dx <= 1; ++dx) {
            const std::array<long long, 3> nc{c3[0] + dx, c3[1] + dy, c3[2] + dz};
            if (nc[0] < 0 || nc[1] < 0 || nc[2] < 0 || nc[0] >= grid.count[0] || nc[1] >= grid.count[1] ||
                nc[2] >= grid.count[2]) {
              continue;
            }
            const auto cell = static_cast<std::size_t>(grid.index(nc));
            for (std::uint32_t m = cell_start[cell]; m < cell_start[cell + 1]; ++m) {
              const std::uint32_t j = members[m];
              if (j <= i) continue;
              const double rsum = radius[i] + radius[j];
              const double cut = rsum + pair_skin, inner = rsum + 0.5 * pair_skin;
              const double ddx = x[j] - x[i], ddy = y[j] - y[i], ddz = z[j] - z[i];
              const double dist2 = ddx * ddx + ddy * ddy + ddz * ddz;
              if (dist2 < cut * cut) {
                row.push_back(j);
                if (dist2 >= inner * inner) ++outer;
              }
            }
          }
        }
      }
      std::sort(row.begin(), row.end());
      for (const std::uint32_t j : row) {
        while (carried != history.end() && (carried->i < i || (carried->i == i && carried->j < j))) ++carried;
        const bool has = carried != history.end() && carried->i == i && carried->j == j;
        out.partner.push_back(j);
        out.stretch.push_back(has ? carried->stretch : Vec3{});
      }
      row_start[i + 1] = static_cast<std::uint32_t>(row.size());
    }
    out.outer_shell_pairs = outer;
  };
  if (chunks == 1) {
    build_rows(0);
  } else {
    team->for_each_block(chunks, build_rows);
  }
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
  outer_shell_pairs = 0;
  if (chunks == 1) {
    // The old list's buffers become the chunk's for the next build.
    partner.swap(chunks_[0].partner);
    stretch.swap(chunks_[0].stretch);
    outer_shell_pairs = chunks_[0].outer_shell_pairs;
  } else {
    partner.clear();
    stretch.clear();
    for (const RowChunk& c : chunks_) {
      outer_shell_pairs += c.outer_shell_pairs;
      partner.insert(partner.end(), c.partner.begin(), c.partner.end());
      stretch.insert(stretch.end(), c.stretch.begin(), c.stretch.end());
    }
  }

  column_start.assign(n + 1, 0);
  for (const std::uint32_t j : partner) ++column_start[j + 1];
  for (std::size_t k = 1; k <= n; ++k) column_start[k] += column_start[k - 1];
  column_pair.assign(partner.size(), 0);
  std::vector<std::uint32_t> fill(column_start.begin(), column_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t q = row_start[i]; q < row_start[i + 1]; ++q) column_pair[fill[partner[q]]++] = q;
  }
}

std::vector<PairHistory> NeighbourList::active_history() const {
  std::vector<PairHistory> out;
  for (std::size_t i = 0; i + 1 < row_start.size(); ++i) {
    for (std::uint32_t q = row_start[i]; q < row_start[i + 1]; ++q) {
      if (stretch[q].x != 0.0 || stretch[q].y != 0.0 || stretch[q].z != 0.0) {
        out.push_back({static_cast<std::uint32_t>(i), partner[q], stretch[q]});
      }
    }
  }
  return out;
}

}  // namespace nvs::dem
