// Run output: HDF5 round trip, kill safety, overwrite refusal, I/O errors, XDMF sidecar,
// and the reader's rejection of malformed files.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include "pm/errors.hpp"
#include "pm/output/run_reader.hpp"
#include "pm/output/run_writer.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace pmtest;

// A fresh directory per test, removed afterwards.
class RunFile : public ::testing::Test {
protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "pmfrag_output_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (fs::path(dir_) / name).string(); }
  fs::path dir_;
};

pm::ModelSpec breaking_spec() {
  pm::ModelSpec spec = hex_spec(30 * r0, 20 * r0, 7, 14, pm::BreakRule::PeakForce);
  spec.groups = {{"bottom", pm::make_box(2, {-r0, -r0, 0}, {31 * r0, 0.4 * r0, 0})},
                 {"left", pm::make_box(2, {-r0, -r0, 0}, {0.4 * r0, 21 * r0, 0})}};
  return spec;
}

pm::Simulation breaking_sim() {
  return make_sim(breaking_spec(), 0.2, 0.0, [](pm::State& s) { random_velocities(s, 250.0, 11); });
}

pm::RunMetadata sample_meta() {
  pm::RunMetadata meta;
  meta.case_toml = "[specimen]\nlattice = \"hex2d\"\nname = \"Brazilian \\\"disc\\\" \xc3\xa9\"\n";
  meta.case_path = "cases/brazilian.toml";
  meta.build_info = "g++ 12, Release, -O3";
  meta.series_columns = {"t", "kinetic", "bond", "broken"};
  return meta;
}

