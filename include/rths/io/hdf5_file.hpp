// A thin RAII wrapper over the HDF5 C API: owned handles, and the few operations rths needs
// (groups, chunked compressed 1-D/2-D datasets, string and number attributes). HDF5 is not
// thread-safe: only one thread may use these at a time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace rths::h5 {

using Id = std::int64_t;  // hid_t

/// Owns one HDF5 identifier and closes it with the right H5*close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(Id id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      Handle old(std::move(*this));  // closes the one held until now
      id_ = o.id_;
      o.id_ = -1;
    }
    return *this;
  }
  ~Handle();
  Id id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now and reports failure (the destructor cannot): for files, this is when cached
  /// data reaches the disk, so a full disk shows up here.
  bool close();

 private:
  Id id_ = -1;
};

/// Creates (truncating) a file for writing. Throws std::runtime_error naming the path.
Handle create_file(const std::filesystem::path& path);
/// Closes the file, flushing everything, and fsyncs it; throws std::runtime_error naming the path.
void close_file(Handle& file, const std::filesystem::path& path);

/// Writes a new file at `path` whole or not at all: `contents` fills a file created at a
/// temporary path beside it ("<path>.tmp-<pid>"), which is then closed, fsynced and renamed into
/// place. On failure the temporary is removed, the file at `path` (if any) is untouched, and
/// std::runtime_error says "cannot write WHAT 'PATH': why". `hold_point` names the test hook
/// (util/test_hooks.hpp) between the write and the rename.
void write_file_atomically(const std::filesystem::path& path, const std::string& what, const std::string& hold_point,
                           const std::function<void(Id root)>& contents);

/// Opens an existing file read-only. Throws InputError naming the path.
Handle open_file_read(const std::filesystem::path& path);
/// The root attribute `format` of the HDF5 file at `path` ("rths-results", "rths-tune", ...), or
/// "" when it is not a regular file, not HDF5, or has no such attribute.
std::string file_format(const std::filesystem::path& path);

Handle create_group(Id parent, const std::string& name);

/// 1-D double dataset, chunked (16,384 values), with a Fletcher32 checksum, shuffled and
/// deflate-compressed (that filter order). The chunks are compressed in parallel and stored
/// byte for byte as HDF5's own filters store them (tests/test_hdf5_chunks.cpp checks it).
void write_vector(Id parent, const std::string& name, std::span<const double> values,
                  const std::string& units, const std::string& description);

/// Row-major rows × cols double matrix, chunked and compressed like write_vector.
void write_matrix(Id parent, const std::string& name, std::span<const double> values, std::size_t rows,
                  std::size_t cols, const std::string& units, const std::string& description);
void write_int8_vector(Id parent, const std::string& name, std::span<const std::int8_t> values,
                       const std::string& description);
void write_int64_vector(Id parent, const std::string& name, std::span<const std::int64_t> values,
                        const std::string& description);
/// Fixed-length UTF-8 strings, NUL-padded to the longest (h5py reads them as bytes, MATLAB's
/// h5read as a char array), chunked and compressed like write_vector.
void write_string_vector(Id parent, const std::string& name, const std::vector<std::string>& values,
                         const std::string& description);
/// One scalar variable-length string dataset (for texts longer than an attribute may hold).
void write_string(Id parent, const std::string& name, const std::string& value);

void write_attribute(Id object, const std::string& name, const std::string& value);
void write_attribute(Id object, const std::string& name, double value);
void write_attribute(Id object, const std::string& name, std::int64_t value);

/// Opens an existing file for reading and writing. Throws InputError naming the path.
Handle open_file_rw(const std::filesystem::path& path);
Handle open_group(Id parent, const std::string& name);
bool exists(Id parent, const std::string& path);

/// Reads a 1-D double dataset (for tests and post-processing).
std::vector<double> read_vector(Id parent, const std::string& name);
/// Reads a 2-D double dataset row-major; rows and cols are returned.
std::vector<double> read_matrix(Id parent, const std::string& name, std::size_t& rows, std::size_t& cols);
std::vector<std::int8_t> read_int8_vector(Id parent, const std::string& name);
std::vector<std::int64_t> read_int64_vector(Id parent, const std::string& name);
std::vector<std::string> read_string_vector(Id parent, const std::string& name);
std::string read_string(Id parent, const std::string& name);
std::int64_t read_int_attribute(Id object, const std::string& name);
/// The attribute, or `if_absent` when the object has none (an attribute newer than the file).
std::int64_t read_int_attribute_or(Id object, const std::string& name, std::int64_t if_absent);
std::string read_string_attribute(Id object, const std::string& name);
/// True when the object has the attribute (files of older versions may lack newer ones).
bool has_attribute(Id object, const std::string& name);
double read_double_attribute(Id object, const std::string& name);

}  // namespace rths::h5
