// Checked HDF5 helpers shared by RunWriter and RunReader (see hdf5_support.hpp).
#include "hdf5_support.hpp"

#include "pm/errors.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace pm::h5 {

namespace {
// HDF5 closes every file still open from an atexit handler. A file whose flush or close failed
// (a full disk) stays in HDF5's ID table half torn down, and that exit-time close then
// segfaults after pmfrag has reported the output error (exit 4 became SIGSEGV). Our files
// are closed (or given up) by their owners, so the handler is switched off before any other
// HDF5 call: this object is constructed when the program loads.
struct NoHdf5AtExit {
  NoHdf5AtExit() { H5dont_atexit(); }
} const no_hdf5_atexit;
} // namespace

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &previous_func_, &previous_data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() {
  H5Eset_auto2(H5E_DEFAULT, previous_func_, previous_data_);
}

namespace {

herr_t collect_error(unsigned /*n*/, const H5E_error2_t* err, void* client) {
  auto* text = static_cast<std::string*>(client);
  if (text->size() > 600)
    return 0;
  if (!text->empty())
    text->append("; ");
  std::string desc = err->desc ? err->desc : "?";
  std::replace(desc.begin(), desc.end(), '\n', ' '); // HDF5 embeds ctime() output
  text->append(desc);
  return 0;
}

// The dataset's full path in the file (for messages: "/frames/000003/positions").
std::string object_path(hid_t object, const std::string& fallback) {
  char name[512];
  const ssize_t len = H5Iget_name(object, name, sizeof name);
  return len > 0 && std::size_t(len) < sizeof name ? std::string(name, std::size_t(len)) : fallback;
}

// A chunk whose filter mask skips the checksum would be read unchecked: refuse it. (The mask
// lives in the chunk index, which HDF5's 1.8 format does not checksum.)
void check_chunk_masks(hid_t dset, const DatasetInfo& info, const std::string& file,
                       const std::string& path) {
  Handle dcpl(check_id(H5Dget_create_plist(dset), file, "cannot read the layout of " + path),
              H5Pclose);
  const int rank = int(info.dims.size());
  if (rank == 0 || H5Pget_layout(dcpl.get()) != H5D_CHUNKED)
    return;
  std::vector<hsize_t> chunk(std::size_t(rank), 0), offset(std::size_t(rank), 0);
  if (H5Pget_chunk(dcpl.get(), rank, chunk.data()) != rank)
    fail(file, "dataset " + path + " has an unreadable chunk layout");
  for (hsize_t c : chunk)
    if (c == 0)
      throw OutputError(file + ": dataset " + path + " has a zero chunk size");
  while (true) {
    unsigned mask = 0;
    haddr_t address = HADDR_UNDEF;
    hsize_t size = 0;
    check(H5Dget_chunk_info_by_coord(dset, offset.data(), &mask, &address, &size), file,
          "cannot read the chunk index of " + path + " (the file is damaged)");
    if (mask != 0)
      throw OutputError(file + ": dataset " + path +
                        " is damaged: a chunk is marked as stored without its checksum");
    int d = rank - 1; // next chunk, last axis fastest
    while (d >= 0 && (offset[std::size_t(d)] += chunk[std::size_t(d)]) >= info.dims[std::size_t(d)])
      offset[std::size_t(d--)] = 0;
    if (d < 0)
      return;
  }
}

// H5Dread of the whole dataset; a checksum mismatch is reported as damage, naming the dataset.
void read_all(hid_t dset, hid_t memory_type, void* buffer, const DatasetInfo& info,
              const std::string& file, const std::string& name) {
  const std::string path = object_path(dset, name);
  if (info.checksummed)
    check_chunk_masks(dset, info, file, path);
  if (H5Dread(dset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer) < 0)
    fail(file, info.checksummed
                   ? "dataset " + path +
                         " is damaged: its data fails its Fletcher32 checksum or its chunk index"
                   : "cannot read dataset " + path);
}

// Upper bound on the bytes a dataset may decode to: its storage cannot exceed the file, and
// a filtered (compressed) dataset expands by at most deflate's ~1032:1.
std::size_t plausible_bytes(hid_t object, int filters) {
  Handle file_id(H5Iget_file_id(object), H5Fclose);
  hsize_t size = 0;
  if (!file_id.valid() || H5Fget_filesize(file_id.get(), &size) < 0)
    return 0;
  const hsize_t factor = filters > 0 ? 1032 : 1;
  const hsize_t cap = std::numeric_limits<std::size_t>::max() / factor;
  return size > cap ? std::numeric_limits<std::size_t>::max() : std::size_t(size * factor);
}

void check_bytes(hid_t object, const DatasetInfo& info, std::size_t element_size,
                 const std::string& file, const std::string& object_name) {
  const std::size_t n = info.elements();
  if (element_size != 0 && n > std::numeric_limits<std::size_t>::max() / element_size)
    throw OutputError(file + ": dataset " + object_name + " has an impossible size");
  if (n * element_size > plausible_bytes(object, info.filters))
    throw OutputError(file + ": dataset " + object_name + " claims " + std::to_string(n) +
                      " elements, more than the file can hold");
}

template <class T> hid_t native_type() {
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return H5T_NATIVE_UINT8;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return H5T_NATIVE_UINT32;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return H5T_NATIVE_UINT64;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return H5T_NATIVE_INT32;
  else
    static_assert(sizeof(T) == 0, "unsupported element type");
}

Handle string_type(std::size_t size, const std::string& file) {
  Handle type(check_id(H5Tcopy(H5T_C_S1), file, "cannot create a string type"), H5Tclose);
  check(H5Tset_size(type.get(), std::max<std::size_t>(size, 1)), file, "cannot size a string type");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), file, "cannot set string padding");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), file, "cannot set string encoding");
  return type;
}