std::vector<double> series_row(const pm::Simulation& sim) {
  const pm::EnergyLedger e = sim.energy();
  return {sim.state().time, e.kinetic, e.bond, e.broken};
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

struct FrameCopy {
  double time;
  std::uint64_t step;
  std::array<std::vector<double>, 3> x, v, f;
  std::vector<double> damage;
  std::vector<std::array<std::uint32_t, 2>> intact_bonds;
};

// The intact bonds (i, j), i < j, in ascending (i, slot) order: the /lattice/bonds order.
std::vector<std::array<std::uint32_t, 2>> intact_bonds(const pm::State& s) {
  std::vector<std::array<std::uint32_t, 2>> bonds;
  const auto& sl = s.slots;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    for (int k = 0; k < sl.stride; ++k) {
      const std::size_t slot = sl.slot(i, k);
      if (sl.bond_class[slot] && i < sl.neighbour[slot])
        bonds.push_back({std::uint32_t(i), sl.neighbour[slot]});
    }
  return bonds;
}

FrameCopy copy_frame(const pm::Simulation& sim) {
  const auto& s = sim.state();
  FrameCopy c{s.time, s.step, s.particles.x, s.particles.v, s.particles.f, {}, intact_bonds(s)};
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    c.damage.push_back(s.slots.damage(i));
  return c;
}

void expect_frame_equal(const pm::FrameRecord& r, const FrameCopy& c) {
  EXPECT_EQ(r.time, c.time);
  EXPECT_EQ(r.step, c.step);
  for (int d = 0; d < 3; ++d) {
    EXPECT_TRUE(bitwise_equal(r.positions[d], c.x[d])) << "positions component " << d;
    EXPECT_TRUE(bitwise_equal(r.velocities[d], c.v[d])) << "velocities component " << d;
    EXPECT_TRUE(bitwise_equal(r.forces[d], c.f[d])) << "forces component " << d;
  }
  EXPECT_TRUE(bitwise_equal(r.damage, c.damage));
  EXPECT_EQ(r.intact_bonds, c.intact_bonds);
}

void expect_events_equal(const pm::BreakEvent& a, const pm::BreakEvent& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.i, b.i);
  EXPECT_EQ(a.j, b.j);
  EXPECT_EQ(a.slot, b.slot);
  EXPECT_EQ(a.bond_class, b.bond_class);
  for (int c = 0; c < 3; ++c)
    EXPECT_EQ(a.midpoint[c], b.midpoint[c]);
  EXPECT_EQ(a.stretch, b.stretch);
  EXPECT_EQ(a.energy, b.energy);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_F(RunFile, RoundTripPreservesEverythingBitwise) {
  pm::Simulation sim = breaking_sim();
  const pm::RunMetadata meta = sample_meta();
  const pm::State initial = sim.state();
  const std::string path = file("run.h5");

  std::vector<FrameCopy> frames;
  std::vector<pm::BreakEvent> events;
  std::vector<std::vector<double>> rows;
  {
    pm::RunWriter writer(path, sim, meta);
    writer.write_frame(sim);
    frames.push_back(copy_frame(sim));
    for (int block = 0; block < 4; ++block) {
      for (int s = 0; s < 100; ++s) {
        sim.step();
        const std::vector<pm::BreakEvent> now = sim.take_break_events();
        writer.append_break_events(now);
        events.insert(events.end(), now.begin(), now.end());
        if (s % 25 == 0) {
          rows.push_back(series_row(sim));
          writer.append_series(rows.back());
        }
      }
      writer.write_frame(sim);
      frames.push_back(copy_frame(sim));
      writer.flush();
    }
    writer.close();
  }
  ASSERT_GT(events.size(), 10u) << "the test needs broken bonds";
  EXPECT_EQ(sim.health_check(), "");

  pm::RunReader reader(path);
  const pm::RunMetaStrings m = reader.meta();
  EXPECT_EQ(m.case_toml, meta.case_toml);
  EXPECT_EQ(m.case_path, meta.case_path);
  EXPECT_EQ(m.build_info, meta.build_info);
  EXPECT_FALSE(m.pmfrag_version.empty());
  EXPECT_TRUE(std::regex_match(m.created, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << m.created;

  const pm::LatticeRecord L = reader.lattice();
  const auto& p0 = initial.particles;
  ASSERT_EQ(L.particle_count, p0.size());
  EXPECT_EQ(L.dim, 2);
  EXPECT_EQ(L.r0, sim.model().r0);
  EXPECT_EQ(L.dt, sim.model().dt);
  for (int d = 0; d < 3; ++d)
    EXPECT_TRUE(bitwise_equal(L.positions[d], p0.x[d]));
  EXPECT_EQ(L.phase, p0.phase);
  EXPECT_EQ(L.motion_class, p0.motion);
  EXPECT_EQ(L.initial_bond_count, initial.slots.initial_count);
  EXPECT_EQ(L.phase_names, sim.model().phase_names);
  ASSERT_EQ(L.motion_class_mass.size(), sim.model().motion.size());
  for (std::size_t c = 0; c < L.motion_class_mass.size(); ++c)
    EXPECT_EQ(L.motion_class_mass[c], sim.model().motion[c].mass);

  std::vector<pm::BondRecord> bonds;
  const auto& sl = initial.slots;
  for (std::size_t i = 0; i < p0.size(); ++i)
    for (int k = 0; k < sl.stride; ++k) {
      const std::size_t s = sl.slot(i, k);
      if (sl.bond_class[s] && i < sl.neighbour[s])
        bonds.push_back({std::uint32_t(i), sl.neighbour[s], sl.bond_class[s]});
    }
  EXPECT_EQ(L.bonds, bonds);
  EXPECT_GT(L.bonds.size(), p0.size()); // ~3 bonds per particle in 2-D

  const auto& classes = sim.model().classes.classes;
  ASSERT_EQ(L.bond_classes.size(), classes.size());
  for (std::size_t c = 0; c < classes.size(); ++c) {
    EXPECT_EQ(L.bond_classes[c].type_name, classes[c].type_name);
    EXPECT_EQ(L.bond_classes[c].shell, classes[c].shell);
    EXPECT_EQ(L.bond_classes[c].law.p, classes[c].law.p);
    EXPECT_EQ(L.bond_classes[c].law.q, classes[c].law.q);
    EXPECT_EQ(L.bond_classes[c].law.G, classes[c].law.G);
    EXPECT_EQ(L.bond_classes[c].law.H, classes[c].law.H);
    EXPECT_EQ(L.bond_classes[c].rest_length, classes[c].rest_length);
    EXPECT_EQ(L.bond_classes[c].break_length, classes[c].break_length);
  }
  ASSERT_EQ(L.groups.size(), sim.model().groups.size());
  for (std::size_t g = 0; g < L.groups.size(); ++g) {
    EXPECT_EQ(L.groups[g].name, sim.model().groups[g].name);
    EXPECT_EQ(L.groups[g].particles, sim.model().groups[g].particles);
    EXPECT_FALSE(L.groups[g].particles.empty());
  }

  EXPECT_EQ(reader.format_version(), 3);
  ASSERT_EQ(reader.frames().size(), frames.size());
  EXPECT_EQ(frames.front().intact_bonds.size(), L.bonds.size());
  EXPECT_LT(frames.back().intact_bonds.size(), L.bonds.size()); // the frames see the breaks
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(reader.frames()[k].time, frames[k].time);
    expect_frame_equal(reader.frame(k), frames[k]);
  }
  EXPECT_THROW(reader.frame(frames.size()), std::out_of_range);

  const std::vector<pm::BreakEvent> read_events = reader.break_events();
  ASSERT_EQ(read_events.size(), events.size());
  for (std::size_t e = 0; e < events.size(); ++e)
    expect_events_equal(read_events[e], events[e]);

  const pm::SeriesRecord series = reader.series();
  EXPECT_EQ(series.columns, meta.series_columns);
  ASSERT_EQ(series.rows, rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c)
      EXPECT_EQ(series.at(r, c), rows[r][c]);

  // The CSV sidecar: header, then %.17g values that parse back exactly.
  std::ifstream csv(file("run_series.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "t,kinetic,bond,broken");
  for (const auto& row : rows) {
    ASSERT_TRUE(std::getline(csv, line));
    std::stringstream fields(line);
    std::string field;
    for (double expected : row) {
      ASSERT_TRUE(std::getline(fields, field, ','));
      EXPECT_EQ(std::strtod(field.c_str(), nullptr), expected);
    }
  }
  EXPECT_FALSE(std::getline(csv, line));
}

// Minimal XML check: tags nest and close; returns false on any imbalance.
bool tags_balanced(const std::string& xml) {
  std::vector<std::string> open;
  std::size_t pos = 0;
  while ((pos = xml.find('<', pos)) != std::string::npos) {
    const std::size_t end = xml.find('>', pos);
    if (end == std::string::npos)
      return false;
    const std::string tag = xml.substr(pos + 1, end - pos - 1);
    pos = end + 1;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!')
      continue;
    if (tag.back() == '/')
      continue;
    const std::string name =
        tag.substr(tag[0] == '/' ? 1 : 0, tag.find_first_of(" \t\n") - (tag[0] == '/' ? 1 : 0));
    if (tag[0] == '/') {
      if (open.empty() || open.back() != name)
        return false;
      open.pop_back();
    } else {
      open.push_back(name);
    }
  }
  return open.empty();
}

// Checks the sidecar against the file: between `min_frames` and `max_frames` frame
// collections, each with a "particles" grid (Polyvertex over /lattice/vertex_cells) and, when
// the frame has intact bonds, a "bonds" grid (Polyline over the frame's intact_bonds); every
// DataItem names this HDF5 file and an existing dataset whose shape equals the declared
// Dimensions, and every NumberOfElements matches its connectivity.
void check_xdmf(const std::string& xmf_path, const std::string& h5_path, std::size_t min_frames,
                std::size_t max_frames, int dim) {
  const std::string xml = read_text(xmf_path);
  ASSERT_TRUE(tags_balanced(xml)) << xml;
  EXPECT_NE(xml.find("CollectionType=\"Temporal\""), std::string::npos);
  auto count = [&](const std::string& what) {
    std::size_t c = 0;
    for (std::size_t pos = 0; (pos = xml.find(what, pos)) != std::string::npos; ++pos)
      ++c;
    return c;
  };
  const std::size_t frames = count("<Grid Name=\"frame_");
  EXPECT_GE(frames, min_frames);
  EXPECT_LE(frames, max_frames);
  EXPECT_EQ(count("CollectionType=\"Spatial\""), frames);
  EXPECT_EQ(count("<Time Value="), frames);
  EXPECT_EQ(count("<Grid Name=\"particles\""), frames);

  pm::RunReader reader(h5_path);
  ASSERT_LE(frames, reader.frames().size());
  const std::size_t n = reader.particle_count();
  std::size_t bond_grids = 0;
  for (std::size_t k = 0; k < frames; ++k)
    bond_grids += !reader.frame(k).intact_bonds.empty();
  EXPECT_EQ(count("<Grid Name=\"bonds\""), bond_grids);
  const std::size_t grids = frames + bond_grids;
  EXPECT_EQ(count(dim == 2 ? "GeometryType=\"XY\"" : "GeometryType=\"XYZ\""), grids);
  EXPECT_EQ(count("TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(n) +
                  "\" NodesPerElement=\"1\">"),
            frames);
  EXPECT_EQ(count("TopologyType=\"Polyline\""), bond_grids);

  const std::regex item(
      R"re(<DataItem Dimensions="([0-9 ]+)"[^>]*Format="HDF">([^:<]+):([^<]+)</DataItem>)re");
  std::size_t items = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator();
       ++it) {
    ++items;
    const std::string dims = (*it)[1], h5 = (*it)[2], dataset = (*it)[3];
    EXPECT_EQ(h5, fs::path(h5_path).filename().string());
    ASSERT_TRUE(reader.has_dataset(dataset)) << dataset;
    std::string shape;
    for (std::size_t d : reader.dataset_shape(dataset)) {
      if (!shape.empty())
        shape += ' ';
      shape += std::to_string(d);
    }
    EXPECT_EQ(shape, dims) << dataset;
  }
  // Per grid: connectivity, positions, velocity, force, damage, phase, fragment.
  EXPECT_EQ(items, 7 * grids);
  const std::regex polyline(
      R"re(TopologyType="Polyline" NumberOfElements="([0-9]+)" NodesPerElement="2">\s*<DataItem Dimensions="([0-9]+) 2")re");
  std::size_t lines = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), polyline);
       it != std::sregex_iterator(); ++it, ++lines)
    EXPECT_EQ((*it)[1], (*it)[2]);
  EXPECT_EQ(lines, bond_grids);
}

