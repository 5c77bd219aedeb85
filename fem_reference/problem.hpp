// The FEM problem as plain data: dimension, mesh description, materials per material id,
// boundary groups (region selectors), boundary conditions and loads. No deal.II here, so
// callers (tests, the case adapter, the CLI) compile without its headers.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace fem {

using Point = std::array<double, 3>;  // [m]; z ignored in 2-D
using Vector = std::array<double, 3>; // components x, y, z; z ignored in 2-D
// Symmetric stress or strain in Voigt order xx, yy, zz, yz, xz, xy [Pa].
using Voigt = std::array<double, 6>;

enum class PlaneModel { PlaneStress, PlaneStrain };

// Linear-elastic constants of one material id. Cubic axes are the coordinate axes.
struct Material {
  enum class Kind { Isotropic, Cubic };
  Kind kind = Kind::Isotropic;
  double E = 0, nu = 0;             // isotropic: Young's modulus [Pa], Poisson's ratio [-]
  double C11 = 0, C12 = 0, C44 = 0; // cubic [Pa]
  double density = 0;               // [kg/m^3] (dynamics only)
  static Material isotropic(double E, double nu, double density = 0);
  static Material cubic(double C11, double C12, double C44, double density = 0);
};

// One polygon of a 2-D outline: an outer ring and holes, vertices without the closing repeat.
struct Polygon {
  std::vector<std::array<double, 2>> outer;
  std::vector<std::vector<std::array<double, 2>>> holes;
};

// Where the mesh comes from. Sizes [m]; `cells` are subdivisions per axis.
struct MeshSpec {
  enum class Kind {
    Box,           // lo, hi, cells (2-D rectangle or 3-D box)
    PlateWithHole, // square [-half_width, half_width]^2 around centre with a hole of `radius`
    QuarterRing,   // quarter annulus radius..outer_radius in the first quadrant about centre
    Polygons,      // 2-D: polygons (+ interfaces from `inclusions`), meshed with gmsh to size h
    MshFile,       // a gmsh .msh file (material id = physical tag)
  };
  Kind kind = Kind::Box;
  Point lo{0, 0, 0}, hi{1, 1, 1};
  std::array<unsigned, 3> cells{1, 1, 1};
  Point centre{0, 0, 0};
  double radius = 0, outer_radius = 0, half_width = 0;
  std::vector<Polygon> polygons;
  std::vector<std::vector<Polygon>> inclusions; // outlines whose edges the mesh must follow
  double h = 0;                                 // target element size for gmsh [m]
  // Polygons: gmsh meshes at most about this many quadrilaterals (area / h^2); a finer h is
  // reached by meshing at 2^k h and k extra global refinements, boundary and interface
  // vertices projected onto the outline (gmsh's quad recombination is far slower than
  // deal.II's refinement). 0: no limit.
  std::size_t max_mesher_cells = 20000;
  std::string path;    // MshFile
  unsigned refine = 0; // global refinements after generation
};

// Boundary and load data are functions of position [m] and time [s].
using VectorField = std::function<Vector(const Point& x, double t)>;
// Traction [Pa] at x on a face with outward unit normal n.
using TractionField = std::function<Vector(const Point& x, const Vector& n, double t)>;
using TimeSeries = std::function<Vector(double t)>;
// True if x lies in the group's region or within tol [m] of it.
using Selector = std::function<bool(const Point& x, double tol)>;

// A named part of the body the conditions act on.
struct Group {
  enum class Select {
    Faces, // every face (boundary or interior: a layer) whose centre the selector contains
    Nodes, // every node (DoF support point) the selector contains (pins, corners)
  };
  std::string name;
  Selector contains;
  Select select = Select::Faces;
};

// Prescribed displacement u(x, t) [m] of the masked components of a group's nodes. A
// prescribed velocity enters as its time integral (the dynamic step then moves the node by
// u(t + dt) - u(t), i.e. with the mean velocity over the step).
struct Dirichlet {
  std::string group;
  std::array<bool, 3> components{true, true, true};
  VectorField displacement;
};

// A load on a group's boundary faces: a traction field, or a total force [N] spread
// uniformly over the group's boundary area (2-D: length x thickness). On a Nodes group only
// a total force is allowed; it is shared equally by the group's nodes (a point load).
struct Load {
  enum class Kind { Traction, TotalForce };
  std::string group;
  Kind kind = Kind::Traction;
  TractionField traction;
  TimeSeries force;
};

// Velocity at t = 0 [m/s] of the masked components of a group's nodes (the field is
// evaluated at t = 0); the nodes move freely afterwards.
struct InitialVelocity {
  std::string group;
  std::array<bool, 3> components{true, true, true};
  VectorField value;
};

struct Problem {
  int dim = 2;
  PlaneModel plane = PlaneModel::PlaneStress;
  double thickness = 1; // 2-D [m]: forces and reactions are per this thickness
  MeshSpec mesh;
  std::vector<Material> materials; // indexed by material id
  // Material id of the cell whose centre is x (optional; else the mesh's ids). A negative id
  // removes the cell (a void).
  std::function<int(const Point& x)> material_of;
  std::vector<Group> groups;
  std::vector<Dirichlet> dirichlet;
  std::vector<Load> loads;
  std::vector<InitialVelocity> initial_velocities;
};

struct Discretisation {
  unsigned degree = 1; // Q1 or Q2
  unsigned refine = 0; // extra global refinements on top of mesh.refine
  // Faces and nodes are selected within tol = selection_tolerance x the smallest cell
  // diameter of the mesh (curved boundaries put face centres slightly off the shape).
  double selection_tolerance = 0.05;
};

} // namespace fem
