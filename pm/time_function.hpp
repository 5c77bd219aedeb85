// A scalar function of time: a constant, a piecewise-linear table, or the running integral
// of a table (a velocity obtained from an acceleration history).
#pragma once

#include <string>
#include <vector>

namespace pm {

class TimeFunction {
public:
  static TimeFunction constant(double value);
  // Piecewise linear through (t_k, y_k), t strictly increasing; constant beyond the ends.
  static TimeFunction table(std::vector<double> t, std::vector<double> y);
  // initial + integral_0^t of the table's function (exact for piecewise linear) [value * s].
  static TimeFunction integral_of(const TimeFunction& rate, double initial);

  double operator()(double t) const;
  bool is_constant() const { return kind_ == Kind::Constant; }

private:
  enum class Kind { Constant, Table, Integral };
  Kind kind_ = Kind::Constant;
  double value_ = 0.0;
  std::vector<double> t_, y_;
  std::vector<double> cumulative_; // integral up to t_k (Integral kind)
  double table_value(double t) const;
};

// Reads a two-column CSV (time [s], value) with an optional header line.
// Throws std::runtime_error naming the file and line on malformed input.
TimeFunction read_time_table_csv(const std::string& path);

} // namespace pm
