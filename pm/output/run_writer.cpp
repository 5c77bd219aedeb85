// RunWriter: one HDF5 file per run, written with kill-safe flushes (see run_writer.hpp).
#include "run_writer.hpp"

#include "pm/errors.hpp"
#include "pm/fragments.hpp"

#include "pm/build_info.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <exception>
#include <fcntl.h>
#include <filesystem>
#include <stdexcept>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hdf5_support.hpp"
#include "run_layout.hpp"
#include "xdmf.hpp"

namespace pm {

namespace {

// Columns of /breaks, one extendible dataset each (midpoint is k x 3).
enum BreakColumn {
  kTime,
  kStep,
  kI,
  kJ,
  kSlot,
  kClass,
  kMidpoint,
  kStretch,
  kEnergy,
  kBreakColumns
};
constexpr std::array<const char*, kBreakColumns> break_column_names = {
    "time", "step", "i", "j", "slot", "class", "midpoint", "stretch", "energy"};

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm parts{};
  gmtime_r(&now, &parts);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &parts);
  return buffer;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos)
    return s;
  std::string quoted = "\"";
  for (char c : s) {
    if (c == '"')
      quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

bool exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

// One writer per output: an exclusive flock on `<run>.h5.lock`, which also records who holds
// it. The lock goes with the process (a killed run leaves the file, never a stale lock). After
// locking, the name must still be the locked file: a writer that finishes unlinks it, and a
// lock on an unlinked file would admit a second writer.
int take_run_lock(const std::string& run_path, const std::string& case_path) {
  const std::string lock = run_layout::lock_path(run_path);
  for (int attempt = 0; attempt < 20; ++attempt) {
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0)
      throw OutputError(lock + ": cannot create the run's lock file (" + std::strerror(errno) +
                        ")");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char holder[512] = {};
      const ssize_t got = ::pread(fd, holder, sizeof holder - 1, 0);
      ::close(fd);
      std::string who = got > 0 ? std::string(holder, std::size_t(got)) : "";
      while (!who.empty() && (who.back() == '\n' || who.back() == '\0'))
        who.pop_back();
      if (err == EWOULDBLOCK)
        throw OutputError(run_path + ": another run is writing this output (" +
                          (who.empty() ? std::string("lock ") + lock : who) +
                          "); wait for it to end, or give another --out or run.name");
      throw OutputError(lock + ": cannot lock the run's lock file (" + std::strerror(err) + ")");
    }
    struct stat held {
    }, named{};
    if (::fstat(fd, &held) == 0 && ::lstat(lock.c_str(), &named) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
      const std::string who = "pmfrag pid " + std::to_string(::getpid()) + ", started " +
                              utc_now_iso8601() + ", case " + case_path + "\n";
      if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, who.data(), who.size(), 0) < 0) {
        ::close(fd);
        throw OutputError(lock + ": cannot write the run's lock file (" + std::strerror(errno) +
                          ")");
      }
      return fd;
    }
    ::close(fd); // the holder removed it as we opened it: take the new one
  }
  throw OutputError(lock + ": cannot take the run's lock (it keeps being replaced)");
}

// --overwrite replaces the run's files themselves: a symlink at one of their names is
// removed, never followed (the file it points to, perhaps outside --out, stays untouched).
void remove_symlink(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode) && ::unlink(path.c_str()) != 0)
    throw OutputError(path + ": cannot remove the symlink in the way of the run file (" +
                      std::strerror(errno) + ")");
}

} // namespace

struct RunWriter::Hdf5State {
  h5::Handle file, frames, series_values, frame_dcpl;
  std::array<h5::Handle, kBreakColumns> breaks;
};

