// RunReader: validated reading of run files (see run_reader.hpp).
#include "run_reader.hpp"

#include "pm/errors.hpp"
#include "pm/regular_file.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hdf5_support.hpp"
#include "run_layout.hpp"

namespace pm {

struct RunReader::Hdf5State {
  h5::Handle file;
};

namespace {

[[noreturn]] void malformed(const std::string& file, const std::string& object,
                            const std::string& what) {
  throw OutputError(file + ": malformed " + object + ": " + what);
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string s = "(";
  for (std::size_t k = 0; k < dims.size(); ++k) {
    if (k > 0)
      s += ", ";
    s += std::to_string(dims[k]);
  }
  return s + ")";
}

void expect_shape(const std::vector<hsize_t>& dims, const std::vector<hsize_t>& expected,
                  const std::string& file, const std::string& object) {
  if (dims != expected)
    malformed(file, object, "shape " + shape_text(dims) + ", expected " + shape_text(expected));
}

// A 1-D dataset of exactly `length` elements (any length if length < 0).
template <class T>
std::vector<T> read_1d(hid_t loc, const std::string& name, long long length,
                       const std::string& file) {
  std::vector<hsize_t> dims;
  std::vector<T> values = h5::read_numeric<T>(loc, name, 1, dims, file);
  if (length >= 0)
    expect_shape(dims, {hsize_t(length)}, file, name);
  return values;
}

// An (n x dim) row-major dataset into structure-of-arrays form.
std::array<std::vector<double>, 3> read_vectors(hid_t loc, const std::string& name, std::size_t n,
                                                int dim, const std::string& file) {
  std::vector<hsize_t> dims;
  const std::vector<double> flat = h5::read_numeric<double>(loc, name, 2, dims, file);
  expect_shape(dims, {hsize_t(n), hsize_t(dim)}, file, name);
  std::array<std::vector<double>, 3> out;
  for (int d = 0; d < dim; ++d) {
    out[std::size_t(d)].resize(n);
    for (std::size_t i = 0; i < n; ++i)
      out[std::size_t(d)][i] = flat[i * std::size_t(dim) + std::size_t(d)];
  }
  return out;
}

template <class T>
void check_below(const std::vector<T>& values, std::size_t limit, const std::string& file,
                 const std::string& object, const std::string& limit_name) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (std::size_t(values[k]) >= limit)
      malformed(file, object,
                "entry " + std::to_string(k) + " = " + std::to_string(values[k]) +
                    " is not below " + limit_name + " (" + std::to_string(limit) + ")");
}

} // namespace

RunReader::RunReader(const std::string& path) : path_(path), h5_(std::make_unique<Hdf5State>()) {
  h5::QuietErrors quiet;
  require_regular_file(path_, "a run file");
  const htri_t is_hdf5 = H5Fis_hdf5(path_.c_str());
  if (is_hdf5 < 0)
    h5::fail(path_, "cannot open the run file");
  if (is_hdf5 == 0)
    throw OutputError(path_ + ": not an HDF5 file");
  h5_->file = h5::Handle(h5::check_id(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path_,
                                      "cannot open the run file"),
                         H5Fclose);
  const hid_t f = h5_->file.get();
  h5::Handle meta = h5::open_group(f, run_layout::meta, path_);
  if (h5::read_string_attribute(meta.get(), "format", path_, run_layout::meta) !=
      run_layout::format_name)
    throw OutputError(path_ + ": not a pmfrag run file (/meta format tag)");
  const std::uint64_t version =
      h5::read_uint64_attribute(meta.get(), "format_version", path_, run_layout::meta);
  if (version < std::uint64_t(run_layout::oldest_readable_format_version) ||
      version > std::uint64_t(run_layout::format_version))
    throw OutputError(path_ + ": unsupported run file format version " + std::to_string(version) +
                      " (this reader reads " +
                      std::to_string(run_layout::oldest_readable_format_version) + " to " +
                      std::to_string(run_layout::format_version) + ")");
  format_version_ = int(version);

  h5::Handle lattice = h5::open_group(f, run_layout::lattice, path_);
  h5::Handle positions = h5::open_dataset(lattice.get(), "positions", path_);
  const h5::DatasetInfo info = h5::inspect(positions.get(), path_, "/lattice/positions");
  if (info.dims.size() != 2 || (info.dims[1] != 2 && info.dims[1] != 3))
    malformed(path_, "/lattice/positions",
              "shape " + shape_text(info.dims) + ", expected (n, 2|3)");
  particle_count_ = std::size_t(info.dims[0]);
  dim_ = int(info.dims[1]);
  if (h5::read_uint64_attribute(lattice.get(), "particle_count", path_, run_layout::lattice) !=
      particle_count_)
    malformed(path_, "/lattice", "particle_count attribute disagrees with /lattice/positions");
  list_frames();
}

