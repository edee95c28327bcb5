// Ghost values of the gas fields for the side conditions of gas_boundaries.hpp. Each axis is
// filled over the whole padded range of the other two, x first, then y, then z, so the edges and
// corners of the ghost layers hold values consistent with both sides.
#include "dem_reference/gas/gas_boundaries.hpp"

#include "common/error.hpp"

#include <cstddef>
#include <vector>

namespace nvs::dem::gas {

namespace {

// How the ghosts beyond one side are made from the points inside.
enum class Extension {
  periodic,        // copies from the other side
  mirror_cells,    // about the side, which lies halfway between the last point and the first ghost
  mirror_points,   // about the last point, which lies on the side
  constant,        // the last point's value (zero gradient across a boundary face)
};

struct Rule {
  Extension extension = Extension::mirror_cells;
  double sign = 1.0, offset = 0.0;  // ghost = sign * mirrored value + offset (the mirror extensions)
};

// Applies `rule` to the low (high = 0) or high side of `axis`, on a lattice whose real points
// along it are 0..n-1 and, for periodic sides, repeat with `period`.
void extend(Field& f, int axis, int high, const Rule& rule, int period) {
  const auto& n = f.points();
  const int last = n[axis] - 1;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = -ghost_layers;
    hi[a] = n[a] + ghost_layers;
  }
  lo[axis] = 0;
  hi[axis] = 1;
  // Each line along `axis` through the padded lattice: its point 0 at `base`, a step of `stride`.
  std::vector<double>& values = f.values();
  const auto stride = static_cast<std::ptrdiff_t>(f.stride(axis));
  // The source of ghost m (what it copies or mirrors), along the axis.
  int source[ghost_layers];
  for (int m = 0; m < ghost_layers; ++m) {
    const int ghost = high ? last + 1 + m : -1 - m;
    switch (rule.extension) {
      case Extension::periodic: source[m] = high ? ghost - period : ghost + period; break;
      case Extension::mirror_cells: source[m] = high ? last - m : m; break;
      case Extension::mirror_points: source[m] = high ? last - 1 - m : 1 + m; break;
      case Extension::constant: source[m] = high ? last : 0; break;
    }
  }
  const bool mirrored = rule.extension == Extension::mirror_cells || rule.extension == Extension::mirror_points;
  for (int k = lo[2]; k < hi[2]; ++k) {
    for (int j = lo[1]; j < hi[1]; ++j) {
      for (int i = lo[0]; i < hi[0]; ++i) {
        double* line = values.data() + f.index(i, j, k);
        // Along a periodic axis of faces the point `period` is the first point again.
        if (rule.extension == Extension::periodic && high && last >= period) line[period * stride] = line[0];
        for (int m = 0; m < ghost_layers; ++m) {
          const int ghost = high ? last + 1 + m : -1 - m;
          const double v = line[source[m] * stride];
          line[ghost * stride] = mirrored ? rule.sign * v + rule.offset : v;
        }
      }
    }
  }
}

void set_boundary_face(Field& u, int axis, int high, double value) {
  const auto& n = u.points();
  const int face = high ? n[axis] - 1 : 0;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = 0;
    hi[a] = n[a];
  }
  lo[axis] = face;
  hi[axis] = face + 1;
  for (int k = lo[2]; k < hi[2]; ++k)
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int i = lo[0]; i < hi[0]; ++i) u(i, j, k) = value;
}

double component(const Vec3& v, int c) { return c == 0 ? v.x : c == 1 ? v.y : v.z; }

// On an axis of fewer than ghost_layers + 1 points the outer ghosts mirror points beyond the other
// side, which are that side's ghosts: a second pass over both sides, once the first layers hold
// their values, makes them consistent (a one-cell-thick grid is uniform across its thickness).
int passes(const Field& f, int axis) { return f.points()[axis] < ghost_layers + 1 ? 2 : 1; }

}  // namespace

