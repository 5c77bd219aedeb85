// Reads a run file written by RunWriter back into plain structs, validating every shape and
// index against the file's own lattice; malformed content throws pm::OutputError (a
// std::runtime_error) naming the file and the dataset (the reader must survive hostile files).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pm/bond_classes.hpp"
#include "pm/boundary.hpp"
#include "pm/fracture.hpp"

namespace pm {

struct RunMetaStrings {
  std::string case_toml, case_path, build_info, pmfrag_version, created; // created: ISO 8601 UTC
};

struct BondRecord {
  std::uint32_t i = 0, j = 0; // i < j
  std::uint8_t bond_class = 0;
  bool operator==(const BondRecord&) const = default;
};

struct LatticeRecord {
  int dim = 2;
  std::size_t particle_count = 0;
  double r0 = 0, thickness = 0, dt = 0; // [m], [m], [s]
  double time = 0;                      // time of the state the lattice was taken at [s]
  std::uint64_t step = 0;
  std::array<std::vector<double>, 3> positions; // [m]; components >= dim are empty
  std::vector<std::uint8_t> phase, motion_class, initial_bond_count;
  std::vector<std::string> phase_names;
  std::vector<double> motion_class_mass; // [kg]
  std::vector<std::uint8_t> motion_class_constrained_mask, motion_class_phase;
  std::vector<double> mass_scale; // per particle (/lattice/mass_scale); empty: class masses
  // The mass of particle i [kg] (Model's particle_mass, from the file).
  double particle_mass(std::size_t i) const {
    const double m = motion_class_mass[motion_class[i]];
    return mass_scale.empty() ? m : m * mass_scale[i];
  }
  std::vector<BondRecord> bonds;       // intact bonds at creation, i < j
  std::vector<BondClass> bond_classes; // index = class id; 0 is "none"
  std::vector<Group> groups;           // in model order
};

struct FrameInfo {
  std::string name; // link name under /frames
  double time = 0;  // [s]
  std::uint64_t step = 0;
};

struct FrameRecord {
  double time = 0;
  std::uint64_t step = 0;
  std::array<std::vector<double>, 3> positions, velocities, forces; // SoA, as in Particles
  std::vector<double> damage;                                       // [-]
  // Bonds intact at this frame as (i, j), i < j, in /lattice/bonds order (format version 2;
  // empty for a version 1 file, which does not store them).
  std::vector<std::array<std::uint32_t, 2>> intact_bonds;
  // Fragment rank of each particle (format version 3; empty for older files).
  std::vector<std::uint32_t> fragment;
};

struct SeriesRecord {
  std::vector<std::string> columns;
  std::size_t rows = 0;
  std::vector<double> values; // row-major, rows x columns.size()
  double at(std::size_t row, std::size_t column) const {
    return values[row * columns.size() + column];
  }
};

class RunReader {
public:
  // Opens read-only; checks the format tag and version (1 or 2) and lists the frames.
  explicit RunReader(const std::string& path);
  ~RunReader();
  RunReader(const RunReader&) = delete;
  RunReader& operator=(const RunReader&) = delete;

  const std::string& path() const { return path_; }
  std::size_t particle_count() const { return particle_count_; }
  int dim() const { return dim_; }
  int format_version() const { return format_version_; }

  RunMetaStrings meta() const;
  LatticeRecord lattice() const;
  // Frames in index order (what the last flush before a crash, or close, left). A newest
  // frame whose datasets do not all open (a kill inside a flush) is left out.
  const std::vector<FrameInfo>& frames() const { return frames_; }
  bool dropped_incomplete_frame() const { return dropped_incomplete_frame_; }
  FrameRecord frame(std::size_t k) const; // k indexes frames(); std::out_of_range past the end
  std::vector<BreakEvent> break_events() const;
  SeriesRecord series() const;

  // For tooling and tests: does `dataset_path` name a dataset, and its shape.
  bool has_dataset(const std::string& dataset_path) const;
  std::vector<std::size_t> dataset_shape(const std::string& dataset_path) const;

private:
  struct Hdf5State;
  std::string path_;
  std::unique_ptr<Hdf5State> h5_;
  std::size_t particle_count_ = 0;
  int dim_ = 2;
  int format_version_ = 0;
  std::vector<FrameInfo> frames_;
  bool dropped_incomplete_frame_ = false;

  void list_frames();
};

// Reads everything a run file holds (strings, lattice, every frame, break events, series), so
// every checksum is verified; throws pm::OutputError naming the damaged dataset. For readers
// outside C++ (the report's h5py) that would otherwise meet the damage in the middle.
void verify_run_file(const std::string& path);

// The /meta format tag of an HDF5 file ("pmfrag-run", "pmfrag-checkpoint", ...), or "" for an
// HDF5 file without one; throws pm::OutputError when the file cannot be opened at all.
std::string hdf5_format_tag(const std::string& path);

} // namespace pm