RunReader::~RunReader() {
  h5::QuietErrors quiet;
  h5_.reset();
}

void RunReader::list_frames() {
  h5::Handle group = h5::open_group(h5_->file.get(), run_layout::frames, path_);
  std::vector<std::pair<std::uint64_t, std::string>> indexed;
  for (const std::string& name : h5::list_links(group.get(), path_, run_layout::frames)) {
    const bool numeric =
        !name.empty() && name.size() <= 12 &&
        std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!numeric)
      malformed(path_, run_layout::frames, "member '" + name + "' is not a frame number");
    indexed.emplace_back(std::stoull(name), name);
  }
  std::sort(indexed.begin(), indexed.end());
  for (std::size_t k = 1; k < indexed.size(); ++k)
    if (indexed[k].first == indexed[k - 1].first)
      malformed(path_, run_layout::frames,
                "frame number " + std::to_string(indexed[k].first) + " appears twice");
  frames_.clear();
  dropped_incomplete_frame_ = false;
  // Written by RunWriter::close(): a closed run has no interrupted flush to excuse.
  h5::Handle meta = h5::open_group(h5_->file.get(), run_layout::meta, path_);
  const bool complete = H5Aexists(meta.get(), run_layout::complete_attribute) > 0;
  for (std::size_t k = 0; k < indexed.size(); ++k) {
    const std::string& name = indexed[k].second;
    const std::string object = std::string(run_layout::frames) + "/" + name;
    try {
      h5::Handle frame = h5::open_group(group.get(), name, path_);
      FrameInfo fi;
      fi.name = name;
      fi.time = h5::read_double_attribute(frame.get(), "time", path_, object);
      fi.step = h5::read_uint64_attribute(frame.get(), "step", path_, object);
      if (k + 1 == indexed.size()) {
        // A kill inside a flush can leave the newest frame listed before all of its object
        // headers reached the disk: its datasets must open before it counts.
        std::vector<const char*> sets = {"positions", "velocities", "forces", "damage"};
        if (format_version_ >= 2)
          sets.push_back("intact_bonds");
        if (format_version_ >= 3)
          sets.push_back(run_layout::fragment);
        for (const char* set : sets) {
          h5::Handle d = h5::open_dataset(frame.get(), set, path_);
          (void)h5::inspect(d.get(), path_, object + "/" + set);
        }
      }
      frames_.push_back(fi);
    } catch (const OutputError&) {
      if (k + 1 != indexed.size() || complete)
        throw; // flushed complete (an earlier frame, or a closed run): this file is damaged
      dropped_incomplete_frame_ = true; // the tail of an interrupted flush: not a frame yet
    }
  }
}

RunMetaStrings RunReader::meta() const {
  h5::QuietErrors quiet;
  h5::Handle g = h5::open_group(h5_->file.get(), run_layout::meta, path_);
  RunMetaStrings m;
  m.case_toml = h5::read_string(g.get(), "case_toml", path_);
  m.case_path = h5::read_string(g.get(), "case_path", path_);
  m.build_info = h5::read_string(g.get(), "build_info", path_);
  m.pmfrag_version = h5::read_string(g.get(), "pmfrag_version", path_);
  m.created = h5::read_string(g.get(), "created", path_);
  return m;
}

