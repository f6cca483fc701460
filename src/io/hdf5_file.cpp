// rths::h5 as librths offers it: each function calls the module librths_formats.so, which holds
// the HDF5 code (io/hdf5_module.cpp) and is loaded on first use (io/formats_module.hpp), so
// that a command that touches no HDF5 file does not load HDF5. write_file_atomically, which
// only sequences the others, stays here beside the test hook it holds at.
#include "rths/io/hdf5_file.hpp"

#include <unistd.h>

#include <stdexcept>
#include <system_error>

#include "io/formats_module.hpp"
#include "util/test_hooks.hpp"

namespace rths::h5 {

namespace {
const formats::Module& hdf5() { return formats::module(); }
}  // namespace

bool Handle::close() {
  if (id_ < 0) return true;  // (a valid identifier came from the module, which is loaded then)
  const bool closed = hdf5().close_id(id_);
  id_ = -1;
  return closed;
}

Handle::~Handle() { close(); }

Handle create_file(const std::filesystem::path& path) { return hdf5().create_file(path); }
void close_file(Handle& file, const std::filesystem::path& path) { hdf5().close_file(file, path); }
Handle open_file_read(const std::filesystem::path& path) { return hdf5().open_file_read(path); }
Handle open_file_rw(const std::filesystem::path& path) { return hdf5().open_file_rw(path); }
Handle create_group(Id parent, const std::string& name) { return hdf5().create_group(parent, name); }
Handle open_group(Id parent, const std::string& name) { return hdf5().open_group(parent, name); }
bool exists(Id parent, const std::string& path) { return hdf5().exists(parent, path); }

void write_file_atomically(const std::filesystem::path& path, const std::string& what, const std::string& hold_point,
                           const std::function<void(Id root)>& contents) {
  auto tmp = path;
  tmp += ".tmp-";
  tmp += std::to_string(::getpid());
  try {
    Handle file = create_file(tmp);
    contents(file.id());
    close_file(file, tmp);
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + what + " '" + path.string() + "': " + e.what());
  }
  test_hooks::hold_point(hold_point);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();  // before remove() reuses ec
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + what + " '" + path.string() + "': " + why);
  }
}

void write_vector(Id parent, const std::string& name, std::span<const double> values, const std::string& units,
                  const std::string& description) {
  hdf5().write_vector(parent, name, values, units, description);
}
void write_matrix(Id parent, const std::string& name, std::span<const double> values, std::size_t rows,
                  std::size_t cols, const std::string& units, const std::string& description) {
  hdf5().write_matrix(parent, name, values, rows, cols, units, description);
}
void write_int8_vector(Id parent, const std::string& name, std::span<const std::int8_t> values,
                       const std::string& description) {
  hdf5().write_int8_vector(parent, name, values, description);
}
void write_int64_vector(Id parent, const std::string& name, std::span<const std::int64_t> values,
                        const std::string& description) {
  hdf5().write_int64_vector(parent, name, values, description);
}
void write_string_vector(Id parent, const std::string& name, const std::vector<std::string>& values,
                         const std::string& description) {
  hdf5().write_string_vector(parent, name, values, description);
}
void write_string(Id parent, const std::string& name, const std::string& value) {
  hdf5().write_string(parent, name, value);
}
void write_attribute(Id object, const std::string& name, const std::string& value) {
  hdf5().write_string_attribute(object, name, value);
}
void write_attribute(Id object, const std::string& name, double value) {
  hdf5().write_double_attribute(object, name, value);
}
void write_attribute(Id object, const std::string& name, std::int64_t value) {
  hdf5().write_int_attribute(object, name, value);
}

std::vector<double> read_vector(Id parent, const std::string& name) { return hdf5().read_vector(parent, name); }
std::vector<double> read_matrix(Id parent, const std::string& name, std::size_t& rows, std::size_t& cols) {
  return hdf5().read_matrix(parent, name, rows, cols);
}
std::vector<std::int8_t> read_int8_vector(Id parent, const std::string& name) {
  return hdf5().read_int8_vector(parent, name);
}
std::vector<std::int64_t> read_int64_vector(Id parent, const std::string& name) {
  return hdf5().read_int64_vector(parent, name);
}
std::vector<std::string> read_string_vector(Id parent, const std::string& name) {
  return hdf5().read_string_vector(parent, name);
}
std::string read_string(Id parent, const std::string& name) { return hdf5().read_string(parent, name); }
std::int64_t read_int_attribute(Id object, const std::string& name) { return hdf5().read_int_attribute(object, name); }
std::int64_t read_int_attribute_or(Id object, const std::string& name, std::int64_t if_absent) {
  return has_attribute(object, name) ? read_int_attribute(object, name) : if_absent;
}
std::string read_string_attribute(Id object, const std::string& name) {
  return hdf5().read_string_attribute(object, name);
}
bool has_attribute(Id object, const std::string& name) { return hdf5().has_attribute(object, name); }
double read_double_attribute(Id object, const std::string& name) { return hdf5().read_double_attribute(object, name); }

std::string file_format(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return "";
  try {
    Handle file = open_file_read(path);
    return read_string_attribute(file.id(), "format");
  } catch (const std::exception&) {
    return "";
  }
}

}  // namespace rths::h5
