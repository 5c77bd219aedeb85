#include "build_info.hpp"

namespace pm {

std::string build_info() {
  std::string s = "pmfrag ";
  s += kPmfragVersion;
  s += "; revision " PMFRAG_GIT_REVISION "; build type " PMFRAG_BUILD_TYPE "; compiler ";
#if defined(__clang__)
  s += "clang " __clang_version__;
#elif defined(__GNUC__)
  s += "gcc " __VERSION__;
#endif
  s += "; flags " PMFRAG_CXX_FLAGS;
  return s;
}

} // namespace pm
