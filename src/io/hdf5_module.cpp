// rths::h5 (rths/io/hdf5_file.hpp) on HDF5's C API, in the module librths_formats.so
// (io/formats_module.hpp): librths's own rths::h5 forwards here through the module's table. The
// module's symbols are hidden, so that these definitions and librths's never mix.
#include "rths/io/hdf5_file.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "rths/error.hpp"
#include "io/fletcher32.hpp"

namespace rths::h5 {
namespace {

/// HDF5's clean-up at exit is turned off when the module loads, before any HDF5 call (even the
/// flag macros such as H5F_ACC_RDONLY call H5open). rths closes every file it writes explicitly
/// and checks the result (close_file); when that fails (a full disk), HDF5 keeps the file half
/// closed, and its clean-up at exit tried to flush it again and crashed (H5F__close_cb from
/// H5_term_library: a segmentation fault after the error message).
[[maybe_unused]] const bool kNoCleanUpAtExit = H5dont_atexit() >= 0;

/// Turns off HDF5's printing of its error stack; rths reports errors itself.
void silence_hdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

Id check(Id id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  return id;
}

void check_status(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

}  // namespace

bool Handle::close() {
  if (id_ < 0) return true;
  herr_t status = 0;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: status = H5Fclose(id_); break;
    case H5I_GROUP: status = H5Gclose(id_); break;
    case H5I_DATASET: status = H5Dclose(id_); break;
    case H5I_DATASPACE: status = H5Sclose(id_); break;
    case H5I_DATATYPE: status = H5Tclose(id_); break;
    case H5I_ATTR: status = H5Aclose(id_); break;
    case H5I_GENPROP_LST: status = H5Pclose(id_); break;
    default: break;
  }
  id_ = -1;
  return status >= 0;
}

Handle::~Handle() { close(); }

void close_file(Handle& file, const std::filesystem::path& path) {
  if (H5Fflush(file.id(), H5F_SCOPE_GLOBAL) < 0 || !file.close()) {
    throw std::runtime_error("HDF5: writing '" + path.string() + "' failed (disk full or not writable?)");
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!synced) throw std::runtime_error("cannot flush '" + path.string() + "' to disk");
}

Handle create_file(const std::filesystem::path& path) {
  silence_hdf5();
  // The 1.10 file format checksums its metadata too (object headers and the chunk indexes), so
  // that a corrupted address cannot make one dataset read another's checksummed chunks.
  // HDF5 1.10 tools, h5py and MATLAB R2019b or later read it.
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "file access properties"));
  check_status(H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V110, H5F_LIBVER_V110), "format bounds");
  const Id id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id());
  if (id < 0) throw std::runtime_error("cannot create HDF5 file '" + path.string() + "'");
  return Handle(id);
}

namespace {

/// Opens an existing file with H5Fopen's `flags`; InputError naming the path (and `purpose`).
Handle open_existing_file(const std::filesystem::path& path, unsigned flags, const std::string& purpose) {
  silence_hdf5();
  const Id id = H5Fopen(path.c_str(), flags, H5P_DEFAULT);
  if (id < 0) throw InputError("cannot open '" + path.string() + "' as an HDF5 file" + purpose);
  return Handle(id);
}

}  // namespace

Handle open_file_read(const std::filesystem::path& path) { return open_existing_file(path, H5F_ACC_RDONLY, ""); }

Handle create_group(Id parent, const std::string& name) {
  return Handle(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "creating group '" + name + "'"));
}

