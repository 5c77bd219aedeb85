#include "lattice.hpp"

#include <sstream>
#include <unistd.h>

#include "errors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pm {

LatticeKind lattice_kind_from_string(const std::string& s) {
  if (s == "hex2d")
    return LatticeKind::Hex2D;
  if (s == "bcc3d")
    return LatticeKind::Bcc3D;
  if (s == "bcc3d_nearest")
    return LatticeKind::Bcc3DNearest;
  if (s == "random2d")
    return LatticeKind::Random2D;
  if (s == "random3d")
    return LatticeKind::Random3D;
  throw std::invalid_argument("unknown lattice '" + s +
                              "' (expected hex2d, bcc3d, bcc3d_nearest, random2d or random3d)");
}

std::string to_string(LatticeKind k) {
  switch (k) {
  case LatticeKind::Hex2D:
    return "hex2d";
  case LatticeKind::Bcc3D:
    return "bcc3d";
  case LatticeKind::Bcc3DNearest:
    return "bcc3d_nearest";
  case LatticeKind::Random2D:
    return "random2d";
  case LatticeKind::Random3D:
    return "random3d";
  }
  return "?";
}

bool is_random_network(LatticeKind k) {
  return k == LatticeKind::Random2D || k == LatticeKind::Random3D;
}

int lattice_dim(LatticeKind k) {
  return k == LatticeKind::Hex2D || k == LatticeKind::Random2D ? 2 : 3;
}
int lattice_stride(LatticeKind k) {
  if (is_random_network(k))
    throw std::invalid_argument("a random network's bond count varies per particle: its slot "
                                "stride is the network's largest (RandomNetwork::max_degree)");
  return k == LatticeKind::Hex2D ? 6 : (k == LatticeKind::Bcc3D ? 14 : 8);
}
int lattice_shells(LatticeKind k) {
  return k == LatticeKind::Bcc3D ? 2 : 1;
}

double shell_distance(LatticeKind k, double r0, int s) {
  if (s == 0)
    return r0;
  if (k == LatticeKind::Bcc3D && s == 1)
    return 2.0 * r0 / std::sqrt(3.0);
  throw std::invalid_argument("lattice " + to_string(k) + " has no shell " + std::to_string(s));
}

double site_measure(LatticeKind k, double r0) {
  if (k == LatticeKind::Hex2D || k == LatticeKind::Random2D)
    return std::sqrt(3.0) / 2.0 * r0 * r0;
  const double a = 2.0 * r0 / std::sqrt(3.0);
  return a * a * a / 2.0; // two sites per cubic cell
}

namespace {

struct Offset {
  int di, dj, dk, ds; // lattice-coordinate step; ds: target sublattice (BCC) or -1 for same
  int shell;
};

// Fills sites and bonds given a site generator over an integer box.
// index(i, j, k, s) -> linear grid id; site_pos(i, j, k, s) -> position.
template <class PosFn, class NeighbourFn>
LatticeSites build(int dim, int stride, int ni, int nj, int nk, int ns, double r0,
                   const Region& region, PosFn site_pos, NeighbourFn neighbours) {
  const double tol = 1e-6 * r0;
  const std::size_t grid = std::size_t(ni) * nj * nk * ns;
  std::vector<std::int64_t> id(grid, -1);
  auto gid = [&](int i, int j, int k, int s) {
    return ((std::size_t(k) * nj + j) * ni + i) * ns + s;
  };
  LatticeSites out;
  out.dim = dim;
  out.stride = stride;
  // Row-major order: k slowest, then j, then i, sublattice fastest.
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
        for (int s = 0; s < ns; ++s) {
          const Vec3 p = site_pos(i, j, k, s);
          if (region.contains(p, tol)) {
            id[gid(i, j, k, s)] = std::int64_t(out.position.size());
            out.position.push_back(p);
          }
        }
  const std::size_t n = out.position.size();
  if (n > 0xFFFFFFF0u)
    throw std::length_error("lattice too large for 32-bit particle indices");
  out.neighbour.resize(n * stride);
  out.shell.assign(n * stride, 0);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
        for (int s = 0; s < ns; ++s) {
          const std::int64_t me = id[gid(i, j, k, s)];
          if (me < 0)
            continue;
          int slot = 0;
          neighbours(i, j, k, s, [&](int i2, int j2, int k2, int s2, int shell) {
            const std::size_t at = std::size_t(me) * stride + slot++;
            out.neighbour[at] = std::uint32_t(me);
            if (i2 < 0 || j2 < 0 || k2 < 0 || i2 >= ni || j2 >= nj || k2 >= nk)
              return;
            const std::int64_t other = id[gid(i2, j2, k2, s2)];
            if (other < 0)
              return;
            out.neighbour[at] = std::uint32_t(other);
            out.shell[at] = std::uint8_t(shell + 1);
          });
        }
  return out;
}

// Refuses a lattice grid that cannot be indexed or would not fit in memory, before anything
// is allocated. The grid holds 8 B per grid site (id map) and each kept site about
// 24 B (position) + 5 B per slot (neighbour, shell), plus the model built from it.
void check_grid_size(LatticeKind kind, double r0, const Bounds& b) {
  const int dim = lattice_dim(kind);
  const double h =
      kind == LatticeKind::Hex2D ? std::sqrt(3.0) / 2.0 * r0 : 2.0 * r0 / std::sqrt(3.0);
  const double w = kind == LatticeKind::Hex2D ? r0 : h;
  double grid = kind == LatticeKind::Hex2D ? 1.0 : 2.0;
  double per_axis_max = 0;
  for (int d = 0; d < dim; ++d) {
    const double cells = (b.hi[d] - b.lo[d]) / (d == 0 ? w : h) + 2;
    per_axis_max = std::max(per_axis_max, cells);
    grid *= cells;
  }
  const double bytes = grid * (8.0 + 24.0 + 5.0 * lattice_stride(kind)) * 2.0;
  const double memory = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE));
  if (!(per_axis_max < 1e9 && grid < 4e9 && bytes < memory)) {
    std::ostringstream m;
    m.precision(3);
    m << "the specimen's bounding box (" << b.hi[0] - b.lo[0] << " x " << b.hi[1] - b.lo[1];
    if (dim == 3)
      m << " x " << b.hi[2] - b.lo[2];
    m << " m) at r0 = " << r0 << " m spans " << grid << " lattice sites, about " << bytes / 1e9
      << " GB to build; this machine has " << memory / 1e9
      << " GB (and particle indices are 32-bit): use a larger r0 or a smaller specimen";
    throw ResourceError(m.str());
  }
}

} // namespace