std::string strip_padding(const char* data, std::size_t size) {
  std::size_t len = 0;
  while (len < size && data[len] != '\0')
    ++len;
  return std::string(data, len);
}

// Validates an attribute as a single element of `expected` class and opens it.
Handle open_scalar_attribute(hid_t object, const std::string& name, H5T_class_t expected,
                             const std::string& file, const std::string& object_name) {
  const std::string what = "attribute " + name + " of " + object_name;
  const htri_t exists = H5Aexists(object, name.c_str());
  if (exists <= 0)
    fail(file, "missing " + what);
  Handle attr(check_id(H5Aopen(object, name.c_str(), H5P_DEFAULT), file, "cannot open " + what),
              H5Aclose);
  Handle space(check_id(H5Aget_space(attr.get()), file, "cannot read the shape of " + what),
               H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    throw OutputError(file + ": " + what + " is not a single value");
  Handle type(check_id(H5Aget_type(attr.get()), file, "cannot read the type of " + what), H5Tclose);
  if (H5Tget_class(type.get()) != expected)
    throw OutputError(file + ": " + what + " has the wrong type");
  return attr;
}

} // namespace

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : bytes)
    h = (h ^ std::uint8_t(c)) * 1099511628211ull;
  return h;
}

std::string take_error_stack() {
  std::string text;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &text);
  H5Eclear2(H5E_DEFAULT);
  return text;
}

void fail(const std::string& file, const std::string& what) {
  const std::string stack = take_error_stack();
  throw OutputError(file + ": " + what + (stack.empty() ? "" : " (HDF5: " + stack + ")"));
}

hid_t check_id(hid_t id, const std::string& file, const std::string& what) {
  if (id < 0)
    fail(file, what);
  return id;
}

void check(herr_t status, const std::string& file, const std::string& what) {
  if (status < 0)
    fail(file, what);
}

Handle create_group(hid_t parent, const std::string& name, const std::string& file) {
  return Handle(check_id(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                         file, "cannot create group " + name),
                H5Gclose);
}

