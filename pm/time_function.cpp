#include "time_function.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pm/errors.hpp"
#include "pm/regular_file.hpp"
#include <stdexcept>

namespace pm {

TimeFunction TimeFunction::constant(double value) {
  TimeFunction f;
  f.kind_ = Kind::Constant;
  f.value_ = value;
  return f;
}

TimeFunction TimeFunction::table(std::vector<double> t, std::vector<double> y) {
  if (t.size() != y.size() || t.empty())
    throw std::invalid_argument("time table needs equally many times and values, at least one");
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1]))
      throw std::invalid_argument("time table times must increase strictly (row " +
                                  std::to_string(k + 1) + ")");
  TimeFunction f;
  f.kind_ = Kind::Table;
  f.t_ = std::move(t);
  f.y_ = std::move(y);
  return f;
}

TimeFunction TimeFunction::integral_of(const TimeFunction& rate, double initial) {
  TimeFunction f;
  f.kind_ = Kind::Integral;
  f.value_ = initial;
  if (rate.kind_ == Kind::Constant) {
    f.t_ = {0.0};
    f.y_ = {rate.value_};
  } else if (rate.kind_ == Kind::Table) {
    f.t_ = rate.t_;
    f.y_ = rate.y_;
  } else {
    throw std::invalid_argument("cannot integrate an integral time function");
  }
  // cumulative_[k] = integral from 0 to t_k; before t_0 the rate is y_0.
  f.cumulative_.resize(f.t_.size());
  f.cumulative_[0] = f.y_[0] * f.t_[0];
  for (std::size_t k = 1; k < f.t_.size(); ++k)
    f.cumulative_[k] =
        f.cumulative_[k - 1] + 0.5 * (f.y_[k] + f.y_[k - 1]) * (f.t_[k] - f.t_[k - 1]);
  return f;
}

double TimeFunction::table_value(double t) const {
  if (t <= t_.front())
    return y_.front();
  if (t >= t_.back())
    return y_.back();
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t k = std::size_t(it - t_.begin());
  const double w = (t - t_[k - 1]) / (t_[k] - t_[k - 1]);
  return y_[k - 1] + w * (y_[k] - y_[k - 1]);
}

double TimeFunction::operator()(double t) const {
  switch (kind_) {
  case Kind::Constant:
    return value_;
  case Kind::Table:
    return table_value(t);
  case Kind::Integral: {
    if (t <= t_.front())
      return value_ + y_.front() * t;
    if (t >= t_.back())
      return value_ + cumulative_.back() + y_.back() * (t - t_.back());
    const auto it = std::upper_bound(t_.begin(), t_.end(), t);
    const std::size_t k = std::size_t(it - t_.begin());
    const double yt = table_value(t);
    return value_ + cumulative_[k - 1] + 0.5 * (y_[k - 1] + yt) * (t - t_[k - 1]);
  }
  }
  return 0.0;
}

// A time table is a few thousand rows at most; 64 MB is far above any real one and keeps a
// mistyped path (/dev/zero, a FIFO, a directory, a huge file) from hanging or exhausting memory.
namespace {
constexpr std::uintmax_t kMaxTimeTableBytes = 64u << 20;
} // namespace

TimeFunction read_time_table_csv(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw std::runtime_error(path + ": cannot open time table (no such file)");
  try {
    require_regular_file(path, "a time table");
  } catch (const Error& e) {
    throw std::runtime_error(e.what()); // the caller names the csv key (a case error)
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes > kMaxTimeTableBytes)
    throw std::runtime_error(path + ": time table larger than 64 MB (" + std::to_string(bytes) +
                             " bytes)");
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + ": cannot open time table");
  std::vector<double> t, y;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#')
      continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    double a = 0, b = 0;
    std::string extra;
    if (!(ss >> a >> b)) {
      if (t.empty() && lineno == 1)
        continue; // header
      throw std::runtime_error(path + ":" + std::to_string(lineno) +
                               ": expected two numbers 'time, value'");
    }
    if (ss >> extra)
      throw std::runtime_error(path + ":" + std::to_string(lineno) +
                               ": expected two columns, found more");
    if (!std::isfinite(a) || !std::isfinite(b))
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": value is not finite");
    if (!t.empty() && !(a > t.back()))
      throw std::runtime_error(path + ":" + std::to_string(lineno) +
                               ": times must increase strictly");
    t.push_back(a);
    y.push_back(b);
  }
  if (t.empty())
    throw std::runtime_error(path + ": time table has no rows");
  return TimeFunction::table(std::move(t), std::move(y));
}

} // namespace pm