RunWriter::RunWriter(const std::string& path, const Simulation& sim, const RunMetadata& meta)
    : path_(path), xdmf_path_(run_layout::xdmf_path(path)), csv_path_(run_layout::csv_path(path)) {
  h5::QuietErrors quiet;
  const Particles& p = sim.state().particles;
  particle_count_ = p.size();
  dim_ = p.dim;
  series_columns_ = meta.series_columns.size();
  if (dim_ != 2 && dim_ != 3)
    throw std::invalid_argument(path + ": particles must be 2-D or 3-D");
  lock_.fd = take_run_lock(path_, meta.case_path);
  lock_.path = run_layout::lock_path(path_);
  for (const std::string& existing : {path_, xdmf_path_, csv_path_}) {
    if (meta.overwrite)
      remove_symlink(existing);
    else if (exists(existing))
      throw OutputError(existing + ": refusing to overwrite an existing run file (set "
                                   "RunMetadata::overwrite to replace it)");
  }

  // Kill safety rests on two file settings: (1) no free-space reuse, so space the last
  // flushed metadata points to is never overwritten by later raw data; (2) no metadata
  // cache evictions, so no metadata reaches the disk between flushes. The second keeps the
  // metadata of the run in memory (a few kB per frame). Superblock v2 (not v3) also means
  // a crashed file carries no "open for writing" flag that would block reopening it.
  h5::Handle fcpl(h5::check_id(H5Pcreate(H5P_FILE_CREATE), path_, "cannot create a property list"),
                  H5Pclose);
  h5::check(H5Pset_file_space_strategy(fcpl.get(), H5F_FSPACE_STRATEGY_NONE, 0, 1), path_,
            "cannot set the file space strategy");
  h5::Handle fapl(h5::check_id(H5Pcreate(H5P_FILE_ACCESS), path_, "cannot create a property list"),
                  H5Pclose);
  // The 1.8 format (as checkpoints): object headers v2, whose checksums cover the attributes,
  // the dataspaces and the filter pipelines; raw data carries Fletcher32 (hdf5_support.hpp).
  // (The 1.10 bound only admits the file-space settings above; the superblock stays v2.)
  h5::check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V110), path_,
            "cannot set the run file's format bounds");
  // Page-aligned chunks of the extendible datasets: see h5::create_extendible.
  h5::check(H5Pset_alignment(fapl.get(), h5::kAlignFrom, h5::kPageBytes), path_,
            "cannot set the run file's alignment");
  H5AC_cache_config_t cache{};
  cache.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  h5::check(H5Pget_mdc_config(fapl.get(), &cache), path_, "cannot read the metadata cache config");
  cache.evictions_enabled = false;
  cache.incr_mode = H5C_incr__off;
  cache.flash_incr_mode = H5C_flash_incr__off;
  cache.decr_mode = H5C_decr__off;
  h5::check(H5Pset_mdc_config(fapl.get(), &cache), path_, "cannot set the metadata cache config");

  h5_ = std::make_unique<Hdf5State>();
  try {
    // Inside the try: a create that fails half-way (a full disk) leaves no stub behind.
    h5_->file = h5::Handle(
        h5::check_id(H5Fcreate(path_.c_str(), meta.overwrite ? H5F_ACC_TRUNC : H5F_ACC_EXCL,
                               fcpl.get(), fapl.get()),
                     path_, "cannot create the run file"),
        H5Fclose);
    write_meta(meta);
    write_lattice(sim);
    h5_->frames = h5::create_group(h5_->file.get(), run_layout::frames, path_);
    h5_->frame_dcpl = h5::Handle(
        h5::check_id(H5Pcreate(H5P_DATASET_CREATE), path_, "cannot create a property list"),
        H5Pclose);
    h5::check(H5Pset_fill_time(h5_->frame_dcpl.get(), H5D_FILL_TIME_NEVER), path_,
              "cannot set the fill time");
    create_extendible_sets();
    h5::Handle series = h5::create_group(h5_->file.get(), run_layout::series, path_);
    h5::write_strings(h5_->file.get(), run_layout::series_columns, meta.series_columns, path_);
    if (series_columns_ > 0)
      h5_->series_values = h5::create_extendible(h5_->file.get(), run_layout::series_values,
                                                 H5T_IEEE_F64LE, series_columns_, path_);

    csv_.reset(std::fopen(csv_path_.c_str(), meta.overwrite ? "w" : "wx"));
    if (!csv_)
      throw OutputError(csv_path_ + ": cannot create the series CSV (" + std::strerror(errno) +
                        ")");
    std::string header;
    for (std::size_t c = 0; c < meta.series_columns.size(); ++c) {
      if (c > 0)
        header += ',';
      header += csv_field(meta.series_columns[c]);
    }
    header += "\n";
    if (std::fputs(header.c_str(), csv_.get()) < 0)
      throw OutputError(csv_path_ + ": cannot write the series CSV header");
    flush();
  } catch (...) {
    // Leave nothing half-made behind: these files were created (or truncated) by us.
    const bool csv_created = csv_ != nullptr;
    csv_.reset();
    h5_.reset();
    auto remove_regular_file = [](const std::string& file) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(file, ec))
        std::filesystem::remove(file, ec);
    };
    remove_regular_file(path_);
    if (csv_created)
      remove_regular_file(csv_path_);
    if (meta.overwrite)
      remove_regular_file(xdmf_path_); // it described the replaced run
    throw;
  }
}

