#include "pm/regular_file.hpp"

#include <sys/stat.h>

#include "pm/errors.hpp"

namespace pm {

void require_regular_file(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode))
    return; // missing or unreadable: the caller's open says why
  const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                     : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                     : S_ISCHR(st.st_mode)  ? "a character device"
                     : S_ISBLK(st.st_mode)  ? "a block device"
                     : S_ISSOCK(st.st_mode) ? "a socket"
                                            : "not a regular file";
  throw OutputError(path + ": " + what + " must be a regular file; this is " + kind);
}

} // namespace pm