namespace {

/// Deflate level of every dataset (zlib's 1-9), recorded in its filter pipeline, and the zlib
/// strategy rths compresses with: run-length matches only (Z_RLE). On shuffled doubles, whose
/// sign-and-exponent bytes repeat and whose low mantissa bytes are noise, it compressed the kept
/// histories 3x as fast as level 4's default strategy (225 against 73 MB/s a thread) to files
/// 4 % larger (ratio 1.53 against 1.59); any inflate, HDF5's filter included, reads it.
constexpr unsigned kDeflateLevel = 1;
constexpr int kDeflateStrategy = Z_RLE;

// The datasets' bytes are handed to HDF5 as they are in memory, in the file types' order.
static_assert(std::endian::native == std::endian::little, "rths writes little-endian HDF5 types from memory");

/// One thread's filter pipeline for the chunks write_dataset writes — Fletcher-32, shuffle,
/// deflate — done as HDF5 1.10's filters do: the checksum of the chunk appended little-endian;
/// shuffle over the chunk and its checksum, byte j of element e to position j·m + e (m = the
/// bytes' whole elements; trailing bytes copied); deflate (a zlib stream, as HDF5's filter
/// writes and reads) at the dataset's level with kDeflateStrategy, except the shuffled planes of
/// noise (is_noise), which the stream stores. Its buffers and zlib state are reused from chunk to chunk (a fresh zlib state per
/// chunk cost a quarter-megabyte allocation, and page faults, each time).
class ChunkFilter {
 public:
  ChunkFilter() {
    if (deflateInit2(&zlib_, static_cast<int>(kDeflateLevel), Z_DEFLATED, 15, 8, kDeflateStrategy) != Z_OK) {
      throw std::runtime_error("HDF5: zlib's deflateInit failed");
    }
  }
  ~ChunkFilter() { deflateEnd(&zlib_); }
  ChunkFilter(const ChunkFilter&) = delete;
  ChunkFilter& operator=(const ChunkFilter&) = delete;

  /// The stored bytes of the chunk whose first `used` of `chunk_bytes` bytes are `data` (the
  /// rest is the fill value, 0).
  std::vector<unsigned char> apply(const unsigned char* data, std::size_t used, std::size_t chunk_bytes,
                                   std::size_t element_size) {
    raw_.resize(chunk_bytes + 4);
    std::memcpy(raw_.data(), data, used);
    std::memset(raw_.data() + used, 0, chunk_bytes - used);
    const std::uint32_t sum = fletcher32(raw_.data(), chunk_bytes);
    for (std::size_t i = 0; i < 4; ++i) raw_[chunk_bytes + i] = static_cast<unsigned char>(sum >> (8 * i));
    const std::size_t total = raw_.size(), m = total / element_size;
    // Shuffled, the chunk is element_size planes of m bytes (byte j of every element), then the
    // trailing bytes; one-byte elements are not shuffled and go to deflate as one piece.
    const bool planes = element_size > 1 && m > 1;
    if (planes) {  // byte j of element e to j·m + e; the trailing bytes stay
      shuffled_.resize(total);
      for (std::size_t e = 0; e < m; ++e) {
        for (std::size_t j = 0; j < element_size; ++j) shuffled_[j * m + e] = raw_[e * element_size + j];
      }
      std::memcpy(shuffled_.data() + m * element_size, raw_.data() + m * element_size, total - m * element_size);
    }
    unsigned char* const input = planes ? shuffled_.data() : raw_.data();
    // Deflate's bound, and room for the few bytes each switch between levels adds.
    const std::size_t bound = deflateBound(&zlib_, static_cast<uLong>(total)) + 16 * (element_size + 2);
    if (out_.size() < bound) out_.resize(bound);
    zlib_.next_out = out_.data();
    zlib_.avail_out = static_cast<uInt>(bound);
    const std::size_t pieces = planes ? element_size + 1 : 1;
    int level = -1;
    int status = Z_OK;
    for (std::size_t piece = 0; piece < pieces; ++piece) {
      const std::size_t begin = planes ? std::min(piece * m, total) : 0;
      const std::size_t end = planes && piece < element_size ? (piece + 1) * m : total;
      const bool last = piece + 1 == pieces;
      const int wanted = planes && piece < element_size && is_noise(input + begin, end - begin)
                             ? 0
                             : static_cast<int>(kDeflateLevel);
      if (wanted != level) {
        if (deflateParams(&zlib_, wanted, kDeflateStrategy) != Z_OK) {
          throw std::runtime_error("HDF5: compressing a chunk failed (zlib's deflateParams)");
        }
        level = wanted;
      }
      zlib_.next_in = input + begin;
      zlib_.avail_in = static_cast<uInt>(end - begin);
      status = deflate(&zlib_, last ? Z_FINISH : Z_NO_FLUSH);
      if (status == Z_STREAM_ERROR || (!last && zlib_.avail_in != 0)) break;
    }
    const std::size_t size = bound - zlib_.avail_out;
    deflateReset(&zlib_);
    if (status != Z_STREAM_END) throw std::runtime_error("HDF5: compressing a chunk failed (zlib)");
    return std::vector<unsigned char>(out_.begin(), out_.begin() + static_cast<std::ptrdiff_t>(size));
  }