RunWriter::~RunWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pmfrag: error closing run file: %s\n", e.what());
  }
}

void RunWriter::RunLock::release() noexcept {
  if (fd < 0)
    return;
  ::unlink(path.c_str()); // while still held (see take_run_lock)
  ::close(fd);
  fd = -1;
}

void RunWriter::require_open(const char* operation) const {
  if (!h5_)
    throw std::logic_error(path_ + ": " + operation + " on a closed RunWriter");
  if (failed_)
    throw OutputError(path_ + ": " + operation +
                      ": an earlier write to the run file failed; it holds everything up to the "
                      "last complete flush");
}

struct RunWriter::FailOnThrow {
  bool& failed;
  int uncaught = std::uncaught_exceptions();
  ~FailOnThrow() {
    if (std::uncaught_exceptions() > uncaught)
      failed = true;
  }
};

namespace {

// Room HDF5 may allocate for metadata while a flush writes its cache (object headers, chunk
// index nodes, heaps) beyond what the datasets' chunks need [B].
constexpr hsize_t kFlushMargin = 16 * 1024;

// Bytes of the chunks of an extendible dataset that exist in HDF5's chunk cache but have no
// file space yet: the flush allocates them past the current end of the file.
hsize_t unallocated_chunk_bytes(hid_t dataset) {
  h5::Handle space(H5Dget_space(dataset), H5Sclose);
  h5::Handle dcpl(H5Dget_create_plist(dataset), H5Pclose);
  h5::Handle type(H5Dget_type(dataset), H5Tclose);
  hsize_t dims[2] = {0, 1}, chunk[2] = {1, 1};
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0 ||
      H5Pget_chunk(dcpl.get(), rank, chunk) < 0 || chunk[0] == 0)
    return 1u << 20; // cannot tell: assume a chunk cache full of new chunks
  // Each new chunk: its bytes and checksum, padded to the page it is aligned to.
  const hsize_t raw = chunk[0] * (rank == 2 ? chunk[1] : 1) * H5Tget_size(type.get()) + 4;
  const hsize_t chunk_bytes = (raw + h5::kPageBytes - 1) / h5::kPageBytes * h5::kPageBytes;
  const hsize_t needed = (dims[0] + chunk[0] - 1) / chunk[0] * chunk_bytes;
  const hsize_t allocated = H5Dget_storage_size(dataset);
  return needed > allocated ? needed - allocated : 0;
}

// A flush rewrites the superblock (with the new end of file) and the group and B-tree nodes in
// place, then writes new metadata and chunks past the old end. If the disk refuses those new
// blocks (ENOSPC, or EFBIG at a file size limit), the file is left with metadata pointing past
// its end and HDF5 refuses to open it ("truncated file"). So the blocks are claimed first, on
// a descriptor of our own: if the disk cannot hold the flush, nothing of it is written and the
// file on disk stays as of the previous flush. `trim_reserve` gives back what was not used.
void reserve_flush_space(hid_t file, hsize_t extra, const std::string& path) {
  hsize_t end = 0;
  h5::check(H5Fget_filesize(file, &end), path, "cannot read the run file's size");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0)
    throw OutputError(path + ": cannot reopen the run file to reserve space (" +
                      std::strerror(errno) + ")");
  struct stat st {};
  int rc = ::fstat(fd, &st) == 0 ? 0 : errno;
  const hsize_t want = end + extra + kFlushMargin;
  if (rc == 0 && hsize_t(st.st_size) < want)
    rc = ::posix_fallocate(fd, st.st_size, off_t(want - hsize_t(st.st_size)));
  ::close(fd);
  if (rc != 0)
    throw OutputError(path + ": cannot write the run file (" + std::strerror(rc) +
                      "; the disk is full or the file size limit is reached): it holds "
                      "everything up to the last complete flush");
}

