// Checkpoint files: everything a run needs to continue bitwise as if never stopped (the
// simulation snapshot, the output cursor, the resolved case the model is rebuilt from).
// HDF5, format "pmfrag-checkpoint" version 1 (doc/output.md). Written to a temporary name
// and renamed, so a crash while writing leaves the previous checkpoint intact.
#pragma once

#include <cstdint>
#include <string>

#include "pm/simulation.hpp"

namespace pm {

inline constexpr const char* kCheckpointFormat = "pmfrag-checkpoint";
inline constexpr int kCheckpointVersion = 1;

struct CheckpointData {
  std::string case_toml;             // the resolved case (with [resolved]) the run was made from
  std::string case_path;             // where that case was read from
  std::string build_info;            // of the binary that wrote the checkpoint
  std::string run_file;              // the run file that was being written
  std::uint64_t next_frame = 0;      // index of the next due frame in the plan's schedule
  std::uint64_t next_series_row = 0; // index of the next due series row
  SimulationSnapshot simulation;
};

// Throws OutputError naming the file if it cannot be written.
void write_checkpoint(const std::string& path, const CheckpointData& data);
// Throws OutputError for a file that is not a pmfrag checkpoint, has another format version
// or is malformed (every size checked before use).
CheckpointData read_checkpoint(const std::string& path);

} // namespace pm