 private:
  /// True for a plane of noise, which deflate would not shrink: the low mantissa bytes of a
  /// measured or simulated double. Judged on every fourth byte: no byte value more frequent than
  /// three times the uniform share, and the byte before equal at most 2 % of the time (1/256 for
  /// random bytes). Such a plane is stored (deflate's level 0) instead of searched: 58 % of the
  /// kept histories' bytes, for a file of the same size within 0.1 %.
  static bool is_noise(const unsigned char* p, std::size_t m) {
    if (m < 1024) return false;  // too few bytes to tell
    std::array<std::uint32_t, 256> counts{};
    std::size_t samples = 0, runs = 0;
    for (std::size_t i = 4; i < m; i += 4, ++samples) {
      ++counts[p[i]];
      runs += p[i] == p[i - 1];
    }
    const std::size_t most = *std::max_element(counts.begin(), counts.end());
    return most * 256 <= 3 * samples && runs * 50 <= samples;
  }

  z_stream zlib_{};
  std::vector<unsigned char> raw_, shuffled_, out_;
};

/// A dataset of at least this many stored bytes starts the file's writeback (start_writeback).
constexpr std::size_t kWritebackAfter_B = std::size_t{1} << 20;

/// Asks the kernel to start writing the file of `object` to disk (Linux's sync_file_range, not
/// waiting), so that the fsync that ends the file (close_file) waits for what was written last
/// only, not for a whole results file of kept histories (0.4 s for 530 MB). Only a file of
/// HDF5's default driver has a descriptor to ask with; elsewhere nothing is done.
void start_writeback(Id object) {
#ifdef __linux__
  const Id file = H5Iget_file_id(object);
  if (file < 0) return;
  const Handle closing(file);
  const Handle fapl(H5Fget_access_plist(file));
  void* handle = nullptr;
  if (fapl.id() >= 0 && H5Pget_driver(fapl.id()) == H5FD_SEC2 && H5Fget_vfd_handle(file, fapl.id(), &handle) >= 0 &&
      handle) {
    ::sync_file_range(*static_cast<int*>(handle), 0, 0, SYNC_FILE_RANGE_WRITE);  // advice: its result does not matter
  }
#else
  (void)object;
#endif
}

/// Writes `data` (rows × row_bytes, in the file's byte order) into the chunked dataset `set`
/// chunk by chunk: the chunks go through the filter pipeline in parallel (TBB; HDF5 1.10 runs
/// its filters on the one thread that calls H5Dwrite, and deflating the kept histories took 20
/// of a 512-run study's 27 s) and are written in order with H5Dwrite_chunk. The edge chunk is
/// padded with the fill value, 0, as HDF5 stores it.
void write_chunks(Id set, const std::string& name, const unsigned char* data, hsize_t rows, std::size_t row_bytes,
                  hsize_t chunk_rows, std::size_t element_size) {
  const hsize_t n_chunks = (rows + chunk_rows - 1) / chunk_rows;
  std::vector<std::vector<unsigned char>> chunks(n_chunks);
  // One filter per thread, kept for the next datasets. Not thread_local: in a module that is
  // dlopen'ed, that is dynamic TLS, and LeakSanitizer's scan at exit crashed on it.
  static tbb::enumerable_thread_specific<ChunkFilter> filters;
  tbb::parallel_for(hsize_t{0}, n_chunks, [&](hsize_t c) {
    ChunkFilter& filter = filters.local();
    const hsize_t first = c * chunk_rows, count = std::min(chunk_rows, rows - first);
    chunks[c] = filter.apply(data + first * row_bytes, count * row_bytes, chunk_rows * row_bytes, element_size);
  });
  std::size_t stored = 0;
  for (hsize_t c = 0; c < n_chunks; ++c) {
    const hsize_t offset[2] = {c * chunk_rows, 0};
    check_status(H5Dwrite_chunk(set, H5P_DEFAULT, 0, offset, chunks[c].size(), chunks[c].data()),
                 "writing dataset '" + name + "'");
    stored += chunks[c].size();
  }
  if (stored >= kWritebackAfter_B) start_writeback(set);
}

/// Creates a chunked, Fletcher32-checksummed, shuffled, deflated dataset of `file_type` with
/// dimensions `dims` (1 or 2) and writes `data` into it; `data` has the file type's byte
/// order and size (every memory type rths writes is the native little-endian one).
Handle write_dataset(Id parent, const std::string& name, Id file_type, const void* data,
                     std::initializer_list<hsize_t> dims_list) {
  const std::vector<hsize_t> dims(dims_list);
  const int rank = static_cast<int>(dims.size());
  Handle space(check(H5Screate_simple(rank, dims.data(), nullptr), "dataspace for '" + name + "'"));
  Handle props(check(H5Pcreate(H5P_DATASET_CREATE), "properties for '" + name + "'"));
  hsize_t total = 1;
  for (auto d : dims) total *= d;
  std::vector<hsize_t> chunk(dims);
  if (total > 0) {
    chunk[0] = std::min<hsize_t>(dims[0], rank == 1 ? 16384 : 4096);
    check_status(H5Pset_chunk(props.id(), rank, chunk.data()), "chunking '" + name + "'");
    check_status(H5Pset_fletcher32(props.id()), "checksum on '" + name + "'");
    check_status(H5Pset_shuffle(props.id()), "shuffle on '" + name + "'");
    check_status(H5Pset_deflate(props.id(), kDeflateLevel), "compression on '" + name + "'");
  }
  Handle set(check(H5Dcreate2(parent, name.c_str(), file_type, space.id(), H5P_DEFAULT, props.id(), H5P_DEFAULT),
                   "creating dataset '" + name + "'"));
  if (total > 0) {
    const std::size_t element_size = H5Tget_size(file_type);
    const std::size_t row_bytes = element_size * (rank == 2 ? dims[1] : 1);
    write_chunks(set.id(), name, static_cast<const unsigned char*>(data), dims[0], row_bytes, chunk[0], element_size);
  }
  return set;
}

}  // namespace

