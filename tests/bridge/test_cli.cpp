// The `pmfrag bridge` subcommands: output, TOML fragment, exit codes.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "bridge/bridge_cli.hpp"
#include "pm/errors.hpp"

namespace {

struct CliRun {
  int code;
  std::string out, err;
};

// Runs a subcommand as apps/pmfrag.cpp does: a pm::Error becomes its exit code and message.
CliRun run(std::vector<std::string> args) {
  std::ostringstream out, err;
  int code = 0;
  try {
    code = bridge::run_bridge_command(args, out, err);
  } catch (const pm::Error& e) {
    code = e.exit_code();
    err << e.what() << "\n";
  }
  if (std::getenv("PMFRAG_SHOW_CLI"))
    std::printf("%s%s", out.str().c_str(), err.str().c_str());
  return {code, out.str(), err.str()};
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(BridgeCli, ForwardHex) {
  const CliRun r =
      run({"forward", "--lattice", "hex2d", "--pq", "7,14", "--k", "8.660254037844386e7", "--r0",
           "0.002", "--rho", "2700", "--break", "stretch=0.002"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "E (plane stress)"));
  EXPECT_TRUE(has(r.out, "5e+10")) << r.out;
  EXPECT_TRUE(has(r.out, "[[bond]]"));
  EXPECT_TRUE(has(r.out, "name = \"rock-rock\""));
  EXPECT_TRUE(has(r.out, "phases = [\"rock\", \"rock\"]"));
  EXPECT_TRUE(has(r.out, "p = 7\nq = 14\nk = 86602540.3784"));
  EXPECT_TRUE(has(r.out, "break = \"stretch\"\ncritical_stretch = 0.002"));
}

TEST(BridgeCli, ForwardBccAndNearestOnly) {
  CliRun r = run({"forward", "--lattice", "bcc3d", "--k", "1e8", "--next-k", "5e7", "--r0", "0.002",
                  "--rho", "2700"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "Zener"));
  EXPECT_TRUE(has(r.out, "[bond.next]"));
  EXPECT_TRUE(has(r.out, "Born stability: stable"));
  r = run(
      {"forward", "--lattice", "bcc3d_nearest", "--k", "1e8", "--r0", "0.002", "--rho", "2700"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "UNSTABLE")) << r.out;
  EXPECT_TRUE(has(r.out, "C' = (C11 - C12)/2 = 0"));
  EXPECT_FALSE(has(r.out, "Tensile strength"));
}

TEST(BridgeCli, InverseRoundTripsThroughTheReport) {
  const CliRun r = run({"inverse", "--lattice", "hex2d", "--E", "3e10", "--sigma-t", "1e7", "--rho",
                        "2650", "--r0", "0.002"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "break = \"stretch\""));
  EXPECT_TRUE(has(r.out, "critical_stretch = 0.000334"));
  EXPECT_TRUE(has(r.out, "well below the peak"));
  EXPECT_TRUE(has(r.out, "achieved 30000000000"));
  const CliRun b = run({"inverse", "--lattice", "bcc3d", "--E", "6e10", "--sigma-t", "3e7", "--rho",
                        "3000", "--r0", "0.002", "--nu", "0.2", "--p", "6"});
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_TRUE(has(b.out, "q = 12"));
  EXPECT_TRUE(has(b.out, "closure q = 2p"));
}

TEST(BridgeCli, TargetsThatCannotBeMetExitWith2) {
  CliRun r = run({"inverse", "--lattice", "hex2d", "--E", "3e10", "--sigma-t", "1e7", "--rho",
                  "2650", "--r0", "0.002", "--nu", "0.25"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "nu = 1/3"));
  r = run({"inverse", "--lattice", "hex2d", "--E", "3e10", "--sigma-t", "1e10", "--rho", "2650",
           "--r0", "0.002"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "exceeds the ideal strength"));
  r = run({"inverse", "--lattice", "bcc3d", "--E", "3e10", "--sigma-t", "1e7", "--rho", "2650",
           "--r0", "0.002", "--nu", "0.6"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "(0, 1/2)"));
}

// Malformed command lines exit 1 (usage), values the physics rejects and bad case files 2,
// as for every pmfrag subcommand.
TEST(BridgeCli, BadArgumentsExitWith1AndBadValuesWith2) {
  EXPECT_EQ(run({}).code, 1);             // usage error
  EXPECT_EQ(run({"frobnicate"}).code, 1); // usage error
  CliRun r = run({"forward", "--lattice", "hex2d", "--k", "1e8", "--r0", "0.002"});
  EXPECT_EQ(r.code, 1); // usage error
  EXPECT_TRUE(has(r.err, "--rho"));
  r = run(
      {"forward", "--lattice", "hex2d", "--k", "1e8", "--G", "1", "--r0", "0.002", "--rho", "1"});
  EXPECT_EQ(r.code, 1); // usage error
  EXPECT_TRUE(has(r.err, "exactly one"));
  r = run({"forward", "--lattice", "hex2d", "--k", "abc", "--r0", "0.002", "--rho", "1"});
  EXPECT_EQ(r.code, 1); // usage error
  EXPECT_TRUE(has(r.err, "--k expects a number, got 'abc'"));
  r = run({"forward", "--lattice", "square", "--k", "1", "--r0", "0.002", "--rho", "1"});
  EXPECT_EQ(r.code, 1); // usage error
  r = run({"forward", "--lattice", "hex2d", "--k", "1e8", "--r0", "0.002", "--rho", "1", "--pq",
           "14,7"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "exponents"));
  r = run({"forward", "--lattice", "hex2d", "--k", "1e8", "--r0", "0.002", "--rho", "1", "--bogus",
           "1"});
  EXPECT_EQ(r.code, 1); // usage error
  EXPECT_TRUE(has(r.err, "unknown option '--bogus'"));
  r = run({"forward", "no_such_case.toml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "no_such_case.toml"));
  EXPECT_EQ(run({"help"}).code, 0);
}

TEST(BridgeCli, ForwardOfACaseFileReportsEveryBondType) {
  const CliRun r = run({"forward", std::string(PMFRAG_SOURCE_DIR) + "/cases/drop_weight_hex.toml"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"'plate'", "'ore'", "'interface'"})
    EXPECT_TRUE(has(r.out, name)) << name;
  EXPECT_TRUE(has(r.out, "E (plane stress)                                     2e+11  Pa"))
      << r.out;
}

TEST(BridgeCli, MdMap) {
  const CliRun r = run({"md-map", "--lattice", "hex2d", "--epsilon", "1.65e-21", "--sigma",
                        "3.4e-10", "--mass", "6.63e-26", "--r0", "0.002", "--sigma-t", "1e6"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "(p, q) = (7, 13)"));
  EXPECT_TRUE(has(r.out, "q = 13"));
  EXPECT_TRUE(has(r.out, "break = \"stretch\""));
}

TEST(BridgeCli, SweepWritesCsv) {
  const std::string path = ::testing::TempDir() + "bridge_sweep.csv";
  const CliRun r = run({"sweep", "--lattice", "hex2d", "--out", path});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream f(path);
  std::string header, line;
  std::getline(f, header);
  EXPECT_TRUE(has(header, "sweep,p,q,r0_m"));
  int rows = 0, size_rows = 0;
  while (std::getline(f, line)) {
    ++rows;
    size_rows += line.rfind("size_", 0) == 0;
  }
  EXPECT_GE(rows, 20);
  EXPECT_GE(size_rows, 8);
  std::remove(path.c_str());
  EXPECT_EQ(run({"sweep", "--lattice", "bcc3d"}).code, 1); // usage error
}

} // namespace
