// The XDMF sidecar of a run: a temporal collection with, per frame, a spatial collection of
// two grids whose arrays point into the run's HDF5 file, so ParaView can open a run without a
// plugin: "particles" (one vertex cell per particle) and "bonds" (one line cell per intact
// bond). Layout and rationale: doc/output.md.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace pm {

// What the sidecar needs to know of one written frame.
struct XdmfFrame {
  double time = 0;              // [s]
  std::size_t intact_bonds = 0; // rows of /frames/NNNNNN/intact_bonds (0: no bonds grid)
};

// The XDMF 3 document for `frames.size()` frames of `particle_count` particles in `dim`
// dimensions stored in `h5_file_name` (a name relative to the .xmf file).
std::string xdmf_document(const std::string& h5_file_name, std::size_t particle_count, int dim,
                          const std::vector<XdmfFrame>& frames);

// Writes `text` to `path` via a temporary file and rename(), so a reader (or a crash) never
// sees a half-written file. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& text);

} // namespace pm