LatticeRecord RunReader::lattice() const {
  h5::QuietErrors quiet;
  const std::string& f = path_;
  h5::Handle group = h5::open_group(h5_->file.get(), run_layout::lattice, f);
  const hid_t g = group.get();
  const std::string where = run_layout::lattice;
  const std::size_t n = particle_count_;
  const long long count = static_cast<long long>(n);
  LatticeRecord L;
  L.dim = dim_;
  L.particle_count = n;
  L.r0 = h5::read_double_attribute(g, "r0", f, where);
  L.thickness = h5::read_double_attribute(g, "thickness", f, where);
  L.dt = h5::read_double_attribute(g, "dt", f, where);
  L.time = h5::read_double_attribute(g, "time", f, where);
  L.step = h5::read_uint64_attribute(g, "step", f, where);
  L.positions = read_vectors(g, "positions", n, dim_, f);
  L.phase = read_1d<std::uint8_t>(g, "phase", count, f);
  if (format_version_ >= 2) {
    const auto vertices = read_1d<std::uint32_t>(g, run_layout::vertex_cells, count, f);
    for (std::size_t i = 0; i < n; ++i)
      if (vertices[i] != i)
        malformed(f, "/lattice/vertex_cells",
                  "entry " + std::to_string(i) + " = " + std::to_string(vertices[i]) +
                      ", expected " + std::to_string(i));
  }
  L.motion_class = read_1d<std::uint8_t>(g, "motion_class", count, f);
  L.initial_bond_count = read_1d<std::uint8_t>(g, "initial_bond_count", count, f);
  L.phase_names = h5::read_strings(g, "phase_names", f);
  check_below(L.phase, L.phase_names.size(), f, "/lattice/phase", "the number of phase names");

  L.motion_class_mass = read_1d<double>(g, "motion_class_mass", -1, f);
  const long long motion_count = static_cast<long long>(L.motion_class_mass.size());
  L.motion_class_constrained_mask =
      read_1d<std::uint8_t>(g, "motion_class_constrained_mask", motion_count, f);
  L.motion_class_phase = read_1d<std::uint8_t>(g, "motion_class_phase", motion_count, f);
  check_below(L.motion_class, L.motion_class_mass.size(), f, "/lattice/motion_class",
              "the number of motion classes");
  // Per-particle mass factors: only in files of models that have them (random networks).
  if (h5::link_exists(g, "mass_scale")) {
    L.mass_scale = read_1d<double>(g, "mass_scale", count, f);
    for (std::size_t i = 0; i < n; ++i)
      if (!(std::isfinite(L.mass_scale[i]) && L.mass_scale[i] > 0))
        malformed(f, "/lattice/mass_scale",
                  "entry " + std::to_string(i) + " is not a positive finite number");
  }

  {
    h5::Handle cg = h5::open_group(g, "bond_classes", f);
    const hid_t c = cg.get();
    const std::vector<std::string> type_name = h5::read_strings(c, "type_name", f);
    const long long m = static_cast<long long>(type_name.size());
    if (m < 1)
      malformed(f, "/lattice/bond_classes", "no classes (class 0 must exist)");
    const auto shell = read_1d<std::int32_t>(c, "shell", m, f);
    const auto p = read_1d<std::int32_t>(c, "p", m, f);
    const auto q = read_1d<std::int32_t>(c, "q", m, f);
    const auto G = read_1d<double>(c, "G", m, f);
    const auto H = read_1d<double>(c, "H", m, f);
    const auto rest = read_1d<double>(c, "rest_length", m, f);
    const auto breaking = read_1d<double>(c, "break_length", m, f);
    for (std::size_t k = 0; k < type_name.size(); ++k)
      L.bond_classes.push_back(BondClass{type_name[k], shell[k], PowerLaw{p[k], q[k], G[k], H[k]},
                                         rest[k], breaking[k]});
  }
  {
    std::vector<hsize_t> dims;
    const auto flat = h5::read_numeric<std::uint32_t>(g, "bonds", 2, dims, f);
    if (dims[1] != 3)
      malformed(f, "/lattice/bonds", "shape " + shape_text(dims) + ", expected (b, 3)");
    L.bonds.resize(std::size_t(dims[0]));
    for (std::size_t b = 0; b < L.bonds.size(); ++b) {
      const std::uint32_t i = flat[3 * b], j = flat[3 * b + 1], c = flat[3 * b + 2];
      if (!(i < j && j < n) || c == 0 || c >= L.bond_classes.size())
        malformed(f, "/lattice/bonds",
                  "row " + std::to_string(b) + " is not (i < j < n, 0 < class < " +
                      std::to_string(L.bond_classes.size()) + ")");
      L.bonds[b] = BondRecord{i, j, std::uint8_t(c)};
    }
  }
  const std::vector<std::string> group_names = h5::read_strings(g, "group_names", f);
  h5::Handle groups = h5::open_group(g, "groups", f);
  for (const std::string& name : group_names) {
    if (name.empty() || name == "." || name.find('/') != std::string::npos)
      malformed(f, "/lattice/group_names", "invalid group name '" + name + "'");
    Group grp;
    grp.name = name;
    grp.particles = read_1d<std::uint32_t>(groups.get(), name, -1, f);
    check_below(grp.particles, n, f, "/lattice/groups/" + name, "the particle count");
    L.groups.push_back(std::move(grp));
  }
  return L;
}

