// Fuzz target: a mutated run file -> RunReader, every part of it read (meta, lattice, every
// frame, break events, series). Malformed content must be a pm::OutputError naming the file.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "fuzz_support.hpp"
#include "pm/errors.hpp"
#include "pm/output/run_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20))
    return -1;
  const std::string path = fuzz::write_scratch("run.h5", data, size);
  try {
    pm::verify_run_file(path); // every part of the file, as `pmfrag report` reads it
  } catch (const pm::Error&) {
  } catch (const std::exception& e) {
    fuzz::unexpected("fuzz_run_file", e);
  } catch (...) {
    fuzz::unexpected("fuzz_run_file");
  }
  std::remove(path.c_str());
  return 0;
}