void write_dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t memory_type,
                   const std::vector<hsize_t>& dims, const void* data, const std::string& file,
                   hid_t dcpl) {
  Handle space(check_id(dims.empty() ? H5Screate(H5S_SCALAR)
                                     : H5Screate_simple(int(dims.size()), dims.data(), nullptr),
                        file, "cannot create the dataspace of " + name),
               H5Sclose);
  std::size_t n = 1;
  for (hsize_t d : dims)
    n *= std::size_t(d);
  // Every non-empty array carries HDF5's Fletcher32 checksum, which needs a chunked layout:
  // one chunk for the whole array up to kChecksumChunkBytes, then chunks of whole rows. A
  // damaged chunk then fails to read instead of reading as wrong numbers.
  Handle checked;
  if (!dims.empty() && n > 0) {
    checked = Handle(check_id(dcpl == H5P_DEFAULT ? H5Pcreate(H5P_DATASET_CREATE) : H5Pcopy(dcpl),
                              file, "cannot create a property list"),
                     H5Pclose);
    std::vector<hsize_t> chunk = dims;
    const std::size_t row_bytes =
        n / std::size_t(dims[0]) * std::max<std::size_t>(H5Tget_size(file_type), 1);
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], kChecksumChunkBytes / row_bytes));
    check(H5Pset_chunk(checked.get(), int(chunk.size()), chunk.data()), file,
          "cannot set the chunking of " + name);
    check(H5Pset_fletcher32(checked.get()), file, "cannot set the checksum of " + name);
    dcpl = checked.get();
  }
  Handle dset(check_id(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl,
                                  H5P_DEFAULT),
                       file, "cannot create dataset " + name),
              H5Dclose);
  if (n > 0)
    check(H5Dwrite(dset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), file,
          "cannot write dataset " + name);
  check(dset.close(), file, "cannot close dataset " + name);
}

void write_string(hid_t parent, const std::string& name, const std::string& value,
                  const std::string& file) {
  Handle type = string_type(value.size(), file);
  std::vector<char> buffer(std::max<std::size_t>(value.size(), 1), '\0');
  std::memcpy(buffer.data(), value.data(), value.size());
  write_dataset(parent, name, type.get(), type.get(), {}, buffer.data(), file);
  // A scalar cannot be chunked, so it carries no Fletcher32: its hash goes into an attribute
  // (in the object header, which HDF5's 1.8 format checksums itself).
  Handle dset(
      check_id(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), file, "cannot reopen dataset " + name),
      H5Dclose);
  const std::uint64_t hash = fnv1a64(value);
  write_scalar_attribute(dset.get(), kStringHashAttribute, H5T_STD_U64LE, H5T_NATIVE_UINT64, &hash,
                         file);
}

void write_strings(hid_t parent, const std::string& name, const std::vector<std::string>& values,
                   const std::string& file) {
  std::size_t width = 1;
  for (const auto& v : values)
    width = std::max(width, v.size());
  Handle type = string_type(width, file);
  std::vector<char> buffer(std::max<std::size_t>(values.size(), 1) * width, '\0');
  for (std::size_t k = 0; k < values.size(); ++k)
    std::memcpy(buffer.data() + k * width, values[k].data(), values[k].size());
  write_dataset(parent, name, type.get(), type.get(), {hsize_t(values.size())}, buffer.data(),
                file);
}

void write_scalar_attribute(hid_t object, const std::string& name, hid_t file_type,
                            hid_t memory_type, const void* value, const std::string& file) {
  Handle space(check_id(H5Screate(H5S_SCALAR), file, "cannot create a scalar dataspace"), H5Sclose);
  Handle attr(
      check_id(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
               file, "cannot create attribute " + name),
      H5Aclose);
  check(H5Awrite(attr.get(), memory_type, value), file, "cannot write attribute " + name);
  check(attr.close(), file, "cannot close attribute " + name);
}

void write_string_attribute(hid_t object, const std::string& name, const std::string& value,
                            const std::string& file) {
  Handle type = string_type(value.size(), file);
  std::vector<char> buffer(std::max<std::size_t>(value.size(), 1), '\0');
  std::memcpy(buffer.data(), value.data(), value.size());
  write_scalar_attribute(object, name, type.get(), type.get(), buffer.data(), file);
}

std::size_t extendible_chunk_rows(hid_t file_type, std::size_t columns) {
  const std::size_t row =
      std::max<std::size_t>(H5Tget_size(file_type), 1) * std::max<std::size_t>(columns, 1);
  // >= kAlignFrom bytes (so the chunk is page aligned) and <= one page with the 4-byte sum.
  return std::max<std::size_t>(1, (kPageBytes - 4) / row);
}