// After a flush: cut the file back to HDF5's own end (the unused part of the reserve).
void trim_reserve(hid_t file, const std::string& path) {
  hsize_t end = 0;
  if (H5Fget_filesize(file, &end) < 0 || end == 0)
    return;
  if (::truncate(path.c_str(), off_t(end)) != 0)
    throw OutputError(path + ": cannot trim the run file (" + std::strerror(errno) + ")");
}

} // namespace

void RunWriter::write_meta(const RunMetadata& meta) {
  const std::string& f = path_;
  h5::Handle group = h5::create_group(h5_->file.get(), run_layout::meta, f);
  h5::write_string_attribute(group.get(), "format", run_layout::format_name, f);
  const int version = run_layout::format_version;
  h5::write_scalar_attribute(group.get(), "format_version", H5T_STD_I32LE, H5T_NATIVE_INT, &version,
                             f);
  h5::write_string(group.get(), "case_toml", meta.case_toml, f);
  h5::write_string(group.get(), "case_path", meta.case_path, f);
  h5::write_string(group.get(), "build_info", meta.build_info, f);
  h5::write_string(group.get(), "pmfrag_version", kPmfragVersion, f);
  h5::write_string(group.get(), "created", utc_now_iso8601(), f);
}

namespace {

// Structure of arrays -> row-major (n x dim), the layout of the file.
void interleave(const std::array<std::vector<double>, 3>& components, int dim, std::size_t n,
                std::vector<double>& out) {
  out.resize(n * std::size_t(dim));
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d)
      out[i * std::size_t(dim) + std::size_t(d)] = components[std::size_t(d)][i];
}

template <class T>
void write_vector(hid_t parent, const char* name, hid_t file_type, hid_t memory_type,
                  const std::vector<T>& values, const std::string& file) {
  h5::write_dataset(parent, name, file_type, memory_type, {hsize_t(values.size())}, values.data(),
                    file);
}

} // namespace

