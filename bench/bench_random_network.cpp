// Time to build a random network's geometry (pm/random_network.hpp), whole and by stage:
// Poisson-disc sites, Hilbert order, Delaunay edges, clipped Voronoi cells; 2-D at 1e5 and
// 1e6 sites (square plate with a central hole), 3-D at 1e5 (cube, and a sphere: every
// surface cell sub-sampled).
//
// Usage: bench_random_network [--cases hex1e5,hex1e6,box1e5,sphere1e5] [--threads N]
// Prints one "RESULT key=value ..." line per case (doc/model.md, "Random networks: geometry").
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "pm/random_network.hpp"
#include "pm/random_network_detail.hpp"
#include "pm/shapes.hpp"

namespace {

constexpr double r0 = 0.002; // [m]

struct Case {
  std::string name;
  int dim;
  pm::RegionPtr region;
};

Case make_case(const std::string& name) {
  const double pi = std::numbers::pi;
  auto plate = [&](double n) { // square with a hole of radius L/6 holding n sites
    const double a = std::sqrt(n * std::sqrt(3.0) / 2 / (1 - pi / 36)) * r0;
    return pm::make_difference(pm::make_rectangle({0, 0}, {a, a}),
                               pm::make_disc({a / 2, a / 2}, a / 6));
  };
  const double bcc = 4.0 / (3 * std::sqrt(3.0));
  if (name == "hex1e5")
    return {name, 2, plate(1e5)};
  if (name == "hex1e6")
    return {name, 2, plate(1e6)};
  if (name == "box1e5") {
    const double a = std::cbrt(1e5 * bcc) * r0;
    return {name, 3, pm::make_box(3, {0, 0, 0}, {a, a, a})};
  }
  if (name == "sphere1e5") {
    const double R = std::cbrt(1e5 * bcc * 3 / (4 * pi)) * r0;
    return {name, 3, pm::make_sphere({0, 0, 0}, R)};
  }
  std::fprintf(stderr, "bench_random_network: unknown case '%s'\n", name.c_str());
  std::exit(1);
}

} // namespace

int main(int argc, char** argv) {
  std::string cases = "hex1e5,hex1e6,box1e5,sphere1e5";
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--cases" && a + 1 < argc) {
      cases = argv[++a];
    } else if (arg == "--threads" && a + 1 < argc) {
      omp_set_num_threads(std::atoi(argv[++a]));
    } else {
      std::fprintf(stderr, "usage: bench_random_network [--cases a,b] [--threads N]\n");
      return 1;
    }
  }
  std::printf("load before: %s\n", bench::loadavg().c_str());
  std::stringstream list(cases);
  std::string name;
  while (std::getline(list, name, ',')) {
    const Case c = make_case(name);
    pm::RandomNetworkSpec spec;
    spec.dim = c.dim;
    spec.r0 = r0;
    spec.seed = 1;
    double t = bench::now();
    const pm::RandomNetwork net = pm::generate_random_network(spec, *c.region);
    const double total = bench::now() - t;

    // The stages again, one by one, on the same input.
    const pm::Bounds box = c.region->bounds();
    t = bench::now();
    const auto placed = pm::detail::poisson_disc_sites(spec, *c.region, net.size());
    const double t_sites = bench::now() - t;
    t = bench::now();
    const auto order = pm::detail::hilbert_order(placed, c.dim, box.lo, r0);
    const double t_order = bench::now() - t;
    t = bench::now();
    const auto edges = c.dim == 2 ? pm::detail::delaunay_edges_2d(net.position)
                                  : pm::detail::delaunay_edges_3d(net.position);
    const double t_delaunay = bench::now() - t;
    t = bench::now();
    const auto cells =
        c.dim == 2 ? pm::detail::voronoi_cells_2d(net.position, edges, *pm::outline(*c.region), box)
                   : pm::detail::voronoi_cells_3d(net.position, *c.region, r0);
    const double t_cells = bench::now() - t;
    std::size_t cut = 0;
    for (auto f : cells.clipped)
      cut += f;
    std::printf("RESULT case=%s sites=%zu bonds=%zu clipped=%zu threads=%d total_s=%.3f "
                "sites_s=%.3f order_s=%.3f delaunay_s=%.3f cells_s=%.3f max_degree=%d\n",
                name.c_str(), net.size(), net.bond_i.size(), cut, omp_get_max_threads(), total,
                t_sites, t_order, t_delaunay, t_cells, net.max_degree());
    std::fflush(stdout);
  }
  std::printf("load after: %s\n", bench::loadavg().c_str());
  return 0;
}
