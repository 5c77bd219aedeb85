// The report record: relative checks, and summary.json as valid JSON with every field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "validation/report_record.hpp"

namespace {

TEST(ReportRecord, RelativeCheckPassesAtTheToleranceAndFailsAbove) {
  const auto ok = validation::relative_check("E", 1.004, 1.0, "Pa", 0.005);
  EXPECT_NEAR(ok.error, 0.004, 1e-12);
  EXPECT_TRUE(ok.pass);
  const auto bad = validation::relative_check("E", 0.99, 1.0, "Pa", 0.005);
  EXPECT_NEAR(bad.error, 0.01, 1e-12);
  EXPECT_FALSE(bad.pass);
  EXPECT_DOUBLE_EQ(validation::relative_error(0.25, 0.0), 0.25); // absolute at reference 0
}

TEST(ReportRecord, SummaryJsonRoundTripsAndNonFiniteStaysValid) {
  const std::filesystem::path dir = std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "report_record";
  std::filesystem::create_directories(dir);
  validation::ReportRecord r;
  r.kind = "calibration";
  r.title = "t";
  r.checks.push_back(validation::relative_check("E", 2.0, 2.0, "Pa", 0.01));
  validation::Check inf_check;
  inf_check.quantity = "ratio";
  inf_check.value = std::numeric_limits<double>::infinity();
  r.checks.push_back(inf_check);
  validation::Series s;
  s.name = "size";
  s.file = "size.csv";
  s.x = "width_r0";
  s.y = {"E_pm", "E_bridge"};
  r.series.push_back(s);
  validation::write_summary(dir.string(), r);
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json.tmp"));
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["schema"], "pmfrag-report-1");
  EXPECT_EQ(j["kind"], "calibration");
  ASSERT_EQ(j["checks"].size(), 2u);
  EXPECT_EQ(j["checks"][0]["pass"], true);
  EXPECT_EQ(j["checks"][1]["value"], "inf");
  EXPECT_EQ(j["series"][0]["y"][1], "E_bridge");
  EXPECT_FALSE(j["machine"]["cpu"].get<std::string>().empty());
}

} // namespace