void RunWriter::write_lattice(const Simulation& sim) {
  const std::string& f = path_;
  const Model& model = sim.model();
  const State& state = sim.state();
  const Particles& p = state.particles;
  const BondSlots& slots = state.slots;
  const std::size_t n = particle_count_;
  h5::Handle group = h5::create_group(h5_->file.get(), run_layout::lattice, f);
  const hid_t g = group.get();

  const std::int32_t dim = dim_;
  const std::uint64_t count = n;
  h5::write_scalar_attribute(g, "dim", H5T_STD_I32LE, H5T_NATIVE_INT32, &dim, f);
  h5::write_scalar_attribute(g, "particle_count", H5T_STD_U64LE, H5T_NATIVE_UINT64, &count, f);
  h5::write_scalar_attribute(g, "r0", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &model.r0, f);
  h5::write_scalar_attribute(g, "thickness", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &model.thickness,
                             f);
  h5::write_scalar_attribute(g, "dt", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &model.dt, f);
  h5::write_scalar_attribute(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &state.time, f);
  h5::write_scalar_attribute(g, "step", H5T_STD_U64LE, H5T_NATIVE_UINT64, &state.step, f);

  interleave(p.x, dim_, n, scratch_);
  h5::write_dataset(g, "positions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {hsize_t(n), hsize_t(dim_)},
                    scratch_.data(), f);
  write_vector(g, "phase", H5T_STD_U8LE, H5T_NATIVE_UINT8, p.phase, f);
  // The XDMF particles grid's connectivity: vertex cell i holds particle i.
  std::vector<std::uint32_t> vertices(n);
  for (std::size_t i = 0; i < n; ++i)
    vertices[i] = std::uint32_t(i);
  write_vector(g, run_layout::vertex_cells, H5T_STD_U32LE, H5T_NATIVE_UINT32, vertices, f);
  write_vector(g, "motion_class", H5T_STD_U8LE, H5T_NATIVE_UINT8, p.motion, f);
  h5::write_strings(g, "phase_names", model.phase_names, f);

  std::vector<double> mass;
  std::vector<std::uint8_t> mask, motion_phase;
  for (const MotionClass& m : model.motion) {
    mass.push_back(m.mass);
    mask.push_back(m.constrained_mask);
    motion_phase.push_back(m.phase);
  }
  write_vector(g, "motion_class_mass", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, mass, f);
  write_vector(g, "motion_class_constrained_mask", H5T_STD_U8LE, H5T_NATIVE_UINT8, mask, f);
  write_vector(g, "motion_class_phase", H5T_STD_U8LE, H5T_NATIVE_UINT8, motion_phase, f);
  // Per-particle mass factors (Model::mass_scale), only when the model has them: a
  // particle's mass is motion_class_mass[motion_class[i]] * mass_scale[i].
  if (!model.mass_scale.empty())
    write_vector(g, "mass_scale", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, model.mass_scale, f);

  // Half bond list: each intact bond once, as (i, j, class) with i < j.
  std::vector<std::uint32_t> bonds;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < slots.stride; ++k) {
      const std::size_t s = slots.slot(i, k);
      if (slots.bond_class[s] != 0 && i < slots.neighbour[s]) {
        bonds.push_back(std::uint32_t(i));
        bonds.push_back(slots.neighbour[s]);
        bonds.push_back(slots.bond_class[s]);
      }
    }
  h5::write_dataset(g, "bonds", H5T_STD_U32LE, H5T_NATIVE_UINT32, {hsize_t(bonds.size() / 3), 3},
                    bonds.data(), f);
  write_vector(g, "initial_bond_count", H5T_STD_U8LE, H5T_NATIVE_UINT8, slots.initial_count, f);

  h5::Handle classes = h5::create_group(g, "bond_classes", f);
  std::vector<std::string> type_name;
  std::vector<std::int32_t> shell, law_p, law_q;
  std::vector<double> G, H, rest, breaking;
  for (const BondClass& c : model.classes.classes) {
    type_name.push_back(c.type_name);
    shell.push_back(c.shell);
    law_p.push_back(c.law.p);
    law_q.push_back(c.law.q);
    G.push_back(c.law.G);
    H.push_back(c.law.H);
    rest.push_back(c.rest_length);
    breaking.push_back(c.break_length);
  }
  const hid_t cg = classes.get();
  h5::write_strings(cg, "type_name", type_name, f);
  write_vector(cg, "shell", H5T_STD_I32LE, H5T_NATIVE_INT32, shell, f);
  write_vector(cg, "p", H5T_STD_I32LE, H5T_NATIVE_INT32, law_p, f);
  write_vector(cg, "q", H5T_STD_I32LE, H5T_NATIVE_INT32, law_q, f);
  write_vector(cg, "G", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, G, f);
  write_vector(cg, "H", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, H, f);
  write_vector(cg, "rest_length", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, rest, f);
  write_vector(cg, "break_length", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, breaking, f);

  std::vector<std::string> group_names;
  h5::Handle groups = h5::create_group(g, "groups", f);
  for (const Group& grp : model.groups) {
    if (grp.name.empty() || grp.name == "." || grp.name.find('/') != std::string::npos)
      throw OutputError(f + ": group name '" + grp.name +
                        "' cannot be stored (empty, '.' or containing '/')");
    write_vector(groups.get(), grp.name.c_str(), H5T_STD_U32LE, H5T_NATIVE_UINT32, grp.particles,
                 f);
    group_names.push_back(grp.name);
  }
  h5::write_strings(g, "group_names", group_names, f);
}

void RunWriter::create_extendible_sets() {
  h5::Handle group = h5::create_group(h5_->file.get(), run_layout::breaks, path_);
  const std::array<hid_t, kBreakColumns> types = {H5T_IEEE_F64LE, H5T_STD_U64LE,  H5T_STD_U32LE,
                                                  H5T_STD_U32LE,  H5T_STD_U32LE,  H5T_STD_U8LE,
                                                  H5T_IEEE_F64LE, H5T_IEEE_F64LE, H5T_IEEE_F64LE};
  for (int c = 0; c < kBreakColumns; ++c)
    h5_->breaks[std::size_t(c)] =
        h5::create_extendible(group.get(), break_column_names[std::size_t(c)],
                              types[std::size_t(c)], c == kMidpoint ? 3 : 0, path_);
}

