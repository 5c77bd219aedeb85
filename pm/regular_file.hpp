// One check for every reader of a user-given path (case and spec files, time tables,
// checkpoints, run files): a FIFO, directory or device is refused before it is opened, since
// opening a FIFO blocks until a writer appears and a device can stream without end.
#pragma once

#include <string>

namespace pm {

// Throws pm::OutputError ("<path>: <what> must be a regular file; this is a FIFO") when `path`
// exists (symlinks followed) and is not a regular file. A missing path is left to the caller,
// whose own open reports it.
void require_regular_file(const std::string& path, const std::string& what);

} // namespace pm
