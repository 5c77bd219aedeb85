// Checks for case-file errors in tests: the message names the file, the line and the key.
#pragma once

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "pm/case/case_file.hpp"
#include "pm/errors.hpp"

namespace pmtest {

// Reading `text` as "x.toml" throws a CaseError whose message names the key and the line it
// sits on (the last line of text that starts with "key =", 1-based).
inline void expect_case_error(const std::string& text, const std::string& key) {
  std::istringstream lines(text);
  std::string line;
  int at = -1;
  for (int n = 1; std::getline(lines, line); ++n)
    if (line.rfind(key + " =", 0) == 0)
      at = n;
  ASSERT_GT(at, 0) << key;
  try {
    pm::read_case_text(text, "x.toml");
    ADD_FAILURE() << "no error for " << key;
  } catch (const pm::CaseError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("x.toml:" + std::to_string(at) + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
  }
}

} // namespace pmtest