namespace {

// The neighbours of a site in lattice indices, in slot order: the same for the regular and
// the turned lattice (which is enumerated in its own frame, then turned).
// hex2d: +x, -x, then the four diagonal neighbours (row parity decides the column).
constexpr auto hex_neighbours = [](int i, int j, int, int, auto&& emit) {
  const int o = (j & 1) ? 1 : 0; // odd rows are shifted by +r0/2
  emit(i + 1, j, 0, 0, 0);
  emit(i - 1, j, 0, 0, 0);
  emit(i - 1 + o, j + 1, 0, 0, 0);
  emit(i + o, j + 1, 0, 0, 0);
  emit(i - 1 + o, j - 1, 0, 0, 0);
  emit(i + o, j - 1, 0, 0, 0);
};

// bcc3d: corner site s = 0 at (i, j, k), body site s = 1 at (i, j, k) + (1/2, 1/2, 1/2); the 8
// nearest (shell 0) and, with `second`, the 6 next-nearest (shell 1).
auto bcc_neighbours(bool second) {
  return [second](int i, int j, int k, int s, auto&& emit) {
    const int lo = s == 0 ? -1 : 0; // corner: body sites of the 8 cells around it
    for (int dk = 0; dk < 2; ++dk)
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di)
          emit(i + lo + di, j + lo + dj, k + lo + dk, 1 - s, 0);
    if (second) {
      emit(i + 1, j, k, s, 1);
      emit(i - 1, j, k, s, 1);
      emit(i, j + 1, k, s, 1);
      emit(i, j - 1, k, s, 1);
      emit(i, j, k + 1, s, 1);
      emit(i, j, k - 1, s, 1);
    }
  };
}

