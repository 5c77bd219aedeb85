// Names shared by the run writer, reader and XDMF sidecar: the one place the file layout's
// paths are spelled (documented in doc/output.md).
#pragma once

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>

namespace pm::run_layout {

inline constexpr const char* format_name = "pmfrag-run";
// Version 2 added /lattice/vertex_cells and /frames/NNNNNN/intact_bonds (the cells of the
// XDMF sidecar); version 3 added /frames/NNNNNN/fragment. The reader also accepts versions 1
// and 2, which lack them.
inline constexpr int format_version = 3;
inline constexpr int oldest_readable_format_version = 1;

inline constexpr const char* meta = "/meta";
inline constexpr const char* lattice = "/lattice";
inline constexpr const char* lattice_groups = "/lattice/groups";
inline constexpr const char* bond_classes = "/lattice/bond_classes";
inline constexpr const char* frames = "/frames";
inline constexpr const char* breaks = "/breaks";
inline constexpr const char* series = "/series";
inline constexpr const char* series_values = "/series/values";
inline constexpr const char* series_columns = "/series/columns";
// Dataset names inside /lattice and inside each frame group.
inline constexpr const char* vertex_cells = "vertex_cells"; // /lattice: (n) u32 0..n-1
inline constexpr const char* intact_bonds = "intact_bonds"; // per frame: (k, 2) u32 (i, j)
// Per frame: (n) u32, the rank by mass (0: the largest) of each particle's fragment, as
// `pmfrag fragments` finds them (two-edge rule, pm/fragments.hpp).
inline constexpr const char* fragment = "fragment";

// Frame k lives in /frames/NNNNNN (six digits, zero padded; wider past 999999).
inline std::string frame_name(std::size_t k) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%06zu", k);
  return buffer;
}
inline std::string frame_path(std::size_t k) {
  return std::string(frames) + "/" + frame_name(k);
}

// Sidecars next to `<stem>.h5`: `<stem>.xmf` and `<stem>_series.csv`.
inline std::string path_stem(const std::string& h5_path) {
  return std::filesystem::path(h5_path).replace_extension().string();
}
inline std::string xdmf_path(const std::string& h5_path) {
  return path_stem(h5_path) + ".xmf";
}
// /meta attribute (uint8 1) written when the writer closed the run normally.
inline constexpr const char* complete_attribute = "complete";
// Held (flock) by the writer while the run writes: a second run into the same output is refused.
inline std::string lock_path(const std::string& h5_path) {
  return h5_path + ".lock";
}
inline std::string csv_path(const std::string& h5_path) {
  return path_stem(h5_path) + "_series.csv";
}

} // namespace pm::run_layout
