// The file formats that need HDF5 — rths's results, histories and tuning files, and MATLAB
// .mat files, which matio reads through HDF5 for v7.3 — live in a module, librths_formats.so,
// that librths loads the first time a command reads or writes such a file. HDF5 pulls in 36
// libraries (curl, OpenSSL, GnuTLS, Kerberos, LDAP): loading them took 15 ms of every start, a
// quarter of `rths simulate`'s, which reads and writes no HDF5 file without --history.
//
// librths's side (formats_module.cpp, hdf5_file.cpp, mat_matrices.cpp, motion_files.cpp) calls
// the module through one table of functions; the module (hdf5_module.cpp, mat_module.cpp,
// formats_module_entry.cpp) implements rths::h5 as hdf5_file.hpp declares it, with hidden
// symbols, and hands out the table from its one exported function.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "rths/io/hdf5_file.hpp"
#include "rths/io/mat_matrices.hpp"
#include "rths/io/motion_files.hpp"

namespace rths::formats {

/// Bumped whenever the table changes: librths refuses a module of another version.
inline constexpr int kModuleVersion = 1;
/// The module's one exported function: `extern "C" const Module* rths_formats_module()`.
inline constexpr const char* kEntryPoint = "rths_formats_module";
inline constexpr const char* kModuleFile = "librths_formats.so";

/// The module's functions: rths::h5's (hdf5_file.hpp, same names and meaning), closing any
/// HDF5 identifier, and the two MATLAB readers without their structural check
/// (mat_file::check_mat_file), which librths runs before it calls them.
struct Module {
  int version = 0;
  bool (*close_id)(h5::Id id);
  decltype(&h5::create_file) create_file;
  decltype(&h5::close_file) close_file;
  decltype(&h5::open_file_read) open_file_read;
  decltype(&h5::open_file_rw) open_file_rw;
  decltype(&h5::create_group) create_group;
  decltype(&h5::open_group) open_group;
  decltype(&h5::exists) exists;
  decltype(&h5::write_vector) write_vector;
  decltype(&h5::write_matrix) write_matrix;
  decltype(&h5::write_int8_vector) write_int8_vector;
  decltype(&h5::write_int64_vector) write_int64_vector;
  decltype(&h5::write_string_vector) write_string_vector;
  decltype(&h5::write_string) write_string;
  void (*write_string_attribute)(h5::Id object, const std::string& name, const std::string& value);
  void (*write_double_attribute)(h5::Id object, const std::string& name, double value);
  void (*write_int_attribute)(h5::Id object, const std::string& name, std::int64_t value);
  decltype(&h5::read_vector) read_vector;
  decltype(&h5::read_matrix) read_matrix;
  decltype(&h5::read_int8_vector) read_int8_vector;
  decltype(&h5::read_int64_vector) read_int64_vector;
  decltype(&h5::read_string_vector) read_string_vector;
  decltype(&h5::read_string) read_string;
  decltype(&h5::read_int_attribute) read_int_attribute;
  decltype(&h5::read_string_attribute) read_string_attribute;
  decltype(&h5::has_attribute) has_attribute;
  decltype(&h5::read_double_attribute) read_double_attribute;
  decltype(&rths::read_mat_matrices) read_mat_matrices;
  decltype(&rths::read_motion_mat) read_motion_mat;
};

/// The module, loaded on the first call (next to librths.so, where the build and the install
/// put it). Throws std::runtime_error naming the path when it is missing, does not load, or is
/// of another version.
const Module& module();

/// The module's implementations of the MATLAB readers (mat_module.cpp).
std::map<std::string, Eigen::MatrixXd> read_mat_matrices_unchecked(const std::filesystem::path& path,
                                                                   const std::vector<std::string>& required,
                                                                   const std::vector<std::string>& optional);
MotionColumns read_motion_mat_unchecked(const std::filesystem::path& path);

}  // namespace rths::formats
