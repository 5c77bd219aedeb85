// The XDMF sidecar of a run: a temporal collection of Polyvertex grids whose arrays point
// into the run's HDF5 file, so ParaView can open a run without a plugin.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace pm {

// The XDMF 3 document for `frame_times.size()` frames of `particle_count` particles in
// `dim` dimensions stored in `h5_file_name` (a name relative to the .xmf file).
std::string xdmf_document(const std::string& h5_file_name, std::size_t particle_count, int dim,
                          const std::vector<double>& frame_times);

// Writes `text` to `path` via a temporary file and rename(), so a reader (or a crash) never
// sees a half-written file. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& text);

} // namespace pm