Handle create_extendible(hid_t parent, const std::string& name, hid_t file_type,
                         std::size_t columns, const std::string& file) {
  const std::size_t chunk_rows = extendible_chunk_rows(file_type, columns);
  const int rank = columns == 0 ? 1 : 2;
  const hsize_t dims[2] = {0, hsize_t(columns)};
  const hsize_t max_dims[2] = {H5S_UNLIMITED, hsize_t(columns)};
  const hsize_t chunk[2] = {hsize_t(chunk_rows), hsize_t(columns)};
  Handle space(check_id(H5Screate_simple(rank, dims, max_dims), file,
                        "cannot create the dataspace of " + name),
               H5Sclose);
  Handle dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), file, "cannot create a property list"),
              H5Pclose);
  check(H5Pset_chunk(dcpl.get(), rank, chunk), file, "cannot set the chunking of " + name);
  check(H5Pset_fletcher32(dcpl.get()), file, "cannot set the checksum of " + name);
  return Handle(check_id(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                    dcpl.get(), H5P_DEFAULT),
                         file, "cannot create dataset " + name),
                H5Dclose);
}

void append_rows(hid_t dataset, hid_t memory_type, std::size_t columns, std::size_t rows,
                 const void* data, const std::string& file, const std::string& object) {
  if (rows == 0)
    return;
  const int rank = columns == 0 ? 1 : 2;
  Handle old_space(check_id(H5Dget_space(dataset), file, "cannot read the shape of " + object),
                   H5Sclose);
  hsize_t dims[2] = {0, 0};
  check(H5Sget_simple_extent_dims(old_space.get(), dims, nullptr) == rank ? 0 : -1, file,
        "unexpected rank of " + object);
  const hsize_t start[2] = {dims[0], 0};
  const hsize_t count[2] = {hsize_t(rows), hsize_t(columns)};
  dims[0] += rows;
  check(H5Dset_extent(dataset, dims), file, "cannot extend " + object);
  Handle space(check_id(H5Dget_space(dataset), file, "cannot read the shape of " + object),
               H5Sclose);
  check(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), file,
        "cannot select rows of " + object);
  Handle memory(
      check_id(H5Screate_simple(rank, count, nullptr), file, "cannot create a memory dataspace"),
      H5Sclose);
  check(H5Dwrite(dataset, memory_type, memory.get(), space.get(), H5P_DEFAULT, data), file,
        "cannot append to " + object);
}

std::size_t DatasetInfo::elements() const {
  std::size_t n = 1;
  for (hsize_t d : dims) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / d)
      return std::numeric_limits<std::size_t>::max();
    n *= std::size_t(d);
  }
  return n;
}

bool link_exists(hid_t parent, const std::string& path) {
  // Checks each prefix so that a missing intermediate group is "absent", not an error.
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, pos);
    if (!prefix.empty() && prefix != "/" && H5Lexists(parent, prefix.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (pos == std::string::npos)
      return true;
  }
}

Handle open_group(hid_t parent, const std::string& name, const std::string& file) {
  if (!link_exists(parent, name))
    throw OutputError(file + ": missing group " + name);
  H5O_info_t info;
  check(H5Oget_info_by_name(parent, name.c_str(), &info, H5P_DEFAULT), file,
        "cannot inspect " + name);
  if (info.type != H5O_TYPE_GROUP)
    throw OutputError(file + ": " + name + " is not a group");
  return Handle(
      check_id(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), file, "cannot open group " + name),
      H5Gclose);
}

Handle open_dataset(hid_t parent, const std::string& name, const std::string& file) {
  if (!link_exists(parent, name))
    throw OutputError(file + ": missing dataset " + name);
  H5O_info_t info;
  check(H5Oget_info_by_name(parent, name.c_str(), &info, H5P_DEFAULT), file,
        "cannot inspect " + name);
  if (info.type != H5O_TYPE_DATASET)
    throw OutputError(file + ": " + name + " is not a dataset");
  return Handle(
      check_id(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), file, "cannot open dataset " + name),
      H5Dclose);
}

