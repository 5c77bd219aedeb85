// Writes one run to one HDF5 file (lattice, frames, break events, time series) plus an XDMF
// sidecar for ParaView and a CSV copy of the time series. Layout: doc/output.md.
#pragma once

#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "pm/fracture.hpp"
#include "pm/simulation.hpp"
#include "xdmf.hpp"

namespace pm {

struct RunMetadata {
  std::string case_toml;                   // the fully resolved case as TOML text
  std::string case_path;                   // where the case was read from
  std::string build_info;                  // compiler, flags, git revision, ...
  std::vector<std::string> series_columns; // names of the time-series columns (t, kinetic, ...)
  bool overwrite = false;                  // replace an existing run file (and its sidecars)
};

// Kill safety: everything written before a completed flush() survives a SIGKILL of the
// process at any later point (the file opens and holds it; XDMF lists exactly those frames).
// Between flushes HDF5 metadata stays in memory, so unflushed work is lost, never half-visible.
// Every failure throws pm::OutputError (a std::runtime_error) naming the file and what failed.
class RunWriter {
public:
  // Creates `path` (refuses to replace an existing file or sidecar unless meta.overwrite),
  // writes /meta and /lattice from the simulation's current state, and flushes.
  RunWriter(const std::string& path, const Simulation& sim, const RunMetadata& meta);
  ~RunWriter(); // closes; errors are reported on stderr (call close() to get them thrown)
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  // /frames/NNNNNN: positions, velocities, forces (n x dim), damage (n), time and step, and
  // intact_bonds (k x 2): a new dataset when bonds broke since the previous frame, otherwise
  // a hard link to the previous frame's (no bytes).
  void write_frame(const Simulation& sim);
  // Appends to the extendible datasets under /breaks.
  void append_break_events(const std::vector<BreakEvent>& events);
  // Appends one row to /series/values and to the CSV sidecar (flushed at once);
  // row.size() must equal the number of series columns (std::invalid_argument otherwise).
  void append_series(const std::vector<double>& row);
  // Makes everything written so far durable against a process kill; rewrites the XDMF.
  void flush();
  // Flushes and closes the file; later calls throw std::logic_error.
  void close();

  const std::string& path() const { return path_; }
  std::size_t frame_count() const { return xdmf_frames_.size(); }

private:
  struct Hdf5State; // HDF5 handles (kept out of this header)
  struct CloseFile {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };

  std::string path_, xdmf_path_, csv_path_;
  std::size_t particle_count_ = 0;
  int dim_ = 2;
  std::size_t series_columns_ = 0;
  std::vector<XdmfFrame> xdmf_frames_;      // time and intact-bond count of every written frame
  std::vector<double> scratch_;             // interleaving buffer, reused between frames
  std::vector<std::uint32_t> bond_scratch_; // intact-bond list buffer, reused between frames
  std::uint64_t last_bonds_checksum_ = 0;   // of the last frame's intact-bond list
  std::unique_ptr<Hdf5State> h5_;
  std::unique_ptr<std::FILE, CloseFile> csv_;
  // run_layout::lock_path, flock()ed from construction to close(); unlinked and closed by
  // release() (also when the constructor throws).
  struct RunLock {
    int fd = -1;
    std::string path;
    RunLock() = default;
    RunLock(const RunLock&) = delete;
    RunLock& operator=(const RunLock&) = delete;
    ~RunLock() { release(); }
    void release() noexcept;
  } lock_;
  // Set when a write or flush failed (a full disk): nothing more is written, and close()
  // abandons the HDF5 file instead of closing it (a close would flush metadata that points
  // at data the disk did not take), so the file stays as of the last complete flush.
  bool failed_ = false;
  struct FailOnThrow; // marks failed_ when an exception leaves a write

  void require_open(const char* operation) const;
  void write_meta(const RunMetadata& meta);
  void write_lattice(const Simulation& sim);
  void write_fragment_ids(std::int64_t frame_group, const Simulation& sim);
  void create_extendible_sets();
  void write_xdmf() const;
  std::uint64_t unallocated_bytes() const; // chunks the next flush allocates [B]
};

} // namespace pm
