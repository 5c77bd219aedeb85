// Golden-file regression of a small multi-phase fracture run. Regenerate after an intended
// change of results with PMFRAG_REGENERATE_GOLDEN=1 (then review the diff of the .txt).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "pm/case/case_file.hpp"
#include "pm/run/run_plan.hpp"

namespace {

const std::string kCase = std::string(PMFRAG_TEST_DATA_DIR) + "/cases/golden_impact.toml";
const std::string kGolden = std::string(PMFRAG_TEST_DATA_DIR) + "/golden/golden_impact.txt";

struct Summary {
  std::vector<std::string> events; // "step i j class"
  std::vector<double> values;      // energies and position moments
};

Summary run_case() {
  // The same plan `pmfrag run` makes: one place decides dt and the contact stiffness.
  pm::RunPlan plan = pm::make_run_plan(pm::read_case_file(kCase));
  pm::Simulation& sim = *plan.simulation;
  Summary s;
  while (sim.state().step < plan.steps) {
    sim.step();
    for (const pm::BreakEvent& e : sim.take_break_events())
      s.events.push_back(std::to_string(e.step) + " " + std::to_string(e.i) + " " +
                         std::to_string(e.j) + " " + std::to_string(int(e.bond_class)));
  }
  const pm::EnergyLedger e = sim.energy();
  const auto& p = sim.state().particles;
  double mx = 0, my = 0, mxx = 0, myy = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mx += p.x[0][i];
    my += p.x[1][i];
    mxx += p.x[0][i] * p.x[0][i];
    myy += p.x[1][i] * p.x[1][i];
  }
  s.values = {
      double(sim.state().step), e.kinetic, e.bond, e.contact, e.broken, e.work, mx, my, mxx, myy};
  return s;
}

TEST(Golden, SmallMultiPhaseImpactMatchesTheGoldenFile) {
  const Summary s = run_case();
  ASSERT_GT(s.events.size(), 10u) << "the golden case should fracture";
  if (const char* regen = std::getenv("PMFRAG_REGENERATE_GOLDEN");
      regen && std::string(regen) == "1") {
    std::ofstream out(kGolden);
    out << "# golden_impact: values (step, kinetic, bond, contact, broken, work, sum x, sum y, "
           "sum x^2, sum y^2) then break events (step i j class)\n";
    char buf[64];
    for (double v : s.values) {
      std::snprintf(buf, sizeof buf, "%.17g", v);
      out << buf << "\n";
    }
    out << "events " << s.events.size() << "\n";
    for (const auto& e : s.events)
      out << e << "\n";
    GTEST_SKIP() << "regenerated " << kGolden;
  }
  std::ifstream in(kGolden);
  ASSERT_TRUE(in) << "missing golden file " << kGolden << " (run with PMFRAG_REGENERATE_GOLDEN=1)";
  std::string line;
  std::getline(in, line); // header
  for (std::size_t k = 0; k < s.values.size(); ++k) {
    double expect = 0;
    in >> expect;
    // Same binary, same machine kind: results are reproducible to round-off.
    EXPECT_NEAR(s.values[k], expect, 1e-9 * std::abs(expect) + 1e-300) << "value " << k;
  }
  std::string word;
  std::size_t count = 0;
  in >> word >> count;
  EXPECT_EQ(s.events.size(), count);
  std::getline(in, line);
  for (std::size_t k = 0; k < std::min(count, s.events.size()); ++k) {
    std::getline(in, line);
    EXPECT_EQ(s.events[k], line) << "break event " << k;
  }
}

} // namespace
