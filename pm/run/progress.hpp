// A one-line terminal progress report: step, simulated time, rate, ETA, broken bonds.
#pragma once

#include <chrono>
#include <cstdint>
#include <ostream>

namespace pm {

class Progress {
public:
  Progress(std::ostream& out, std::uint64_t total_steps, bool enabled);
  // Redraws at most every 0.5 s of wall time.
  void update(std::uint64_t step, double time, std::uint64_t broken_bonds);
  void finish(std::uint64_t step, double time, std::uint64_t broken_bonds);
  double elapsed() const; // [s] of wall time

private:
  std::ostream& out_;
  std::uint64_t total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
  void draw(std::uint64_t step, double time, std::uint64_t broken_bonds);
};

} // namespace pm