// The lattice turned by theta about z through the region's lower bound corner c. In the
// lattice frame (u, v) the region's bounding box becomes the box of its four corners turned
// by -theta; integer ranges [lo, lo + n) cover it with one spare cell each side.
LatticeSites generate_rotated(LatticeKind kind, double r0, const Region& region, double theta) {
  const Bounds b = region.bounds();
  const double cs = std::cos(theta), sn = std::sin(theta);
  const double cx = b.lo[0], cy = b.lo[1];
  double ulo = 1e300, uhi = -1e300, vlo = 1e300, vhi = -1e300;
  for (double X : {b.lo[0], b.hi[0]})
    for (double Y : {b.lo[1], b.hi[1]}) {
      const double u = cs * (X - cx) + sn * (Y - cy), v = -sn * (X - cx) + cs * (Y - cy);
      ulo = std::min(ulo, u), uhi = std::max(uhi, u), vlo = std::min(vlo, v),
      vhi = std::max(vhi, v);
    }
  Bounds frame = b; // the lattice-frame box, for the size check
  frame.lo[0] = cx + ulo, frame.hi[0] = cx + uhi, frame.lo[1] = cy + vlo, frame.hi[1] = cy + vhi;
  check_grid_size(kind, r0, frame);
  auto turn = [&](double u, double v, double z) {
    return Vec3{cx + cs * u - sn * v, cy + sn * u + cs * v, z};
  };
  if (kind == LatticeKind::Hex2D) {
    const double h = std::sqrt(3.0) / 2.0 * r0;
    const int i0 = int(std::floor(ulo / r0)) - 2;
    int j0 = int(std::floor(vlo / h)) - 2;
    j0 -= j0 & 1; // even, so that row parity (j & 1) is the same in the shifted index
    const int ni = int(std::ceil(uhi / r0)) + 2 - i0 + 1;
    const int nj = int(std::ceil(vhi / h)) + 2 - j0 + 1;
    auto pos = [&, i0, j0](int i, int j, int, int) {
      return turn((i + i0 + 0.5 * (j & 1)) * r0, (j + j0) * h, 0.0);
    };
    return build(2, 6, ni, nj, 1, 1, r0, region, pos, hex_neighbours); // as unturned
  }
  const double a = 2.0 * r0 / std::sqrt(3.0);
  const int i0 = int(std::floor(ulo / a)) - 1, j0 = int(std::floor(vlo / a)) - 1;
  const int ni = int(std::ceil(uhi / a)) + 1 - i0 + 1;
  const int nj = int(std::ceil(vhi / a)) + 1 - j0 + 1;
  const int nk = int(std::floor((b.hi[2] - b.lo[2]) / a + 1e-9)) + 1;
  const bool second = kind == LatticeKind::Bcc3D;
  auto pos = [&, i0, j0](int i, int j, int k, int s) {
    const double hs = 0.5 * s;
    return turn((i + i0 + hs) * a, (j + j0 + hs) * a, b.lo[2] + (k + hs) * a);
  };
  return build(3, second ? 14 : 8, ni, nj, nk, 2, r0, region, pos, bcc_neighbours(second));
}

} // namespace

LatticeSites generate_lattice(LatticeKind kind, double r0, const Region& region,
                              double rotation_deg) {
  if (!(r0 > 0))
    throw std::invalid_argument("lattice spacing r0 must be positive");
  if (is_random_network(kind))
    throw std::invalid_argument(to_string(kind) +
                                " is a random network: build it with "
                                "generate_random_network (pm/random_network.hpp)");
  if (region.dim() != lattice_dim(kind))
    throw std::invalid_argument("a " + std::to_string(region.dim()) + "-D region cannot cut the " +
                                to_string(kind) + " lattice");
  if (!std::isfinite(rotation_deg))
    throw std::invalid_argument("the lattice rotation must be finite");
  if (rotation_deg != 0.0)
    return generate_rotated(kind, r0, region, rotation_deg * (std::acos(-1.0) / 180.0));
  const Bounds b = region.bounds();
  check_grid_size(kind, r0, b);
  if (kind == LatticeKind::Hex2D) {
    const double h = std::sqrt(3.0) / 2.0 * r0; // row spacing
    const int ni = int(std::floor((b.hi[0] - b.lo[0]) / r0 + 1e-9)) + 2;
    const int nj = int(std::floor((b.hi[1] - b.lo[1]) / h + 1e-9)) + 1;
    auto pos = [&](int i, int j, int, int) {
      return Vec3{b.lo[0] + (i + 0.5 * (j & 1)) * r0, b.lo[1] + j * h, 0.0};
    };
    return build(2, 6, ni, nj, 1, 1, r0, region, pos, hex_neighbours);
  }
  const double a =
      2.0 * r0 / std::sqrt(3.0); // cubic cell edge; nearest distance sqrt(3) a / 2 = r0
  const int ni = int(std::floor((b.hi[0] - b.lo[0]) / a + 1e-9)) + 1;
  const int nj = int(std::floor((b.hi[1] - b.lo[1]) / a + 1e-9)) + 1;
  const int nk = int(std::floor((b.hi[2] - b.lo[2]) / a + 1e-9)) + 1;
  const bool second = kind == LatticeKind::Bcc3D;
  auto pos = [&](int i, int j, int k, int s) {
    const double h = 0.5 * s;
    return Vec3{b.lo[0] + (i + h) * a, b.lo[1] + (j + h) * a, b.lo[2] + (k + h) * a};
  };
  return build(3, second ? 14 : 8, ni, nj, nk, 2, r0, region, pos, bcc_neighbours(second));
}

} // namespace pm