void write_vector(Id parent, const std::string& name, std::span<const double> values,
                  const std::string& units, const std::string& description) {
  Handle set = write_dataset(parent, name, H5T_IEEE_F64LE, values.data(), {values.size()});
  write_attribute(set.id(), "units", units);
  write_attribute(set.id(), "description", description);
}

void write_matrix(Id parent, const std::string& name, std::span<const double> values, std::size_t rows,
                  std::size_t cols, const std::string& units, const std::string& description) {
  if (values.size() != rows * cols) throw std::invalid_argument("write_matrix: size mismatch for " + name);
  Handle set = write_dataset(parent, name, H5T_IEEE_F64LE, values.data(), {rows, cols});
  write_attribute(set.id(), "units", units);
  write_attribute(set.id(), "description", description);
}

void write_int8_vector(Id parent, const std::string& name, std::span<const std::int8_t> values,
                       const std::string& description) {
  Handle set = write_dataset(parent, name, H5T_STD_I8LE, values.data(), {values.size()});
  write_attribute(set.id(), "description", description);
}

void write_int64_vector(Id parent, const std::string& name, std::span<const std::int64_t> values,
                        const std::string& description) {
  Handle set = write_dataset(parent, name, H5T_STD_I64LE, values.data(), {values.size()});
  write_attribute(set.id(), "description", description);
}

/// Fixed-length string type of `size` bytes (NUL-padded UTF-8).
static Handle fixed_string_type(std::size_t size) {
  Handle type(check(H5Tcopy(H5T_C_S1), "string type"));
  check_status(H5Tset_size(type.id(), std::max<std::size_t>(size, 1)), "string size");
  check_status(H5Tset_cset(type.id(), H5T_CSET_UTF8), "string charset");
  check_status(H5Tset_strpad(type.id(), H5T_STR_NULLPAD), "string padding");
  return type;
}