TEST_F(RunFile, XdmfListsExactlyTheFlushedFrames) {
  pm::Simulation sim = breaking_sim();
  const std::string path = file("run.h5");
  pm::RunWriter writer(path, sim, sample_meta());
  check_xdmf(file("run.xmf"), path, 0, 0, 2);
  for (int k = 0; k < 3; ++k) {
    for (int s = 0; s < 10; ++s)
      sim.step();
    writer.write_frame(sim);
  }
  writer.flush();
  check_xdmf(file("run.xmf"), path, 3, 3, 2);
  writer.write_frame(sim);
  writer.write_frame(sim);
  check_xdmf(file("run.xmf"), path, 3, 3, 2); // unflushed frames are not listed yet
  writer.flush();
  check_xdmf(file("run.xmf"), path, 5, 5, 2);
  EXPECT_FALSE(fs::exists(file("run.xmf.tmp")));
  writer.close();

  // The vertex connectivity is 0..n-1, once; frames 2, 3 and 4 hold the same state, so
  // frames 3 and 4 hard-link frame 2's intact-bond list instead of storing it again.
  pm::RunReader reader(path);
  EXPECT_EQ(reader.dataset_shape("/lattice/vertex_cells"),
            std::vector<std::size_t>{reader.particle_count()});
  EXPECT_EQ(reader.frame(4).intact_bonds, intact_bonds(sim.state()));
  EXPECT_EQ(reader.frame(3).intact_bonds, reader.frame(2).intact_bonds);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  auto links = [&](const char* dataset) {
    H5O_info_t info{};
    EXPECT_GE(H5Oget_info_by_name(f, dataset, &info, H5P_DEFAULT), 0) << dataset;
    return info.rc;
  };
  EXPECT_EQ(links("/frames/000002/intact_bonds"), 3u);
  EXPECT_EQ(links("/frames/000004/intact_bonds"), 3u);
  H5Fclose(f);
}