FrameRecord RunReader::frame(std::size_t k) const {
  if (k >= frames_.size())
    throw std::out_of_range(path_ + ": frame " + std::to_string(k) + " requested, the file has " +
                            std::to_string(frames_.size()));
  h5::QuietErrors quiet;
  const std::string object = std::string(run_layout::frames) + "/" + frames_[k].name;
  h5::Handle group = h5::open_group(h5_->file.get(), object, path_);
  const hid_t g = group.get();
  FrameRecord r;
  r.time = frames_[k].time;
  r.step = frames_[k].step;
  r.positions = read_vectors(g, "positions", particle_count_, dim_, path_ + ":" + object);
  r.velocities = read_vectors(g, "velocities", particle_count_, dim_, path_ + ":" + object);
  r.forces = read_vectors(g, "forces", particle_count_, dim_, path_ + ":" + object);
  r.damage =
      read_1d<double>(g, "damage", static_cast<long long>(particle_count_), path_ + ":" + object);
  if (format_version_ >= 2) {
    const std::string where = object + "/" + run_layout::intact_bonds;
    std::vector<hsize_t> dims;
    const auto flat =
        h5::read_numeric<std::uint32_t>(g, run_layout::intact_bonds, 2, dims, path_ + ":" + object);
    if (dims[1] != 2)
      malformed(path_, where, "shape " + shape_text(dims) + ", expected (k, 2)");
    r.intact_bonds.resize(std::size_t(dims[0]));
    for (std::size_t b = 0; b < r.intact_bonds.size(); ++b) {
      const std::uint32_t i = flat[2 * b], j = flat[2 * b + 1];
      if (!(i < j && j < particle_count_))
        malformed(path_, where, "row " + std::to_string(b) + " is not (i < j < n)");
      r.intact_bonds[b] = {i, j};
    }
  }
  if (format_version_ >= 3) {
    r.fragment = read_1d<std::uint32_t>(
        g, run_layout::fragment, static_cast<long long>(particle_count_), path_ + ":" + object);
    for (std::uint32_t f : r.fragment)
      if (f >= particle_count_)
        malformed(path_, object + "/" + run_layout::fragment,
                  "fragment rank " + std::to_string(f) + " is not below the particle count");
  }
  return r;
}