void write_string_vector(Id parent, const std::string& name, const std::vector<std::string>& values,
                         const std::string& description) {
  // Fixed-length strings, so that the dataset is chunked and checksummed like the numbers.
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  std::string packed(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) packed.replace(i * width, values[i].size(), values[i]);
  Handle type = fixed_string_type(width);
  Handle set = write_dataset(parent, name, type.id(), packed.data(), {values.size()});
  write_attribute(set.id(), "description", description);
}

void write_string(Id parent, const std::string& name, const std::string& value) {
  write_string_vector(parent, name, {value}, "text");
}

void write_attribute(Id object, const std::string& name, const std::string& value) {
  Handle type = fixed_string_type(value.size());
  Handle space(check(H5Screate(H5S_SCALAR), "scalar dataspace"));
  Handle attr(check(H5Acreate2(object, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                    "creating attribute '" + name + "'"));
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  check_status(H5Awrite(attr.id(), type.id(), padded.data()), "writing attribute '" + name + "'");
}

void write_attribute(Id object, const std::string& name, double value) {
  Handle space(check(H5Screate(H5S_SCALAR), "scalar dataspace"));
  Handle attr(check(H5Acreate2(object, name.c_str(), H5T_IEEE_F64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                    "creating attribute '" + name + "'"));
  check_status(H5Awrite(attr.id(), H5T_NATIVE_DOUBLE, &value), "writing attribute '" + name + "'");
}

void write_attribute(Id object, const std::string& name, std::int64_t value) {
  Handle space(check(H5Screate(H5S_SCALAR), "scalar dataspace"));
  Handle attr(check(H5Acreate2(object, name.c_str(), H5T_STD_I64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                    "creating attribute '" + name + "'"));
  check_status(H5Awrite(attr.id(), H5T_NATIVE_INT64, &value), "writing attribute '" + name + "'");
}

Handle open_file_rw(const std::filesystem::path& path) {
  return open_existing_file(path, H5F_ACC_RDWR, " for writing");
}

Handle open_group(Id parent, const std::string& name) {
  const Id id = H5Gopen2(parent, name.c_str(), H5P_DEFAULT);
  if (id < 0) throw InputError("HDF5: no group '" + name + "'");
  return Handle(id);
}

bool exists(Id parent, const std::string& path) {
  // Check each component, as H5Lexists requires.
  std::size_t pos = 0;
  while (true) {
    const auto next = path.find('/', pos);
    const std::string prefix = path.substr(0, next);
    if (H5Lexists(parent, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

namespace {

/// Opens dataset `name`, checks its rank, returns its dimensions.
Handle open_dataset(Id parent, const std::string& name, int rank, std::vector<hsize_t>& dims) {
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
  if (!set.valid()) throw InputError("HDF5: no dataset '" + name + "'");
  Handle space(check(H5Dget_space(set.id()), "dataspace of '" + name + "'"));
  if (H5Sget_simple_extent_ndims(space.id()) != rank) {
    throw InputError("HDF5: dataset '" + name + "' has rank " + std::to_string(H5Sget_simple_extent_ndims(space.id())) +
                     ", expected " + std::to_string(rank));
  }
  dims.assign(static_cast<std::size_t>(rank), 0);
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  hsize_t total = 1;
  for (auto d : dims) total *= d;
  if (total > (hsize_t{1} << 31)) throw InputError("HDF5: dataset '" + name + "' is implausibly large");
  return set;
}

}  // namespace

std::vector<double> read_matrix(Id parent, const std::string& name, std::size_t& rows, std::size_t& cols) {
  std::vector<hsize_t> dims;
  Handle set = open_dataset(parent, name, 2, dims);
  rows = dims[0];
  cols = dims[1];
  std::vector<double> out(rows * cols);
  if (!out.empty() && H5Dread(set.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    throw InputError("HDF5: cannot read '" + name + "' (corrupted data or checksum mismatch)");
  }
  return out;
}

/// A 1-D dataset of integers read as `mem_type` (HDF5 converts from the file's type).
template <class T>
static std::vector<T> read_integer_vector(Id parent, const std::string& name, Id mem_type) {
  std::vector<hsize_t> dims;
  Handle set = open_dataset(parent, name, 1, dims);
  std::vector<T> out(dims[0]);
  if (!out.empty() && H5Dread(set.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    throw InputError("HDF5: cannot read '" + name + "' (corrupted data or checksum mismatch)");
  }
  return out;
}

std::vector<std::int8_t> read_int8_vector(Id parent, const std::string& name) {
  return read_integer_vector<std::int8_t>(parent, name, H5T_NATIVE_INT8);
}

std::vector<std::int64_t> read_int64_vector(Id parent, const std::string& name) {
  return read_integer_vector<std::int64_t>(parent, name, H5T_NATIVE_INT64);
}

std::vector<std::string> read_string_vector(Id parent, const std::string& name) {
  std::vector<hsize_t> dims;
  Handle set = open_dataset(parent, name, 1, dims);
  Handle type(check(H5Dget_type(set.id()), "type of '" + name + "'"));
  if (H5Tget_class(type.id()) != H5T_STRING || H5Tis_variable_str(type.id()) > 0) {
    throw InputError("HDF5: dataset '" + name + "' is not of fixed-length strings");
  }
  const std::size_t width = H5Tget_size(type.id());
  if (width == 0 || width > (1u << 24) || dims[0] * width > (std::size_t{1} << 30)) {
    throw InputError("HDF5: dataset '" + name + "' has implausible string sizes");
  }
  Handle mem = fixed_string_type(width);
  std::string packed(dims[0] * width, '\0');
  if (!packed.empty() && H5Dread(set.id(), mem.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()) < 0) {
    throw InputError("HDF5: cannot read '" + name + "' (corrupted data or checksum mismatch)");
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < dims[0]; ++i) {
    std::string v = packed.substr(i * width, width);
    v.erase(std::find(v.begin(), v.end(), '\0'), v.end());
    out.push_back(std::move(v));
  }
  return out;
}

std::string read_string(Id parent, const std::string& name) {
  const auto v = read_string_vector(parent, name);
  if (v.size() != 1) throw InputError("HDF5: '" + name + "' should hold one string");
  return v[0];
}

std::int64_t read_int_attribute(Id object, const std::string& name) {
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT));
  if (!attr.valid()) throw InputError("HDF5: no attribute '" + name + "'");
  std::int64_t v = 0;
  check_status(H5Aread(attr.id(), H5T_NATIVE_INT64, &v), "reading attribute '" + name + "'");
  return v;
}

std::vector<double> read_vector(Id parent, const std::string& name) {
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
  if (!set.valid()) throw InputError("HDF5: no dataset '" + name + "'");
  Handle space(check(H5Dget_space(set.id()), "dataspace of '" + name + "'"));
  if (H5Sget_simple_extent_ndims(space.id()) != 1) throw InputError("HDF5: '" + name + "' is not 1-D");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.id(), &n, nullptr);
  std::vector<double> out(n);
  if (n > 0 && H5Dread(set.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    throw InputError("HDF5: cannot read '" + name + "' (corrupted data or checksum mismatch)");
  }
  return out;
}

bool has_attribute(Id object, const std::string& name) { return H5Aexists(object, name.c_str()) > 0; }

std::string read_string_attribute(Id object, const std::string& name) {
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT));
  if (!attr.valid()) throw InputError("HDF5: no attribute '" + name + "'");
  Handle type(check(H5Aget_type(attr.id()), "type of attribute '" + name + "'"));
  if (H5Tget_class(type.id()) != H5T_STRING || H5Tis_variable_str(type.id()) > 0) {
    throw InputError("HDF5: attribute '" + name + "' is not a fixed-length string");
  }
  std::string out(H5Tget_size(type.id()), '\0');
  check_status(H5Aread(attr.id(), type.id(), out.data()), "reading attribute '" + name + "'");
  out.erase(std::find(out.begin(), out.end(), '\0'), out.end());
  return out;
}

double read_double_attribute(Id object, const std::string& name) {
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT));
  if (!attr.valid()) throw InputError("HDF5: no attribute '" + name + "'");
  double v = 0.0;
  check_status(H5Aread(attr.id(), H5T_NATIVE_DOUBLE, &v), "reading attribute '" + name + "'");
  return v;
}

}  // namespace rths::h5