TEST_F(RunFile, FrameWithoutIntactBondsHasNoBondsGrid) {
  pm::Simulation sim = breaking_sim();
  const std::string path = file("loose.h5");
  pm::RunWriter writer(path, sim, sample_meta());
  writer.write_frame(sim);
  auto& slots = sim.mutable_state().slots;
  std::fill(slots.bond_class.begin(), slots.bond_class.end(), std::uint8_t(0)); // all broken
  writer.write_frame(sim);
  writer.close();
  pm::RunReader reader(path);
  EXPECT_FALSE(reader.frame(0).intact_bonds.empty());
  EXPECT_TRUE(reader.frame(1).intact_bonds.empty());
  EXPECT_EQ(reader.dataset_shape("/frames/000001/intact_bonds"), (std::vector<std::size_t>{0, 2}));
  check_xdmf(file("loose.xmf"), path, 2, 2, 2);
}

TEST_F(RunFile, XdmfOf3DRunUsesXYZ) {
  pm::Simulation sim = make_sim(bcc_spec(4 * r0));
  const std::string path = file("bcc.h5");
  pm::RunMetadata meta;
  meta.series_columns = {"t"};
  pm::RunWriter writer(path, sim, meta);
  writer.write_frame(sim);
  writer.write_frame(sim);
  writer.close();
  check_xdmf(file("bcc.xmf"), path, 2, 2, 3);
  pm::RunReader reader(path);
  EXPECT_EQ(reader.dim(), 3);
  EXPECT_EQ(reader.frame(1).positions[2], sim.state().particles.x[2]);
}

// Child side of the kill tests: never returns; the exit code says what went wrong.
[[noreturn]] void child_exit(int code) {
  _exit(code);
}

void write_child_frame(pm::RunWriter& writer, pm::Simulation& sim, std::uint64_t k) {
  sim.mutable_state().step = k;
  sim.mutable_state().time = 0.5 * double(k);
  writer.write_frame(sim);
  writer.append_series({double(k), 1.0, 2.0, 3.0});
  pm::BreakEvent e;
  e.time = double(k);
  e.step = k;
  e.i = 0;
  e.j = 1;
  writer.append_break_events({e, e});
}

void expect_intact_child_frames(const std::string& path, const pm::Simulation& sim,
                                std::size_t at_least) {
  pm::RunReader reader(path);
  ASSERT_GE(reader.frames().size(), at_least);
  FrameCopy expected = copy_frame(sim);
  for (std::size_t k = 0; k < reader.frames().size(); ++k) {
    expected.step = k;
    expected.time = 0.5 * double(k);
    expect_frame_equal(reader.frame(k), expected);
  }
  const pm::SeriesRecord series = reader.series();
  EXPECT_GE(series.rows, at_least);
  for (std::size_t r = 0; r < series.rows; ++r)
    EXPECT_EQ(series.at(r, 0), double(r));
  const auto events = reader.break_events();
  EXPECT_GE(events.size(), 2 * at_least);
  for (std::size_t e = 0; e < events.size(); ++e)
    EXPECT_EQ(events[e].step, e / 2);
  EXPECT_EQ(reader.lattice().particle_count, sim.state().particles.size());
  // A kill inside flush(), after the HDF5 flush but before the sidecar's rename, leaves the
  // XDMF one flush behind the file; it never lists more than the file holds.
  check_xdmf(fs::path(path).replace_extension(".xmf").string(), path, at_least,
             reader.frames().size(), 2);
}