std::vector<BreakEvent> RunReader::break_events() const {
  h5::QuietErrors quiet;
  h5::Handle group = h5::open_group(h5_->file.get(), run_layout::breaks, path_);
  const hid_t g = group.get();
  const std::string f = path_ + ":" + run_layout::breaks;
  // The columns are extended one after another, so a run killed inside a flush can leave
  // them of unequal lengths: the events they all hold are the flushed ones, the rest is the
  // torn tail (dropped, as an interrupted frame is). A closed run has no tail to excuse.
  auto time = read_1d<double>(g, "time", -1, f);
  auto step = read_1d<std::uint64_t>(g, "step", -1, f);
  auto i = read_1d<std::uint32_t>(g, "i", -1, f);
  auto j = read_1d<std::uint32_t>(g, "j", -1, f);
  auto slot = read_1d<std::uint32_t>(g, "slot", -1, f);
  auto bond_class = read_1d<std::uint8_t>(g, "class", -1, f);
  auto stretch = read_1d<double>(g, "stretch", -1, f);
  auto energy = read_1d<double>(g, "energy", -1, f);
  std::vector<hsize_t> dims;
  const auto midpoint = h5::read_numeric<double>(g, "midpoint", 2, dims, f);
  if (dims.size() != 2 || dims[1] != 3)
    malformed(f, "midpoint", "shape " + shape_text(dims) + ", expected (k, 3)");
  const std::size_t lengths[] = {time.size(),    step.size(),   i.size(),
                                 j.size(),       slot.size(),   bond_class.size(),
                                 stretch.size(), energy.size(), std::size_t(dims[0])};
  const std::size_t k = *std::min_element(std::begin(lengths), std::end(lengths));
  const bool complete = [&] {
    h5::Handle meta = h5::open_group(h5_->file.get(), run_layout::meta, path_);
    return H5Aexists(meta.get(), run_layout::complete_attribute) > 0;
  }();
  const char* names[] = {"time",  "step",    "i",      "j",       "slot",
                         "class", "stretch", "energy", "midpoint"};
  for (std::size_t c = 0; c < std::size(lengths); ++c)
    if (complete && lengths[c] != time.size())
      malformed(f, names[c],
                "shape (" + std::to_string(lengths[c]) + "), expected (" +
                    std::to_string(time.size()) + ") as /breaks/time");
  std::vector<BreakEvent> events(k);
  for (std::size_t e = 0; e < events.size(); ++e) {
    if (!(i[e] < j[e] && j[e] < particle_count_))
      malformed(path_, "/breaks", "event " + std::to_string(e) + " does not have i < j < n");
    BreakEvent& b = events[e];
    b.time = time[e];
    b.step = step[e];
    b.i = i[e];
    b.j = j[e];
    b.slot = slot[e];
    b.bond_class = bond_class[e];
    b.midpoint = {midpoint[3 * e], midpoint[3 * e + 1], midpoint[3 * e + 2]};
    b.stretch = stretch[e];
    b.energy = energy[e];
  }
  return events;
}

SeriesRecord RunReader::series() const {
  h5::QuietErrors quiet;
  const hid_t f = h5_->file.get();
  SeriesRecord s;
  s.columns = h5::read_strings(f, run_layout::series_columns, path_);
  if (!h5::link_exists(f, run_layout::series_values)) {
    if (!s.columns.empty())
      malformed(path_, run_layout::series_values, "missing although columns are declared");
    return s;
  }
  std::vector<hsize_t> dims;
  s.values = h5::read_numeric<double>(f, run_layout::series_values, 2, dims, path_);
  if (dims[1] != s.columns.size())
    malformed(path_, run_layout::series_values,
              "shape " + shape_text(dims) + " does not match " + std::to_string(s.columns.size()) +
                  " columns");
  s.rows = std::size_t(dims[0]);
  return s;
}

bool RunReader::has_dataset(const std::string& dataset_path) const {
  h5::QuietErrors quiet;
  if (!h5::link_exists(h5_->file.get(), dataset_path))
    return false;
  H5O_info_t info;
  if (H5Oget_info_by_name(h5_->file.get(), dataset_path.c_str(), &info, H5P_DEFAULT) < 0) {
    h5::take_error_stack();
    return false;
  }
  return info.type == H5O_TYPE_DATASET;
}

std::vector<std::size_t> RunReader::dataset_shape(const std::string& dataset_path) const {
  h5::QuietErrors quiet;
  h5::Handle dset = h5::open_dataset(h5_->file.get(), dataset_path, path_);
  const h5::DatasetInfo info = h5::inspect(dset.get(), path_, dataset_path);
  return std::vector<std::size_t>(info.dims.begin(), info.dims.end());
}

void verify_run_file(const std::string& path) {
  const RunReader r(path);
  (void)r.meta();
  (void)r.lattice();
  for (std::size_t k = 0; k < r.frames().size(); ++k)
    (void)r.frame(k);
  (void)r.break_events();
  (void)r.series();
  if (r.dropped_incomplete_frame())
    throw OutputError(path + ": the newest frame does not open (the run was killed while it "
                             "flushed, or the file is damaged)");
}

std::string hdf5_format_tag(const std::string& path) {
  h5::QuietErrors quiet;
  require_regular_file(path, "an HDF5 file");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    h5::fail(path, "not a readable HDF5 file");
  h5::Handle file(h5::check_id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path,
                               "cannot open the file"),
                  H5Fclose);
  if (H5Lexists(file.get(), "meta", H5P_DEFAULT) <= 0)
    return "";
  h5::Handle meta = h5::open_group(file.get(), "meta", path);
  if (H5Aexists(meta.get(), "format") <= 0)
    return "";
  return h5::read_string_attribute(meta.get(), "format", path, "/meta");
}

} // namespace pm