std::string side_name(int axis, int high) {
  return std::string(1, static_cast<char>('x' + axis)) + (high ? "+" : "-");
}

void check_boundaries(const Boundaries& b) {
  for (int a = 0; a < 3; ++a) {
    const bool low = side(b, a, 0).kind == SideKind::periodic, high = side(b, a, 1).kind == SideKind::periodic;
    if (low != high) {
      throw InputError("gas side " + side_name(a, low ? 0 : 1) + " is periodic but side " + side_name(a, low ? 1 : 0) +
                       " is not: periodic sides come in pairs");
    }
  }
}

void fill_scalar_ghosts(Field& f, const Boundaries& b) {
  for (int a = 0; a < 3; ++a) {
    for (int pass = 0, count = passes(f, a); pass < count; ++pass) {
      for (int s = 0; s < 2; ++s) {
        const bool periodic = side(b, a, s).kind == SideKind::periodic;
        extend(f, a, s, {periodic ? Extension::periodic : Extension::mirror_cells}, f.points()[a]);
      }
    }
  }
}

void fill_pressure_ghosts(Field& p, const Boundaries& b, double reference) {
  for (int a = 0; a < 3; ++a) {
    for (int pass = 0, count = passes(p, a); pass < count; ++pass) {
      for (int s = 0; s < 2; ++s) {
        const Side& sd = side(b, a, s);
        Rule rule{sd.kind == SideKind::periodic ? Extension::periodic : Extension::mirror_cells};
        if (sd.kind == SideKind::pressure) rule = {Extension::mirror_cells, 0.0, sd.pressure - reference};
        extend(p, a, s, rule, p.points()[a]);
      }
    }
  }
}

void fill_velocity_ghosts(Field& u, int c, const Boundaries& b) {
  const int cells_along_c = u.points()[c] - 1;
  for (int a = 0; a < 3; ++a) {
    for (int pass = 0, count = passes(u, a); pass < count; ++pass) {
      for (int s = 0; s < 2; ++s) {
        const Side& sd = side(b, a, s);
        Rule rule;
        if (sd.kind == SideKind::periodic) {
          rule.extension = Extension::periodic;
        } else if (a == c) {
          // The normal velocity on its own boundary face.
          switch (sd.kind) {
            case SideKind::no_slip:
            case SideKind::free_slip:
              set_boundary_face(u, a, s, 0.0);
              rule = {Extension::mirror_points, -1.0, 0.0};
              break;
            case SideKind::inflow:
              set_boundary_face(u, a, s, component(sd.velocity, c));
              rule.extension = Extension::constant;
              break;
            default:
              rule.extension = Extension::constant;
              break;
          }
        } else {
          // Tangential: no-slip and inflow hold the side's tangential velocity on it.
          switch (sd.kind) {
            case SideKind::no_slip:
              rule = {Extension::mirror_cells, -1.0, 0.0};
              break;
            case SideKind::inflow:
              rule = {Extension::mirror_cells, -1.0, 2.0 * component(sd.velocity, c)};
              break;
            default:
              rule = {Extension::mirror_cells, 1.0, 0.0};
              break;
          }
        }
        extend(u, a, s, rule, a == c ? cells_along_c : u.points()[a]);
      }
    }
  }
}

void fill_face_scalar_ghosts(Field& f, int axis, const Boundaries& b) {
  for (int a = 0; a < 3; ++a) {
    for (int pass = 0, count = passes(f, a); pass < count; ++pass) {
      for (int s = 0; s < 2; ++s) {
        const bool periodic = side(b, a, s).kind == SideKind::periodic;
        const Extension mirror = a == axis ? Extension::mirror_points : Extension::mirror_cells;
        extend(f, a, s, {periodic ? Extension::periodic : mirror}, a == axis ? f.points()[a] - 1 : f.points()[a]);
      }
    }
  }
}

}  // namespace nvs::dem::gas