void raise_sigkill(int) {
  raise(SIGKILL);
}

TEST_F(RunFile, SigkillWhileWritingKeepsEverythingUpToTheLastFlush) {
  pm::Simulation sim = breaking_sim();
  for (int s = 0; s < 50; ++s)
    sim.step(); // OpenMP only in the parent, before fork()
  const std::string path = file("killed.h5");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      pm::RunWriter writer(path, sim, sample_meta());
      for (std::uint64_t k = 0; k < 3; ++k)
        write_child_frame(writer, sim, k);
      writer.flush();
      // SIGKILL arrives from a timer at an arbitrary point inside the unflushed writes.
      std::signal(SIGALRM, raise_sigkill);
      itimerval timer{};
      timer.it_value.tv_usec = 50000;
      setitimer(ITIMER_REAL, &timer, nullptr);
      for (std::uint64_t k = 3; k < 1000000; ++k)
        write_child_frame(writer, sim, k);
    } catch (...) {
      child_exit(2);
    }
    child_exit(3); // the kill never came
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exit code " << WEXITSTATUS(status);
  ASSERT_EQ(WTERMSIG(status), SIGKILL);
  expect_intact_child_frames(path, sim, 3);
  EXPECT_EQ(pm::RunReader(path).frames().size(), 3u); // nothing unflushed became visible
}

TEST_F(RunFile, SigkillFromOutsideAtRandomMomentsLeavesReadableFile) {
  pm::Simulation sim = breaking_sim();
  for (int trial = 0; trial < 4; ++trial) {
    const std::string path = file("trial" + std::to_string(trial) + ".h5");
    const std::uint32_t wanted = 3u * std::uint32_t(trial + 2);
    int pipe_fds[2];
    ASSERT_EQ(pipe(pipe_fds), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(pipe_fds[0]);
      try {
        pm::RunWriter writer(path, sim, sample_meta());
        for (std::uint64_t k = 0; k < 1000000; ++k) {
          write_child_frame(writer, sim, k);
          // After `wanted` flushed frames the child goes on writing frames it never flushes,
          // and the kill lands among those writes at a random moment. (A kill during a flush
          // itself can leave the last frame group half-written: HDF5 has no atomic flush
          // outside SWMR mode; doc/output.md.)
          if (k % 3 == 2 && k < wanted) {
            writer.flush();
            const std::uint32_t flushed = std::uint32_t(k + 1);
            if (write(pipe_fds[1], &flushed, sizeof flushed) != sizeof flushed)
              child_exit(4);
          }
        }
      } catch (...) {
        child_exit(2);
      }
      child_exit(3);
    }
    close(pipe_fds[1]);
    std::uint32_t flushed = 0;
    while (flushed < wanted && read(pipe_fds[0], &flushed, sizeof flushed) == sizeof flushed) {
    }
    kill(pid, SIGKILL);
    close(pipe_fds[0]);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "child exit code " << WEXITSTATUS(status);
    ASSERT_GE(flushed, wanted);
    expect_intact_child_frames(path, sim, flushed);
    EXPECT_EQ(pm::RunReader(path).frames().size() % 3, 0u); // only whole flushes are visible
  }
}

// Flushing after every frame, so most of the child's time is spent inside H5Fflush, and
// killed after a random delay: every file that opens lists only frames that read whole (an
// incomplete newest frame is left out by the reader) with the series rows and break events
// of the frames before them; a file whose /frames group was itself half flushed is refused
// with an OutputError (the known gap below), never misread.
TEST_F(RunFile, SigkillAtRandomMomentsIncludingInsideFlushesLeavesReadableFile) {
  pm::Simulation sim = breaking_sim();
  std::srand(20261212);
  int dropped = 0, unreadable = 0;
  for (int trial = 0; trial < 16; ++trial) {
    const std::string path = file("flushkill" + std::to_string(trial) + ".h5");
    int pipe_fds[2];
    ASSERT_EQ(pipe(pipe_fds), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(pipe_fds[0]);
      try {
        pm::RunWriter writer(path, sim, sample_meta());
        for (std::uint64_t k = 0; k < 1000000; ++k) {
          write_child_frame(writer, sim, k);
          writer.flush();
          if (k == 0 && write(pipe_fds[1], "x", 1) != 1)
            child_exit(4);
        }
      } catch (...) {
        child_exit(2);
      }
      child_exit(3);
    }
    close(pipe_fds[1]);
    char c = 0;
    ASSERT_EQ(read(pipe_fds[0], &c, 1), 1); // the first frame is flushed
    close(pipe_fds[0]);
    usleep(useconds_t(1000 + std::rand() % 40000));
    kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "child exit code " << WEXITSTATUS(status);
    // HDF5 (without SWMR) is not crash-consistent inside a flush: rarely (about 1 kill in
    // 100 here) the kill lands while the /frames group's own metadata is half written, and
    // the file cannot be listed. The reader must then refuse it with an OutputError naming
    // it, never crash or misread; every file it does open holds intact frames
    // (doc/robustness.md, "Kill safety").
    try {
      pm::RunReader probe(path);
      (void)probe.frames();
    } catch (const pm::OutputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      ++unreadable;
      continue;
    }
    expect_intact_child_frames(path, sim, 1);
    dropped += pm::RunReader(path).dropped_incomplete_frame() ? 1 : 0;
  }
  std::printf("kills inside or between flushes: 16, newest frame dropped as incomplete: %d, "
              "file refused (kill inside the group's metadata flush): %d\n",
              dropped, unreadable);
}

