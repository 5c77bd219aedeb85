#include "progress.hpp"

#include <cstdio>
#include <string>

namespace pm {

Progress::Progress(std::ostream& out, std::uint64_t total_steps, bool enabled)
    : out_(out), total_(total_steps), enabled_(enabled), start_(std::chrono::steady_clock::now()),
      last_(start_) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(std::uint64_t step, double time, std::uint64_t broken) {
  if (!enabled_)
    return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < 0.5)
    return;
  last_ = now;
  draw(step, time, broken);
}

void Progress::draw(std::uint64_t step, double time, std::uint64_t broken) {
  const double wall = elapsed();
  const double rate = wall > 0 ? double(step) / wall : 0.0;
  const double eta = rate > 0 ? double(total_ - std::min(step, total_)) / rate : 0.0;
  const int width = 24;
  const int filled = total_ ? int(double(width) * double(step) / double(total_)) : width;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "\r[%s%s] step %llu/%llu  t = %.4e s  %.3g steps/s  ETA %.0f s  broken %llu   ",
                std::string(std::size_t(filled), '#').c_str(),
                std::string(std::size_t(width - filled), ' ').c_str(), (unsigned long long)step,
                (unsigned long long)total_, time, rate, eta, (unsigned long long)broken);
  out_ << buf << std::flush;
}

void Progress::finish(std::uint64_t step, double time, std::uint64_t broken) {
  if (!enabled_)
    return;
  draw(step, time, broken);
  out_ << "\n";
}

} // namespace pm
