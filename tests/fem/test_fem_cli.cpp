// The `fem` command end to end: the shipped cases and the calibration rectangle, static and
// dynamic; the VTU and HDF5 files are read back by tests/fem/check_fem_output.py (VTK, h5py).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include "fem_reference/fem_cli.hpp"
#include "pm/errors.hpp"

namespace {

namespace fs = std::filesystem;

struct Run {
  int code = 0;
  std::string out, err;
};

// A bad command line throws pm::UsageError (apps/pmfrag.cpp prints it with the pointer to
// `pmfrag fem --help`); here it becomes its exit code, as in the binary.
Run run(std::vector<std::string> args) {
  std::ostringstream out, err;
  Run r;
  try {
    r.code = fem::run_fem_command(args, out, err);
  } catch (const pm::UsageError& e) {
    r.code = e.exit_code();
    err << e.what() << "\n";
  }
  r.out = out.str();
  r.err = err.str();
  return r;
}

std::string out_dir(const std::string& name) {
  // The process id keeps concurrent test runs (other worktrees) apart.
  const auto d =
      fs::temp_directory_path() / ("pmfrag_fem_cli_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d.string();
}

// The number after `key` in text (e.g. "cells" in "..., 123 cells, ...").
long count_before(const std::string& text, const std::string& key) {
  std::smatch m;
  const std::regex re("([0-9]+) " + key);
  return std::regex_search(text, m, re) ? std::stol(m[1]) : -1;
}

// True if /usr/bin/python3 has VTK and h5py (scripts/setup.sh installs them).
bool have_python_readers() {
  static const bool ok =
      std::system("/usr/bin/python3 -c 'import vtk, h5py' > /dev/null 2>&1") == 0;
  return ok;
}

int check_output(const std::string& vtu, const std::string& h5, long cells, int dim,
                 const std::string& extra = "") {
  if (!have_python_readers()) {
    ADD_FAILURE() << "python3 with vtk and h5py is needed to read the output back";
    return -1;
  }
  const std::string cmd = "/usr/bin/python3 " PMFRAG_SOURCE_DIR "/tests/fem/check_fem_output.py " +
                          vtu + " " + h5 + " " + std::to_string(cells) + " " + std::to_string(dim) +
                          " " + extra;
  return std::system(cmd.c_str());
}

// A hex2d rectangle 0.1 x 0.04 m (t = 2 mm) with E = 50 GPa pulled by +-0.5 m/s at its ends
// for 20 us: u = +-1e-5 m, strain 2e-4, uniaxial stress 1e7 Pa, grip force 800 N.
TEST(FemCli, CalibrationRectangleStaticGivesTheUniaxialForce) {
  const std::string dir = out_dir("calib_static");
  const auto r = run({"static", PMFRAG_TEST_DATA_DIR "/fem/calibration_rect.toml", "--out", dir});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  std::printf("%s", r.out.c_str());
  EXPECT_NE(r.out.find("pmfrag fem static: case 'calibration_rect'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ignored: "), std::string::npos);
  EXPECT_NE(r.out.find("done: static"), std::string::npos);
  const long cells = count_before(r.out, "cells");
  ASSERT_GT(cells, 100);
  EXPECT_EQ(check_output(dir + "/calibration_rect_fem_static.vtu",
                         dir + "/calibration_rect_fem_static.h5", cells, 2, "right_grip 800 0.01"),
            0);
  EXPECT_EQ(check_output(dir + "/calibration_rect_fem_static.vtu",
                         dir + "/calibration_rect_fem_static.h5", cells, 2, "left_grip -800 0.01"),
            0);
}

// The same rectangle loaded by the engine's force boundary (800 N on the right grip, the left
// grip fixed in x): the fixed grip reacts with -800 N and the stress is 800 N / (0.04 m 2 mm).
TEST(FemCli, ForceBoundaryOfTheCaseIsTheFemTotalForce) {
  const std::string dir = out_dir("force_static");
  const auto r = run({"static", PMFRAG_TEST_DATA_DIR "/fem/force_rect.toml", "--out", dir});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const long cells = count_before(r.out, "cells");
  EXPECT_EQ(check_output(dir + "/force_rect_fem_static.vtu", dir + "/force_rect_fem_static.h5",
                         cells, 2, "left_grip -800 0.01"),
            0);
  EXPECT_NE(r.out.find("xx 1e+07"), std::string::npos) << r.out;
}

// Read as plane strain (E = 5 sqrt(3) k / (8 t), nu = 1/4) the lattice has the same in-plane
// uniaxial modulus E_ps / (1 - nu_ps^2) = 50 GPa: the grips carry the same 800 N.
TEST(FemCli, CalibrationRectanglePlaneStrainReadingCarriesTheSameForce) {
  const std::string dir = out_dir("calib_strain");
  const auto r = run({"static", PMFRAG_TEST_DATA_DIR "/fem/calibration_rect.toml", "--out", dir,
                      "--plane", "strain"});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("2-D plane strain"), std::string::npos) << r.out;
  const long cells = count_before(r.out, "cells");
  EXPECT_EQ(check_output(dir + "/calibration_rect_fem_static.vtu",
                         dir + "/calibration_rect_fem_static.h5", cells, 2, "right_grip 800 0.01"),
            0);
}

TEST(FemCli, CalibrationRectangleDynamicQ2) {
  const std::string dir = out_dir("calib_dynamic");
  const auto r = run({"dynamic", PMFRAG_TEST_DATA_DIR "/fem/calibration_rect.toml", "--out", dir,
                      "--degree", "2"});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find(", Q2,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("M DoF-updates/s"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/calibration_rect_fem_dynamic.pvd"));
  const long cells = count_before(r.out, "cells");
  EXPECT_EQ(check_output(dir + "/calibration_rect_fem_dynamic_0004.vtu",
                         dir + "/calibration_rect_fem_dynamic.h5", cells, 2),
            0);
}