TEST_F(RunFile, RefusesToOverwriteAnExistingRun) {
  pm::Simulation sim = breaking_sim();
  const std::string path = file("run.h5");
  {
    pm::RunWriter writer(path, sim, sample_meta());
    writer.write_frame(sim);
  }
  const std::string before = read_text(path);
  try {
    pm::RunWriter again(path, sim, sample_meta());
    FAIL() << "overwrote an existing run";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("overwrite"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_text(path), before);
  EXPECT_EQ(pm::RunReader(path).frames().size(), 1u);

  // A stray sidecar also marks the name as taken.
  std::ofstream(file("other_series.csv")) << "t\n";
  EXPECT_THROW(pm::RunWriter(file("other.h5"), sim, sample_meta()), std::runtime_error);
  EXPECT_FALSE(fs::exists(file("other.h5")));

  pm::RunMetadata meta = sample_meta();
  meta.overwrite = true;
  { pm::RunWriter replaced(path, sim, meta); }
  EXPECT_EQ(pm::RunReader(path).frames().size(), 0u);
}

TEST_F(RunFile, UnwritableLocationThrowsNamingThePath) {
  pm::Simulation sim = breaking_sim();
  const std::string missing = file("no/such/dir/run.h5");
  try {
    pm::RunWriter writer(missing, sim, sample_meta());
    FAIL() << "created a file in a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  if (geteuid() != 0) { // root ignores directory permissions
    const std::string locked = file("locked");
    fs::create_directory(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    const std::string path = locked + "/run.h5";
    try {
      pm::RunWriter writer(path, sim, sample_meta());
      FAIL() << "created a file in a read-only directory";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST_F(RunFile, FullDiskThrowsInsteadOfCrashing) {
  // RLIMIT_FSIZE makes writes past 256 kB fail with EFBIG, like a full disk; in a child so
  // the limit does not leak into other tests.
  pm::Simulation sim = breaking_sim();
  const std::string path = file("full.h5");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit{256 * 1024, 256 * 1024};
    if (setrlimit(RLIMIT_FSIZE, &limit) != 0)
      child_exit(5);
    try {
      pm::RunWriter writer(path, sim, sample_meta());
      for (int k = 0; k < 1000; ++k) {
        writer.write_frame(sim);
        writer.flush();
      }
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      child_exit(what.find(path) != std::string::npos ? 0 : 6);
    } catch (...) {
      child_exit(7);
    }
    child_exit(8); // never failed
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "child died by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

// Malformed files: a good run edited with the raw HDF5 API.
class MalformedRunFile : public RunFile {
protected:
  void SetUp() override {
    RunFile::SetUp();
    pm::Simulation sim = breaking_sim();
    good_ = file("good.h5");
    pm::RunWriter writer(good_, sim, sample_meta());
    writer.write_frame(sim);
    writer.append_series({1, 2, 3, 4});
    writer.close();
    n_ = sim.state().particles.size();
  }
  // A copy of the good file with `edit` applied to it.
  std::string edited(const std::string& name, const std::function<void(hid_t)>& edit) {
    const std::string path = file(name);
    fs::copy_file(good_, path);
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    EXPECT_GE(f, 0);
    edit(f);
    H5Fclose(f);
    return path;
  }
  static void replace(hid_t f, const char* dataset, hid_t type, std::vector<hsize_t> dims,
                      const void* data) {
    H5Ldelete(f, dataset, H5P_DEFAULT);
    const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    const hid_t d = H5Dcreate2(f, dataset, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (data)
      H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(d);
    H5Sclose(space);
  }
  // Runs every reader entry point; expects a runtime_error naming the file and `object`.
  static void expect_rejected(const std::string& path, const std::string& object) {
    try {
      pm::RunReader reader(path);
      (void)reader.meta();
      (void)reader.lattice();
      for (std::size_t k = 0; k < reader.frames().size(); ++k)
        (void)reader.frame(k);
      (void)reader.break_events();
      (void)reader.series();
      ADD_FAILURE() << "accepted a file with a malformed " << object;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(object), std::string::npos) << e.what();
    }
  }
  std::string good_;
  std::size_t n_ = 0;
};

TEST_F(MalformedRunFile, GoodFileIsAccepted) {
  pm::RunReader reader(good_);
  EXPECT_EQ(reader.lattice().particle_count, n_);
  EXPECT_EQ(reader.frame(0).damage.size(), n_);
  EXPECT_EQ(reader.series().rows, 1u);
}

TEST_F(MalformedRunFile, EachDefectIsReported) {
  std::vector<double> wide(n_ * 4, 0.0);
  expect_rejected(
      edited("wide.h5",
             [&](hid_t f) {
               replace(f, "/lattice/positions", H5T_NATIVE_DOUBLE, {hsize_t(n_), 4}, wide.data());
             }),
      "positions");
  const std::uint32_t bad_bond[3] = {0, std::uint32_t(n_), 1};
  expect_rejected(edited("bond.h5",
                         [&](hid_t f) {
                           replace(f, "/lattice/bonds", H5T_NATIVE_UINT32, {1, 3}, bad_bond);
                         }),
                  "bonds");
  std::vector<double> short_damage(n_ - 1, 0.0);
  expect_rejected(edited("damage.h5",
                         [&](hid_t f) {
                           replace(f, "/frames/000000/damage", H5T_NATIVE_DOUBLE, {hsize_t(n_ - 1)},
                                   short_damage.data());
                         }),
                  "damage");
  std::vector<double> float_phase(n_, 0.0);
  expect_rejected(edited("phase.h5",
                         [&](hid_t f) {
                           replace(f, "/lattice/phase", H5T_NATIVE_DOUBLE, {hsize_t(n_)},
                                   float_phase.data());
                         }),
                  "phase");
  std::vector<std::uint8_t> big_phase(n_, 9);
  expect_rejected(edited("phase_index.h5",
                         [&](hid_t f) {
                           replace(f, "/lattice/phase", H5T_NATIVE_UINT8, {hsize_t(n_)},
                                   big_phase.data());
                         }),
                  "phase");
  // Sizes are never trusted: a dataset claiming 10^12 rows is refused before allocating.
  expect_rejected(
      edited("huge.h5",
             [&](hid_t f) {
               replace(f, "/series/values", H5T_NATIVE_DOUBLE, {hsize_t(1e12), 4}, nullptr);
             }),
      "/series/values");
  const double one = 1.0;
  expect_rejected(
      edited("breaks.h5",
             [&](hid_t f) { replace(f, "/breaks/stretch", H5T_NATIVE_DOUBLE, {1}, &one); }),
      "stretch");
  expect_rejected(edited("frame_name.h5",
                         [&](hid_t f) {
                           H5Lmove(f, "/frames/000000", f, "/frames/latest", H5P_DEFAULT,
                                   H5P_DEFAULT);
                         }),
                  "/frames");
  expect_rejected(edited("no_lattice.h5",
                         [&](hid_t f) { H5Ldelete(f, "/lattice/bond_classes/G", H5P_DEFAULT); }),
                  "G");
  expect_rejected(edited("vlen.h5",
                         [&](hid_t f) {
                           H5Ldelete(f, "/meta/case_toml", H5P_DEFAULT);
                           const hid_t type = H5Tcopy(H5T_C_S1);
                           H5Tset_size(type, H5T_VARIABLE);
                           const hid_t space = H5Screate(H5S_SCALAR);
                           const hid_t d = H5Dcreate2(f, "/meta/case_toml", type, space,
                                                      H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
                           const char* text = "x";
                           H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text);
                           H5Dclose(d);
                           H5Sclose(space);
                           H5Tclose(type);
                         }),
                  "case_toml");
}

TEST_F(MalformedRunFile, CellDatasetsAreValidated) {
  std::vector<std::uint32_t> shuffled(n_);
  for (std::size_t i = 0; i < n_; ++i)
    shuffled[i] = std::uint32_t(n_ - 1 - i);
  expect_rejected(edited("vertices.h5",
                         [&](hid_t f) {
                           replace(f, "/lattice/vertex_cells", H5T_NATIVE_UINT32, {hsize_t(n_)},
                                   shuffled.data());
                         }),
                  "vertex_cells");
  const std::uint32_t outside[2] = {0, std::uint32_t(n_)};
  expect_rejected(
      edited("intact.h5",
             [&](hid_t f) {
               replace(f, "/frames/000000/intact_bonds", H5T_NATIVE_UINT32, {1, 2}, outside);
             }),
      "intact_bonds");
  const std::uint32_t three[3] = {0, 1, 1};
  expect_rejected(
      edited("intact_wide.h5",
             [&](hid_t f) {
               replace(f, "/frames/000000/intact_bonds", H5T_NATIVE_UINT32, {1, 3}, three);
             }),
      "intact_bonds");
  {
    // A newest frame missing a dataset is what a kill inside a flush can leave: the reader
    // leaves it out instead of refusing the file (an earlier frame would be refused). A killed
    // run never wrote /meta's "complete" mark; in a run that was closed, it is damage.
    expect_rejected(
        edited("no_intact_closed.h5",
               [&](hid_t f) { H5Ldelete(f, "/frames/000000/intact_bonds", H5P_DEFAULT); }),
        "intact_bonds");
    const std::string path = edited("no_intact.h5", [&](hid_t f) {
      H5Ldelete(f, "/frames/000000/intact_bonds", H5P_DEFAULT);
      H5Adelete_by_name(f, "/meta", "complete", H5P_DEFAULT);
    });
    const std::size_t frames_before = pm::RunReader(good_).frames().size();
    pm::RunReader reader(path);
    EXPECT_TRUE(reader.dropped_incomplete_frame());
    EXPECT_EQ(reader.frames().size() + 1, frames_before);
  }
  auto set_version = [](hid_t f, int version) {
    const hid_t meta = H5Gopen2(f, "/meta", H5P_DEFAULT);
    const hid_t attr = H5Aopen(meta, "format_version", H5P_DEFAULT);
    H5Awrite(attr, H5T_NATIVE_INT, &version);
    H5Aclose(attr);
    H5Gclose(meta);
  };
  expect_rejected(edited("future.h5", [&](hid_t f) { set_version(f, 4); }),
                  "unsupported run file format version 4");
}

// Version 1 files (before the XDMF cells) lack vertex_cells and intact_bonds; still readable.
TEST_F(MalformedRunFile, Version1FilesAreStillRead) {
  const std::string v1 = edited("v1.h5", [&](hid_t f) {
    H5Ldelete(f, "/lattice/vertex_cells", H5P_DEFAULT);
    H5Ldelete(f, "/frames/000000/intact_bonds", H5P_DEFAULT);
    const hid_t meta = H5Gopen2(f, "/meta", H5P_DEFAULT);
    const hid_t attr = H5Aopen(meta, "format_version", H5P_DEFAULT);
    const int version = 1;
    H5Awrite(attr, H5T_NATIVE_INT, &version);
    H5Aclose(attr);
    H5Gclose(meta);
  });
  pm::RunReader reader(v1);
  EXPECT_EQ(reader.format_version(), 1);
  EXPECT_EQ(reader.lattice().particle_count, n_);
  const pm::FrameRecord frame = reader.frame(0);
  EXPECT_EQ(frame.damage.size(), n_);
  EXPECT_TRUE(frame.intact_bonds.empty());
}

TEST_F(MalformedRunFile, NonRunFilesAreReported) {
  const std::string text = file("text.h5");
  std::ofstream(text) << "not hdf5\n";
  expect_rejected(text, "not an HDF5 file");
  const std::string truncated = file("truncated.h5");
  const std::string bytes = read_text(good_);
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_rejected(truncated, "");
  expect_rejected(file("absent.h5"), "");
}

TEST_F(RunFile, ReadableWithH5pyWhenAvailable) {
  std::string python;
  for (const char* candidate : {"python3", "/usr/bin/python3"})
    if (std::system((std::string(candidate) + " -c 'import h5py' >/dev/null 2>&1").c_str()) == 0) {
      python = candidate;
      break;
    }
  if (python.empty())
    GTEST_SKIP() << "no python3 with h5py";
  pm::Simulation sim = breaking_sim();
  const std::string path = file("py.h5");
  {
    pm::RunWriter writer(path, sim, sample_meta());
    writer.write_frame(sim);
    writer.append_series({1, 2, 3, 4});
  }
  const std::string script = file("check.py");
  std::ofstream(script)
      << "import sys, h5py\n"
         "f = h5py.File(sys.argv[1], 'r')\n"
         "n = f['lattice/positions'].shape[0]\n"
         "assert f['frames/000000/velocities'].shape == (n, 2)\n"
         "assert list(f['series/columns'].asstr()[:]) == ['t', 'kinetic', 'bond', 'broken']\n"
         "assert f['series/values'].shape == (1, 4)\n"
         "assert f['meta/case_path'][()].decode() == 'cases/brazilian.toml'\n"
         "assert f['frames/000000'].attrs['step'] == 0\n"
         "assert f['meta'].attrs['format_version'] == 3\n"
         "fr = f['frames/000000/fragment'][:]\n"
         "assert fr.dtype == 'uint32' and fr.shape == (n,)\n"
         "import numpy; assert (f['lattice/vertex_cells'][:] == numpy.arange(n)).all()\n"
         "b = f['frames/000000/intact_bonds'][:]\n"
         "assert b.dtype == 'uint32' and b.shape == (f['lattice/bonds'].shape[0], 2)\n"
         "assert (b == f['lattice/bonds'][:, :2]).all()\n";
  EXPECT_EQ(std::system((python + " " + script + " " + path).c_str()), 0);
}

} // namespace