void RunWriter::write_frame(const Simulation& sim) {
  require_open("write_frame");
  FailOnThrow mark{failed_};
  h5::QuietErrors quiet;
  const State& state = sim.state();
  const Particles& p = state.particles;
  const std::size_t n = particle_count_;
  if (p.size() != n || p.dim != dim_)
    throw std::invalid_argument(path_ + ": write_frame: the simulation has " +
                                std::to_string(p.size()) + " particles in " +
                                std::to_string(p.dim) + "-D, the run was created with " +
                                std::to_string(n) + " in " + std::to_string(dim_) + "-D");
  if (state.slots.initial_count.size() != n ||
      state.slots.bond_class.size() != state.slots.storage_size(n))
    throw std::invalid_argument(path_ + ": write_frame: bond slots do not match the particles");

  const std::size_t k = xdmf_frames_.size();
  const std::string name = run_layout::frame_name(k);
  h5::Handle group = h5::create_group(h5_->frames.get(), name, path_);
  const hid_t g = group.get();
  h5::write_scalar_attribute(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &state.time, path_);
  h5::write_scalar_attribute(g, "step", H5T_STD_U64LE, H5T_NATIVE_UINT64, &state.step, path_);
  const std::vector<hsize_t> vector_dims = {hsize_t(n), hsize_t(dim_)};
  const hid_t dcpl = h5_->frame_dcpl.get();
  interleave(p.x, dim_, n, scratch_);
  h5::write_dataset(g, "positions", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vector_dims, scratch_.data(),
                    path_, dcpl);
  interleave(p.v, dim_, n, scratch_);
  h5::write_dataset(g, "velocities", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vector_dims,
                    scratch_.data(), path_, dcpl);
  interleave(p.f, dim_, n, scratch_);
  h5::write_dataset(g, "forces", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, vector_dims, scratch_.data(),
                    path_, dcpl);
  scratch_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    scratch_[i] = state.slots.damage(i);
  h5::write_dataset(g, "damage", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {hsize_t(n)}, scratch_.data(),
                    path_, dcpl);

  // Intact bonds as (i, j) rows, i < j, in the order of /lattice/bonds. Bonds only break, so
  // an unchanged count and checksum mean the previous frame's list: hard-link it (no bytes).
  const BondSlots& slots = state.slots;
  bond_scratch_.clear();
  std::uint64_t checksum = 1469598103934665603ull; // FNV-1a over the (i, j) values
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < slots.stride; ++c) {
      const std::size_t s = slots.slot(i, c);
      if (slots.bond_class[s] != 0 && i < slots.neighbour[s]) {
        for (const std::uint32_t v : {std::uint32_t(i), slots.neighbour[s]}) {
          bond_scratch_.push_back(v);
          checksum = (checksum ^ v) * 1099511628211ull;
        }
      }
    }
  const std::size_t intact = bond_scratch_.size() / 2;
  if (k > 0 && intact == xdmf_frames_.back().intact_bonds && checksum == last_bonds_checksum_) {
    const std::string previous = run_layout::frame_name(k - 1) + "/" + run_layout::intact_bonds;
    h5::check(H5Lcreate_hard(h5_->frames.get(), previous.c_str(), g, run_layout::intact_bonds,
                             H5P_DEFAULT, H5P_DEFAULT),
              path_, "cannot link " + name + "/" + run_layout::intact_bonds + " to " + previous);
  } else {
    h5::write_dataset(g, run_layout::intact_bonds, H5T_STD_U32LE, H5T_NATIVE_UINT32,
                      {hsize_t(intact), 2}, bond_scratch_.data(), path_, dcpl);
  }
  last_bonds_checksum_ = checksum;
  write_fragment_ids(g, sim);
  h5::check(group.close(), path_, "cannot close frame group " + name);
  xdmf_frames_.push_back(XdmfFrame{state.time, intact});
}

