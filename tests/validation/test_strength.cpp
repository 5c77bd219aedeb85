#include <gtest/gtest.h>
#include <iostream>
#include "bridge/calibration.hpp"
#include "validation/strength_test.hpp"

using namespace validation;

namespace {
bridge::LatticeMaterial rock() {
  bridge::CalibrationTarget t;
  t.E = 3e10; t.sigma_t = 1e7; t.density = 2650; t.r0 = 0.002; t.p = 7; t.q = 14;
  return bridge::calibrate(t).material;
}
}

TEST(Strength, Probe) {
  const auto m = rock();
  for (auto test : {StrengthTest::Brazilian, StrengthTest::Tension})
    for (auto o : {LoadOrientation::Across, LoadOrientation::Along}) {
      SpecimenOptions so; so.test = test; so.orientation = o; so.size_r0 = 36;
      so.name = to_string(test) + "_" + to_string(o);
      LoadingOptions L;
      StrengthResult r = run_strength_test(m, so, L, "", 1);
      std::cout << so.name << " sigma " << r.strength/1e6 << " est " << r.estimate/1e6 << " ratio " << r.reaction_ratio_at_peak
        << " mism " << r.max_reaction_mismatch << " transits " << r.transits_to_peak << " runs " << r.runs
        << " first " << r.first_break_stress/1e6 << " at " << r.first_break_x << "," << r.first_break_y << " n " << r.particles << " steps " << r.steps << " wall " << r.wall_seconds << "\n";
    }
}
