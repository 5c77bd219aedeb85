// The problems of one stage of reading a case (its keys, or the model built from it), each
// "file:line:col: message", collected so that `pmfrag check` reports every independent one
// in one pass and thrown together as one CaseError when the stage ends.
#pragma once

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "pm/errors.hpp"

namespace pm {

class CaseProblems {
public:
  // A line already listed (a misspelt table named by its reader and again as an unknown
  // key of its parent) is listed once.
  void add(std::string line) {
    if (std::find(lines_.begin(), lines_.end(), line) == lines_.end())
      lines_.push_back(std::move(line));
  }

  // Runs one independent part of the stage; its CaseError is recorded (false), any other
  // error propagates.
  template <class Read> bool attempt(Read&& read) {
    try {
      read();
      return true;
    } catch (const CaseError& e) {
      add(e.what());
      return false;
    }
  }

  bool empty() const { return lines_.empty(); }

  // One problem: its message as it is; several: "N problems:" and one per line.
  void throw_if_any() const {
    if (lines_.empty())
      return;
    std::string all = lines_[0];
    for (std::size_t k = 1; k < lines_.size(); ++k)
      all += "\n" + lines_[k];
    if (lines_.size() > 1)
      all = std::to_string(lines_.size()) + " problems:\n" + all;
    throw CaseError(all);
  }

private:
  std::vector<std::string> lines_;
};

} // namespace pm