DatasetInfo inspect(hid_t dataset, const std::string& file, const std::string& object) {
  DatasetInfo info;
  Handle space(check_id(H5Dget_space(dataset), file, "cannot read the shape of " + object),
               H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0 || rank > 8)
    fail(file, "dataset " + object + " has an unusable rank");
  info.dims.resize(std::size_t(rank));
  if (rank > 0)
    check(H5Sget_simple_extent_dims(space.get(), info.dims.data(), nullptr), file,
          "cannot read the dimensions of " + object);
  Handle type(check_id(H5Dget_type(dataset), file, "cannot read the type of " + object), H5Tclose);
  info.type_class = H5Tget_class(type.get());
  info.type_size = H5Tget_size(type.get());
  info.variable_string = info.type_class == H5T_STRING && H5Tis_variable_str(type.get()) > 0;
  Handle dcpl(check_id(H5Dget_create_plist(dataset), file, "cannot read the layout of " + object),
              H5Pclose);
  const int filters = H5Pget_nfilters(dcpl.get());
  for (int k = 0; k < filters; ++k) {
    unsigned flags = 0;
    std::size_t nvalues = 0;
    const H5Z_filter_t id =
        H5Pget_filter2(dcpl.get(), unsigned(k), &flags, &nvalues, nullptr, 0, nullptr, nullptr);
    if (id == H5Z_FILTER_FLETCHER32)
      info.checksummed = true;
    else
      ++info.filters; // may expand (compression): see plausible_bytes
  }
  return info;
}

template <class T>
std::vector<T> read_numeric(hid_t parent, const std::string& name, std::size_t rank,
                            std::vector<hsize_t>& dims, const std::string& file) {
  Handle dset = open_dataset(parent, name, file);
  const DatasetInfo info = inspect(dset.get(), file, name);
  const H5T_class_t expected = std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER;
  if (info.type_class != expected)
    throw OutputError(file + ": dataset " + name + " has the wrong element type (expected " +
                      (std::is_floating_point_v<T> ? "float" : "integer") + ")");
  if (info.dims.size() != rank)
    throw OutputError(file + ": dataset " + name + " has rank " + std::to_string(info.dims.size()) +
                      ", expected " + std::to_string(rank));
  // A number of more than 8 bytes is no type we write; HDF5 would allocate its conversion
  // buffer from the file's element size (a mutated 2 GB integer type: found by fuzzing).
  if (info.type_size == 0 || info.type_size > 8)
    throw OutputError(file + ": dataset " + name + " has " + std::to_string(info.type_size) +
                      "-byte elements, expected a number of at most 8 bytes");
  check_bytes(dset.get(), info, std::max(sizeof(T), info.type_size), file, name);
  dims = info.dims;
  std::vector<T> values(info.elements());
  if (!values.empty())
    read_all(dset.get(), native_type<T>(), values.data(), info, file, name);
  return values;
}

template std::vector<double> read_numeric<double>(hid_t, const std::string&, std::size_t,
                                                  std::vector<hsize_t>&, const std::string&);
template std::vector<std::uint8_t> read_numeric<std::uint8_t>(hid_t, const std::string&,
                                                              std::size_t, std::vector<hsize_t>&,
                                                              const std::string&);
template std::vector<std::uint32_t> read_numeric<std::uint32_t>(hid_t, const std::string&,
                                                                std::size_t, std::vector<hsize_t>&,
                                                                const std::string&);
template std::vector<std::uint64_t> read_numeric<std::uint64_t>(hid_t, const std::string&,
                                                                std::size_t, std::vector<hsize_t>&,
                                                                const std::string&);
template std::vector<std::int32_t> read_numeric<std::int32_t>(hid_t, const std::string&,
                                                              std::size_t, std::vector<hsize_t>&,
                                                              const std::string&);