class ShippedCase : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedCase, RunsStaticAndDynamic) {
  const std::string name = GetParam();
  const std::string path = std::string(PMFRAG_SOURCE_DIR "/cases/") + name + ".toml";
  const int dim = name.find("3d") != std::string::npos ? 3 : 2;
  for (const char* mode : {"static", "dynamic"}) {
    const std::string dir = out_dir(name + "_" + mode);
    const auto r = run({mode, path, "--out", dir});
    ASSERT_EQ(r.code, 0) << mode << "\n" << r.err << r.out;
    EXPECT_NE(r.out.find("ignored: [contacts]"), std::string::npos) << r.out;
    const long cells = count_before(r.out, "cells");
    const std::string stem = dir + "/" + name + "_fem_" + mode;
    const std::string vtu = std::string(mode) == "static" ? stem + ".vtu" : stem + "_0001.vtu";
    EXPECT_EQ(check_output(vtu, stem + ".h5", cells, dim), 0) << r.out;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, ShippedCase,
                         ::testing::Values("drop_weight_hex", "drop_weight_rect",
                                           "bcc_extension_3d", "bcc_compression_3d"));

TEST(FemCli, ErrorsFollowTheErrorModel) {
  EXPECT_EQ(run({}).code, pm::kExitUsage);
  EXPECT_EQ(run({"wobble", "x.toml"}).code, pm::kExitUsage);
  EXPECT_EQ(run({"static", "x.toml", "--degree", "3"}).code, pm::kExitUsage);
  EXPECT_EQ(run({"static", "x.toml", "--refine", "-1"}).code, pm::kExitUsage);
  const auto missing = run({"static", "/nonexistent/case.toml"});
  EXPECT_EQ(missing.code, pm::kExitCase) << missing.err;
  EXPECT_NE(missing.err.find("pmfrag fem: "), std::string::npos);
  const auto help = run({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("pmfrag fem static"), std::string::npos);
}

} // namespace
