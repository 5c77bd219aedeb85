#include "validation/calibration_output.hpp"

#include <fstream>
#include <set>

#include "pm/errors.hpp"
#include "pm/output/hdf5_support.hpp"

namespace validation {

void write_calibration_h5(const std::string& path, const std::string& kind,
                          const std::string& input_path, const std::string& input_text,
                          const std::vector<H5Group>& groups) {
  namespace h5 = pm::h5;
  h5::QuietErrors quiet;
  h5::Handle file(h5::check_id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                               path, "create the file"),
                  H5Fclose);
  {
    h5::Handle meta = h5::create_group(file.get(), "meta", path);
    h5::write_string_attribute(meta.get(), "format", "pmfrag-calibration-1", path);
    h5::write_string_attribute(meta.get(), "kind", kind, path);
    h5::write_string_attribute(meta.get(), "input", input_path, path);
    h5::write_string(meta.get(), "input_text", input_text, path);
  }
  std::set<std::string> made;
  for (const H5Group& g : groups) {
    // Parents first.
    for (std::size_t pos = g.path.find('/'); pos != std::string::npos;
         pos = g.path.find('/', pos + 1)) {
      const std::string parent = g.path.substr(0, pos);
      if (made.insert(parent).second)
        h5::create_group(file.get(), parent, path);
    }
    made.insert(g.path);
    h5::Handle grp = h5::create_group(file.get(), g.path, path);
    for (const auto& [k, v] : g.numbers)
      h5::write_scalar_attribute(grp.get(), k, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, path);
    for (const auto& [k, v] : g.strings)
      h5::write_string_attribute(grp.get(), k, v, path);
    for (const H5Data& d : g.data) {
      std::vector<hsize_t> dims(d.dims.begin(), d.dims.end());
      h5::write_dataset(grp.get(), d.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, d.values.data(),
                        path);
    }
  }
  h5::check(file.close(), path, "close the file");
}

void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& rows) {
  std::ofstream out(path);
  if (!out)
    throw pm::OutputError("cannot write " + path);
  out.precision(10);
  for (std::size_t c = 0; c < header.size(); ++c)
    out << (c ? "," : "") << header[c];
  out << '\n';
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c)
      out << (c ? "," : "") << r[c];
    out << '\n';
  }
  if (!out)
    throw pm::OutputError("error writing " + path);
}

} // namespace validation
