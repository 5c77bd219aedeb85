// Fragments of a (partly) broken specimen: the pieces its intact bonds still hold together,
// with their masses, sizes and the size distribution comminution work reports (P50, P80,
// t10, Rosin-Rammler and Gates-Gaudin-Schuhmann fits). Works on any state: a Simulation's
// or a frame read back from a run file.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "vec.hpp"

namespace pm {

enum class FragmentRule {
  // Plain connectivity: particles joined by any chain of intact bonds are one fragment.
  Connected,
  // A piece hanging on by a single bond (a bridge of the bond graph: removing it
  // disconnects the graph) is its own fragment: fragments are the 2-edge-connected
  // components. A single-bond hinge or a one-particle-wide chain does not hold two pieces
  // together; a chain's particles end as one-particle debris.
  TwoEdgeConnected,
};

struct FragmentOptions {
  FragmentRule rule = FragmentRule::TwoEdgeConnected;
  std::size_t debris_below = 2; // fragments of fewer particles count as debris
};

// Input: n particles in `dim` dimensions, each of `site_measure` area (2-D, times the plate
// thickness for a volume) or volume (3-D), their mass, position, velocity; the intact bonds.
struct FragmentInput {
  int dim = 2;
  double site_measure = 0;               // [m^2] (2-D) or [m^3] (3-D) per particle
  std::array<const double*, 3> x{}, v{}; // [m], [m/s]; components < dim
  std::vector<double> mass;              // [kg] per particle
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bonds; // intact bonds (i, j)
};

struct Fragment {
  std::size_t particles = 0;
  double mass = 0;        // [kg]
  Vec3 centre{0, 0, 0};   // centre of mass [m]
  Vec3 velocity{0, 0, 0}; // of the centre of mass [m/s]
  // Equivalent size [m]: the diameter of the disc (2-D) or sphere (3-D) of the fragment's
  // area or volume, n * site_measure. This is the sieve-like size used for the
  // distribution (a compact piece passes a square mesh of about this opening).
  double size = 0;
  bool debris = false;
};

struct PowerFit {
  double scale = 0, exponent = 0, r2 = 0; // see the fits below
  std::size_t points = 0; // passing points with 0 < P < 1 used; 0: fewer than 3, no fit
};

struct FragmentAnalysis {
  std::vector<Fragment> fragments;        // by mass, largest first
  std::vector<std::uint32_t> fragment_of; // per particle: index into fragments
  double total_mass = 0;                  // [kg]
  double original_size = 0;               // equivalent size of all particles together [m]
  std::size_t count = 0;                  // fragments that are not debris
  std::size_t debris_count = 0;
  double debris_mass_fraction = 0;
  double largest_mass_fraction = 0;
  // Cumulative mass fraction passing against size: (size [m], fraction of mass in
  // fragments of at most that size), ascending in size, one point per distinct size.
  std::vector<std::pair<double, double>> passing;
  // Sizes passed by 50 % and 80 % of the mass [m]: the smallest fragment size at which the
  // cumulative passing fraction reaches it (no interpolation between pieces).
  double p50 = 0, p80 = 0;
  double t10 = 0; // percent of the mass passing original_size / 10 [%]
  // Rosin-Rammler: P(d) = 1 - exp(-(d / scale)^exponent) (scale = d63.2).
  PowerFit rosin_rammler;
  // Gates-Gaudin-Schuhmann: P(d) = (d / scale)^exponent (scale = the size all mass passes).
  PowerFit gates_gaudin_schuhmann;
};

FragmentAnalysis analyse_fragments(const FragmentInput& in, const FragmentOptions& options = {});

// The bonds of a graph that are bridges (their removal disconnects their component), as a
// flag per bond; iterative Tarjan, O(n + b).
std::vector<std::uint8_t>
bridge_bonds(std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& bonds);

} // namespace pm
