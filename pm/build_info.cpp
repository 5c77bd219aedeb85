#include "build_info.hpp"

#include "bond_forces.hpp"

namespace pm {

std::string build_info() {
  std::string s = "pmfrag ";
  s += kPmfragVersion;
  s += "; revision " PMFRAG_GIT_REVISION "; build type " PMFRAG_BUILD_TYPE
       "; compiler " PMFRAG_COMPILER "; flags " PMFRAG_CXX_FLAGS;
  s += std::string("; bond kernel ") + bond_kernel_isa();
  return s;
}

} // namespace pm
