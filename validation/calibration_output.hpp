// The files `pmfrag calibrate` writes besides summary.json: calibration.h5 (every virtual
// test as an HDF5 group of attributes and datasets, via pm/output's checked HDF5 helpers)
// and plain CSV tables. Throw pm::OutputError naming the file.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace validation {

struct H5Data {
  std::string name;
  std::vector<unsigned long long> dims; // row-major shape
  std::vector<double> values;
};

// One HDF5 group: numeric and string attributes, double datasets. path "tests/base"
// (parents are created as needed).
struct H5Group {
  std::string path;
  std::vector<std::pair<std::string, double>> numbers;
  std::vector<std::pair<std::string, std::string>> strings;
  std::vector<H5Data> data;
};

// /meta: attributes format = "pmfrag-calibration-1", kind, input; dataset input_text.
void write_calibration_h5(const std::string& path, const std::string& kind,
                          const std::string& input_path, const std::string& input_text,
                          const std::vector<H5Group>& groups);

// A CSV file with a header row; numbers with 10 significant digits.
void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& rows);

} // namespace validation
