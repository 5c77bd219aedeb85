// Inputs the fuzz targets (fuzz/, doc/robustness.md) found, and the related file-kind
// defects: each must now fail as a pm::Error naming the problem, fast, without allocating
// more than the file justifies.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/stat.h>

#include "open/open_case.hpp"
#include "pm/case/case_file.hpp"
#include "pm/errors.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "pm/run/run_plan.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kData = PMFRAG_TEST_DATA_DIR;
const fs::path kOut = fs::path(PMFRAG_TEST_OUT_DIR) / "fuzz_regression_tests";

template <class E, class F> std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no " << typeid(E).name() << " thrown";
  return {};
}

// fuzz_checkpoint: one flipped bit made an integer dataset's element 1.9 GB wide; HDF5 then
// allocated a conversion buffer of that size inside H5Dread (an out-of-memory abort).
TEST(FuzzRegressions, CheckpointWithAHugeElementTypeIsAnOutputError) {
  const std::string path = kData + "/fuzz/checkpoint_huge_element_type.h5";
  const std::string m = message_of<pm::OutputError>([&] { (void)pm::read_checkpoint(path); });
  EXPECT_NE(m.find("expected a number of at most 8 bytes"), std::string::npos) << m;
  EXPECT_NE(m.find(path), std::string::npos) << m;
}

// fuzz_checkpoint: a flipped bit in an object header made HDF5's metadata cache ask for a
// 2^48-byte buffer. Outside ASan malloc refuses it and HDF5 reports the failure: an output
// error naming the file, not a crash.
TEST(FuzzRegressions, CheckpointWithACorruptObjectHeaderIsAnOutputError) {
  const std::string path = kData + "/fuzz/checkpoint_huge_object_header.h5";
  const std::string m = message_of<pm::OutputError>([&] { (void)pm::read_checkpoint(path); });
  EXPECT_NE(m.find(path), std::string::npos) << m;
}

// fuzz_checkpoint: a checkpoint (1.8 format, metadata intact) whose raw position data was
// mutated to huge values; the restart path then stepped with dynamic contacts and the cell
// list cast (x - lo) / w to long out of range (UB; UBSan float-cast-overflow). The restart
// path must end in success or a pm::Error (the guard's instability), nothing else.
TEST(FuzzRegressions, RestartFromACheckpointWithOverflowingPositionsStaysDefined) {
  const std::string path = kData + "/fuzz/checkpoint_overflowing_positions.h5";
  try {
    pm::ResumedPlan r = pm::resume_plan(path);
    for (int k = 0; k < 3; ++k)
      r.plan.simulation->step();
  } catch (const pm::Error&) {
  }
}

// The small pull case with its right-end velocity read from `csv`.
std::string case_with_table(const std::string& csv) {
  std::ifstream in(kData + "/cases/small_pull.toml");
  std::string text(std::istreambuf_iterator<char>(in), {});
  const std::string from = "vx = { t = [0.0, 1.0e-5], value = [0.0, 20.0] }";
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  return text.replace(at, from.size(), "vx = { csv = \"" + csv + "\" }");
}

// A time table that is a device, a FIFO or a directory: a case error at once, not a read of
// /dev/zero until memory runs out or a block on a FIFO nobody writes.
TEST(FuzzRegressions, TimeTableMustBeARegularFileOfBoundedSize) {
  fs::create_directories(kOut);
  const fs::path fifo = kOut / "table.fifo";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const fs::path big = kOut / "big.csv";
  {
    std::ofstream out(big);
    out << "0, 1\n";
  }
  fs::resize_file(big, (64u << 20) + 1); // sparse: no disk used
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& path :
       {std::string("/dev/zero"), fifo.string(), kOut.string(), big.string()}) {
    SCOPED_TRACE(path);
    const std::string text = case_with_table(path);
    const std::string m = message_of<pm::CaseError>(
        [&] { (void)pm::read_case_text(text, (kOut / "case.toml").string()); });
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("csv"), std::string::npos) << m; // the key, with its file:line
    EXPECT_TRUE(m.find("regular file") != std::string::npos ||
                m.find("larger than 64 MB") != std::string::npos)
        << m;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  // A real table still reads.
  const fs::path good = kOut / "good.csv";
  std::ofstream(good) << "t, v\n0, 0\n1e-5, 20\n";
  EXPECT_NO_THROW(
      (void)pm::read_case_text(case_with_table(good.string()), (kOut / "case.toml").string()));
}

} // namespace