namespace {

// Reads a fixed-length string dataset of the given rank (0 or 1) as raw padded bytes.
std::vector<char> read_fixed_strings(hid_t parent, const std::string& name, std::size_t rank,
                                     std::size_t& count, std::size_t& width,
                                     const std::string& file) {
  Handle dset = open_dataset(parent, name, file);
  const DatasetInfo info = inspect(dset.get(), file, name);
  if (info.type_class != H5T_STRING || info.variable_string)
    throw OutputError(file + ": dataset " + name + " is not a fixed-length string");
  if (info.dims.size() != rank)
    throw OutputError(file + ": dataset " + name + " has rank " + std::to_string(info.dims.size()) +
                      ", expected " + std::to_string(rank));
  width = info.type_size;
  count = info.elements();
  if (width == 0)
    throw OutputError(file + ": dataset " + name + " has zero-width strings");
  check_bytes(dset.get(), info, width, file, name);
  std::vector<char> buffer(count * width, '\0');
  if (!buffer.empty()) {
    Handle type(check_id(H5Dget_type(dset.get()), file, "cannot read the type of " + name),
                H5Tclose);
    read_all(dset.get(), type.get(), buffer.data(), info, file, name);
  }
  if (rank == 0 && H5Aexists(dset.get(), kStringHashAttribute) > 0) {
    const std::string path = object_path(dset.get(), name);
    const std::uint64_t stored =
        read_uint64_attribute(dset.get(), kStringHashAttribute, file, path);
    if (stored != fnv1a64(strip_padding(buffer.data(), buffer.size())))
      throw OutputError(file + ": dataset " + path +
                        " is damaged: its text does not match its stored hash");
  }
  return buffer;
}

} // namespace

std::string read_string(hid_t parent, const std::string& name, const std::string& file) {
  std::size_t count = 0, width = 0;
  const std::vector<char> buffer = read_fixed_strings(parent, name, 0, count, width, file);
  return strip_padding(buffer.data(), buffer.size());
}

std::vector<std::string> read_strings(hid_t parent, const std::string& name,
                                      const std::string& file) {
  std::size_t count = 0, width = 0;
  const std::vector<char> buffer = read_fixed_strings(parent, name, 1, count, width, file);
  std::vector<std::string> values;
  values.reserve(count);
  for (std::size_t k = 0; k < count; ++k)
    values.push_back(strip_padding(buffer.data() + k * width, width));
  return values;
}

double read_double_attribute(hid_t object, const std::string& name, const std::string& file,
                             const std::string& object_name) {
  Handle attr = open_scalar_attribute(object, name, H5T_FLOAT, file, object_name);
  double value = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value), file,
        "cannot read attribute " + name + " of " + object_name);
  return value;
}

std::uint64_t read_uint64_attribute(hid_t object, const std::string& name, const std::string& file,
                                    const std::string& object_name) {
  Handle attr = open_scalar_attribute(object, name, H5T_INTEGER, file, object_name);
  std::uint64_t value = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_UINT64, &value), file,
        "cannot read attribute " + name + " of " + object_name);
  return value;
}

std::string read_string_attribute(hid_t object, const std::string& name, const std::string& file,
                                  const std::string& object_name) {
  Handle attr = open_scalar_attribute(object, name, H5T_STRING, file, object_name);
  Handle type(check_id(H5Aget_type(attr.get()), file, "cannot read an attribute type"), H5Tclose);
  if (H5Tis_variable_str(type.get()) != 0)
    throw OutputError(file + ": attribute " + name + " of " + object_name +
                      " is not a fixed-length string");
  const std::size_t width = H5Tget_size(type.get());
  if (width == 0 || width > (1u << 16))
    throw OutputError(file + ": attribute " + name + " of " + object_name +
                      " has an implausible size");
  std::vector<char> buffer(width, '\0');
  check(H5Aread(attr.get(), type.get(), buffer.data()), file,
        "cannot read attribute " + name + " of " + object_name);
  return strip_padding(buffer.data(), buffer.size());
}

namespace {
herr_t collect_link(hid_t /*group*/, const char* name, const H5L_info_t* /*info*/, void* client) {
  try {
    static_cast<std::vector<std::string>*>(client)->emplace_back(name);
    return 0;
  } catch (...) {
    return -1; // exceptions must not cross the C library
  }
}
} // namespace

std::vector<std::string> list_links(hid_t group, const std::string& file,
                                    const std::string& object) {
  std::vector<std::string> names;
  hsize_t index = 0;
  check(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &index, collect_link, &names), file,
        "cannot list the members of " + object);
  return names;
}

} // namespace pm::h5
