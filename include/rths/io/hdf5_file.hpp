// A thin RAII wrapper over the HDF5 C API: owned handles, and the few operations rths needs
// (groups, chunked compressed 1-D/2-D datasets, string and number attributes). HDF5 is not
// thread-safe: only one thread may use these at a time.
#pragma once

#include <cstdint>
#include <filesystem>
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
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  Id id() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  Id id_ = -1;
};

/// Creates (truncating) a file for writing. Throws std::runtime_error naming the path.
Handle create_file(const std::filesystem::path& path);
/// Opens an existing file read-only. Throws InputError naming the path.
Handle open_file_read(const std::filesystem::path& path);

Handle create_group(Id parent, const std::string& name);

/// 1-D double dataset, chunked, shuffled and deflate-compressed, with a Fletcher32 checksum.
void write_vector(Id parent, const std::string& name, std::span<const double> values,
                  const std::string& units, const std::string& description);

void write_attribute(Id object, const std::string& name, const std::string& value);
void write_attribute(Id object, const std::string& name, double value);
void write_attribute(Id object, const std::string& name, std::int64_t value);

/// Reads a 1-D double dataset (for tests and post-processing).
std::vector<double> read_vector(Id parent, const std::string& name);
std::string read_string_attribute(Id object, const std::string& name);
double read_double_attribute(Id object, const std::string& name);

}  // namespace rths::h5
