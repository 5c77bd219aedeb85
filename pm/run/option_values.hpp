// Values of command-line options, read the same way by every subcommand (`pmfrag run`,
// `fragments`, `calibrate`, `validate`, `bridge`, `fem`): the whole text must be the value, or the
// option's UsageError (exit 1) names what was expected and what was given.
#pragma once

#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "pm/errors.hpp"

namespace pm {

// The value after args[k] (the option), advancing k past it: "--out" must be followed by one.
inline const std::string& option_value(const std::vector<std::string>& args, std::size_t& k) {
  if (k + 1 >= args.size())
    throw UsageError(args[k] + " needs a value");
  return args[++k];
}

// A finite number ("1e-5"; not "1e-5s", "nan" or "inf").
inline double option_number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(x))
    throw UsageError(option + " expects a number, got '" + text + "'");
  return x;
}

// A positive finite number (a tolerance, a size, a strain).
inline double option_positive(const std::string& option, const std::string& text) {
  const double x = option_number(option, text);
  if (!(x > 0))
    throw UsageError(option + " must be positive");
  return x;
}

// A thread count: a positive integer.
inline int option_thread_count(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || n < 1)
    throw UsageError(option + " expects a positive integer, got '" + text + "'");
  return n;
}

// A count in [0, max]: a non-negative integer ("3"; not "-1", "3.5" or "").
inline unsigned option_count(const std::string& option, const std::string& text, unsigned max) {
  std::size_t used = 0;
  unsigned long n = 0;
  try {
    n = std::stoul(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || text[0] == '-' || n > max)
    throw UsageError(option + " expects an integer from 0 to " + std::to_string(max) + ", got '" +
                     text + "'");
  return unsigned(n);
}

} // namespace pm
