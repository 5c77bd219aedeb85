// Checked access to a TOML table: every read names the file, line and key on error, records
// which keys were used so that unknown keys are rejected, and writes defaults back into the
// table so that the table becomes the fully resolved case.
#pragma once

#include <functional>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "pm/errors.hpp"

namespace pm {

class TomlReader {
public:
  TomlReader(toml::table& table, std::string file, std::string where);

  bool has(const std::string& key) const { return table_->contains(key); }
  const std::string& where() const { return where_; }
  const std::string& file() const { return file_; }

  // Numbers: integers are accepted where floats are expected. `check` returns an empty
  // string if the value is acceptable, otherwise what was expected.
  using Check = std::function<std::string(double)>;
  double number(const std::string& key, const Check& check = {});
  double number_or(const std::string& key, double fallback, const Check& check = {});
  std::optional<double> optional_number(const std::string& key, const Check& check = {});
  long long integer(const std::string& key, long long lo, long long hi);
  std::optional<long long> optional_integer(const std::string& key, long long lo, long long hi);
  std::string string(const std::string& key, const std::vector<std::string>& allowed = {});
  std::string string_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& allowed = {});
  std::optional<std::string> optional_string(const std::string& key);
  bool boolean_or(const std::string& key, bool fallback);
  // A fixed-length array of numbers (size 0: any length >= 1).
  std::vector<double> numbers(const std::string& key, std::size_t size);
  std::optional<std::vector<double>> optional_numbers(const std::string& key, std::size_t size);
  std::vector<std::string> strings(const std::string& key, std::size_t size);

  TomlReader table(const std::string& key);
  std::optional<TomlReader> optional_table(const std::string& key);
  std::vector<TomlReader> tables(const std::string& key); // array of tables; may be absent
  // An array of inline tables, e.g. `of = [{...}, {...}]`.
  std::vector<TomlReader> table_array(const std::string& key);

  // For keys read through raw(): counts them as known.
  void mark_used(const std::string& key) { used_.insert(key); }
  // Rejects every key that no read asked for.
  void finish() const;

  // "file:line:col" of a key (or of this table if the key is absent).
  std::string location_of(const std::string& key) const;

  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;
  [[noreturn]] void fail_here(const std::string& message) const;
  toml::table& raw() { return *table_; }

private:
  toml::table* table_;
  std::string file_, where_;
  mutable std::set<std::string> used_;

  toml::node* node(const std::string& key);
  std::string scope() const; // "[table]" for messages
  // Throws "missing required key", or "unknown key 'X' (did you mean 'key'?)" when the table
  // holds an unasked-for key that is a likely misspelling of the missing one.
  [[noreturn]] void fail_missing(const std::string& key, const std::string& what = "key",
                                 const std::string& hint = {}) const;
  std::string location(const toml::node* n) const;
  double as_number(const std::string& key, toml::node& n, const Check& check);
};

// Common checks.
TomlReader::Check positive();
TomlReader::Check non_negative();
TomlReader::Check finite();
TomlReader::Check in_range(double lo, double hi); // lo <= v <= hi

// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);
// The closest of `candidates` to `word` if it is close enough to be a likely misspelling.
std::optional<std::string> closest_match(const std::string& word,
                                         const std::vector<std::string>& candidates);

// Parses a file; syntax errors become CaseError with file, line and column.
toml::table parse_toml_file(const std::string& path);
// The same for TOML text; `path` names it in messages.
toml::table parse_toml_text(const std::string& text, const std::string& path);

} // namespace pm
