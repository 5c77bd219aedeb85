// Thin RAII layer over the HDF5 C API for the run writer and reader: handles, scoped
// error-printing suppression, and checked helpers that throw pm::OutputError naming the
// file, the object and what failed. Internal to pm/output (exposes <hdf5.h>).
#pragma once

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pm::h5 {

// Owns one HDF5 identifier and closes it with the matching H5?close function.
class Handle {
public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() { reset(); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = other.id_;
      closer_ = other.closer_;
      other.id_ = -1;
    }
    return *this;
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now and reports the status (the destructor ignores it).
  herr_t close() {
    herr_t status = 0;
    if (id_ >= 0 && closer_)
      status = closer_(id_);
    id_ = -1;
    return status;
  }
  void reset() noexcept { (void)close(); }
  // Forgets the id without closing it (a file whose writes failed: closing would flush).
  void abandon() noexcept { id_ = -1; }

private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// While alive, HDF5 does not print its error stack to stderr; the previous handler is
// restored afterwards, so no process-wide setting outlives a call into pm/output.
class QuietErrors {
public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

private:
  H5E_auto2_t previous_func_ = nullptr;
  void* previous_data_ = nullptr;
};

// Integrity (doc/output.md, "Checksums"): every non-empty array dataset is chunked with
// HDF5's Fletcher32 filter (a chunk holds at most this many bytes); a scalar string dataset
// carries the FNV-1a 64 hash of its text in this attribute. Readers verify both.
constexpr std::size_t kChecksumChunkBytes = std::size_t(64) << 20;
constexpr const char* kStringHashAttribute = "fnv1a64";
std::uint64_t fnv1a64(const std::string& bytes);

// The messages on HDF5's current error stack, outermost first, then clears the stack.
std::string take_error_stack();

// Throws pm::OutputError("<file>: <what> (<HDF5 error stack>)").
[[noreturn]] void fail(const std::string& file, const std::string& what);

// Checked wrappers: `file` and `object` only feed the error message.
hid_t check_id(hid_t id, const std::string& file, const std::string& what);
void check(herr_t status, const std::string& file, const std::string& what);

// Writing -----------------------------------------------------------------------------------

Handle create_group(hid_t parent, const std::string& name, const std::string& file);
// A dataset of the given shape (rank 0: scalar), written in full from `data`.
void write_dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t memory_type,
                   const std::vector<hsize_t>& dims, const void* data, const std::string& file,
                   hid_t dcpl = H5P_DEFAULT);
void write_string(hid_t parent, const std::string& name, const std::string& value,
                  const std::string& file);
// A 1-D dataset of fixed-length, NUL-padded UTF-8 strings.
void write_strings(hid_t parent, const std::string& name, const std::vector<std::string>& values,
                   const std::string& file);
void write_scalar_attribute(hid_t object, const std::string& name, hid_t file_type,
                            hid_t memory_type, const void* value, const std::string& file);
void write_string_attribute(hid_t object, const std::string& name, const std::string& value,
                            const std::string& file);

// An empty dataset of shape (0) or (0, columns) that grows along its first axis, in chunks of
// at most kPageBytes with their checksum. Appending rewrites the last chunk in place; with
// the file's page alignment (kAlignFrom) that is one page, which a kill cannot tear (the
// kernel stops a write for a fatal signal only between pages), so a flushed chunk never
// fails its checksum after a kill.
constexpr std::size_t kPageBytes = 4096;
constexpr std::size_t kAlignFrom = 1024; // objects of at least this size start on a page
std::size_t extendible_chunk_rows(hid_t file_type, std::size_t columns);
Handle create_extendible(hid_t parent, const std::string& name, hid_t file_type,
                         std::size_t columns, const std::string& file);
// Appends `rows` rows (row-major, `columns` values each; columns 0 means a 1-D dataset).
void append_rows(hid_t dataset, hid_t memory_type, std::size_t columns, std::size_t rows,
                 const void* data, const std::string& file, const std::string& object);

// Reading (every size read from the file is validated before it is used) ---------------------

struct DatasetInfo {
  std::vector<hsize_t> dims; // empty for a scalar
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t type_size = 0;
  bool variable_string = false;
  bool checksummed = false; // Fletcher32 on its chunks
  int filters = 0;          // other filters (compression)
  std::size_t elements() const;
};

bool link_exists(hid_t parent, const std::string& path);
Handle open_group(hid_t parent, const std::string& name, const std::string& file);
Handle open_dataset(hid_t parent, const std::string& name, const std::string& file);
DatasetInfo inspect(hid_t dataset, const std::string& file, const std::string& object);

// Reads a numeric dataset into T (double, uint8/32/64, int32); the file's type class (float
// or integer) and `rank` must match, dims are returned for the caller's shape checks.
// Refuses element counts the file cannot hold (bounded by the file size) before allocating.
template <class T>
std::vector<T> read_numeric(hid_t parent, const std::string& name, std::size_t rank,
                            std::vector<hsize_t>& dims, const std::string& file);
std::string read_string(hid_t parent, const std::string& name, const std::string& file);
std::vector<std::string> read_strings(hid_t parent, const std::string& name,
                                      const std::string& file);
double read_double_attribute(hid_t object, const std::string& name, const std::string& file,
                             const std::string& object_name);
std::uint64_t read_uint64_attribute(hid_t object, const std::string& name, const std::string& file,
                                    const std::string& object_name);
std::string read_string_attribute(hid_t object, const std::string& name, const std::string& file,
                                  const std::string& object_name);
// Names of the links directly under a group, in HDF5's (name) order.
std::vector<std::string> list_links(hid_t group, const std::string& file,
                                    const std::string& object);

} // namespace pm::h5