// The fragment of every particle at this frame (the intact bonds just gathered in
// bond_scratch_), ranked by mass as `pmfrag fragments` ranks them, so ParaView can colour the
// pieces. O(n + bonds): union-find and the bridge search of pm/fragments.
void RunWriter::write_fragment_ids(std::int64_t frame_group, const Simulation& sim) {
  const hid_t g = hid_t(frame_group);
  const Particles& p = sim.state().particles;
  const std::size_t n = particle_count_;
  FragmentInput in;
  in.dim = dim_;
  in.site_measure = 1; // sizes are not written here; ids need only the graph and masses
  for (int d = 0; d < dim_; ++d) {
    in.x[std::size_t(d)] = p.x[std::size_t(d)].data();
    in.v[std::size_t(d)] = p.v[std::size_t(d)].data();
  }
  in.mass.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    in.mass[i] = particle_mass(sim.model(), p, i);
  in.bonds.resize(bond_scratch_.size() / 2);
  for (std::size_t b = 0; b < in.bonds.size(); ++b)
    in.bonds[b] = {bond_scratch_[2 * b], bond_scratch_[2 * b + 1]};
  const FragmentAnalysis a = analyse_fragments(in);
  h5::write_dataset(g, run_layout::fragment, H5T_STD_U32LE, H5T_NATIVE_UINT32, {hsize_t(n)},
                    a.fragment_of.data(), path_, h5_->frame_dcpl.get());
}

void RunWriter::append_break_events(const std::vector<BreakEvent>& events) {
  require_open("append_break_events");
  FailOnThrow mark{failed_};
  if (events.empty())
    return;
  h5::QuietErrors quiet;
  const std::size_t k = events.size();
  std::vector<double> time(k), midpoint(3 * k), stretch(k), energy(k);
  std::vector<std::uint64_t> step(k);
  std::vector<std::uint32_t> i(k), j(k), slot(k);
  std::vector<std::uint8_t> bond_class(k);
  for (std::size_t e = 0; e < k; ++e) {
    const BreakEvent& b = events[e];
    time[e] = b.time;
    step[e] = b.step;
    i[e] = b.i;
    j[e] = b.j;
    slot[e] = b.slot;
    bond_class[e] = b.bond_class;
    for (int c = 0; c < 3; ++c)
      midpoint[3 * e + std::size_t(c)] = b.midpoint[c];
    stretch[e] = b.stretch;
    energy[e] = b.energy;
  }
  const std::array<std::pair<hid_t, const void*>, kBreakColumns> columns = {{
      {H5T_NATIVE_DOUBLE, time.data()},
      {H5T_NATIVE_UINT64, step.data()},
      {H5T_NATIVE_UINT32, i.data()},
      {H5T_NATIVE_UINT32, j.data()},
      {H5T_NATIVE_UINT32, slot.data()},
      {H5T_NATIVE_UINT8, bond_class.data()},
      {H5T_NATIVE_DOUBLE, midpoint.data()},
      {H5T_NATIVE_DOUBLE, stretch.data()},
      {H5T_NATIVE_DOUBLE, energy.data()},
  }};
  for (std::size_t c = 0; c < kBreakColumns; ++c)
    h5::append_rows(h5_->breaks[c].get(), columns[c].first, c == kMidpoint ? 3 : 0, k,
                    columns[c].second, path_,
                    std::string(run_layout::breaks) + "/" + break_column_names[c]);
}

void RunWriter::append_series(const std::vector<double>& row) {
  require_open("append_series");
  FailOnThrow mark{failed_};
  if (series_columns_ == 0 || row.size() != series_columns_)
    throw std::invalid_argument(path_ + ": append_series: row of " + std::to_string(row.size()) +
                                " values, the run declared " + std::to_string(series_columns_) +
                                " series columns");
  h5::QuietErrors quiet;
  h5::append_rows(h5_->series_values.get(), H5T_NATIVE_DOUBLE, series_columns_, 1, row.data(),
                  path_, run_layout::series_values);
  std::string line;
  char buffer[40];
  for (std::size_t c = 0; c < row.size(); ++c) {
    std::snprintf(buffer, sizeof buffer, c ? ",%.17g" : "%.17g", row[c]);
    line += buffer;
  }
  line += "\n";
  if (std::fputs(line.c_str(), csv_.get()) < 0 || std::fflush(csv_.get()) != 0)
    throw OutputError(csv_path_ + ": cannot append to the series CSV (" + std::strerror(errno) +
                      ")");
}

