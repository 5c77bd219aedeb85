#include "fuzz_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <typeinfo>

#include <unistd.h>

namespace fuzz {

double lattice_sites_bound(const pm::CaseFile& cf) {
  const pm::SpecimenSpec& s = cf.model.specimen;
  if (!s.shape || !(s.r0 > 0))
    return 0;
  const pm::Bounds b = s.shape->bounds();
  const int dim = pm::lattice_dim(s.lattice);
  double sites = 2;
  for (int d = 0; d < dim; ++d)
    sites *= (b.hi[d] - b.lo[d]) / s.r0 + 2; // NaN or inf compares false below
  return sites;
}

std::string write_scratch(const std::string& stem, const std::uint8_t* data, std::size_t size) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string path = std::string(tmp && *tmp ? tmp : "/tmp") + "/pmfrag_fuzz_" +
                           std::to_string(getpid()) + "_" + stem;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

void unexpected(const char* target, const std::exception& e) {
  std::fprintf(stderr, "%s: an exception that is not a pm::Error escaped: %s: %s\n", target,
               typeid(e).name(), e.what());
  std::abort();
}

void unexpected(const char* target) {
  std::fprintf(stderr, "%s: a non-std exception escaped\n", target);
  std::abort();
}

} // namespace fuzz