void RunWriter::flush() {
  require_open("flush");
  FailOnThrow mark{failed_};
  h5::QuietErrors quiet;
  reserve_flush_space(h5_->file.get(), unallocated_bytes(), path_);
  h5::check(H5Fflush(h5_->file.get(), H5F_SCOPE_GLOBAL), path_, "cannot flush the run file");
  trim_reserve(h5_->file.get(), path_);
  if (csv_ && std::fflush(csv_.get()) != 0)
    throw OutputError(csv_path_ + ": cannot flush the series CSV (" + std::strerror(errno) + ")");
  // Only after the HDF5 flush: the sidecar never lists a frame the file might lose.
  write_xdmf();
}

std::uint64_t RunWriter::unallocated_bytes() const {
  hsize_t extra = 0;
  for (auto& dataset : h5_->breaks)
    extra += unallocated_chunk_bytes(dataset.get());
  if (h5_->series_values.valid())
    extra += unallocated_chunk_bytes(h5_->series_values.get());
  return extra;
}

void RunWriter::write_xdmf() const {
  const std::string h5_name = std::filesystem::path(path_).filename().string();
  write_file_atomically(xdmf_path_, xdmf_document(h5_name, particle_count_, dim_, xdmf_frames_));
}

void RunWriter::close() {
  if (!h5_)
    return;
  struct ReleaseLast { // the lock outlives the files' closing (declared before them)
    RunLock& lock;
    ~ReleaseLast() { lock.release(); }
  } release_lock_last{lock_};
  h5::QuietErrors quiet;
  std::unique_ptr<Hdf5State> state = std::move(h5_); // closed even if flushing fails
  std::unique_ptr<std::FILE, CloseFile> csv = std::move(csv_);
  if (failed_) {
    // Written nothing more since the failure: leave the file as of its last complete flush.
    for (auto& dataset : state->breaks)
      dataset.abandon();
    state->series_values.abandon();
    state->frames.abandon();
    state->file.abandon();
    return; // the CSV closes with its handle; it is at most a few rows ahead
  }
  try {
    hsize_t extra = 0;
    for (auto& dataset : state->breaks)
      extra += unallocated_chunk_bytes(dataset.get());
    if (state->series_values.valid())
      extra += unallocated_chunk_bytes(state->series_values.get());
    reserve_flush_space(state->file.get(), extra, path_);
  } catch (...) {
    failed_ = true;
    state->file.abandon();
    for (auto& dataset : state->breaks)
      dataset.abandon();
    state->series_values.abandon();
    state->frames.abandon();
    throw;
  }
  {
    // Marks the run as closed normally: the reader then refuses (rather than drops as the
    // tail of an interrupted flush) a newest frame that does not open.
    h5::Handle meta(h5::check_id(H5Gopen2(state->file.get(), run_layout::meta, H5P_DEFAULT), path_,
                                 "cannot open /meta"),
                    H5Gclose);
    const std::uint8_t one = 1;
    h5::write_scalar_attribute(meta.get(), run_layout::complete_attribute, H5T_STD_U8LE,
                               H5T_NATIVE_UINT8, &one, path_);
  }
  h5::check(H5Fflush(state->file.get(), H5F_SCOPE_GLOBAL), path_, "cannot flush the run file");
  trim_reserve(state->file.get(), path_);
  const std::string h5_name = std::filesystem::path(path_).filename().string();
  write_file_atomically(xdmf_path_, xdmf_document(h5_name, particle_count_, dim_, xdmf_frames_));
  for (auto& dataset : state->breaks)
    h5::check(dataset.close(), path_, "cannot close a /breaks dataset");
  h5::check(state->series_values.close(), path_, "cannot close /series/values");
  h5::check(state->frames.close(), path_, "cannot close /frames");
  h5::check(state->frame_dcpl.close(), path_, "cannot close a property list");
  h5::check(state->file.close(), path_, "cannot close the run file");
  if (csv && std::fclose(csv.release()) != 0)
    throw OutputError(csv_path_ + ": cannot close the series CSV");
}

} // namespace pm
