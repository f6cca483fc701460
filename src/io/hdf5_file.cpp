#include "rths/io/hdf5_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <stdexcept>

#include "rths/error.hpp"

namespace rths::h5 {
namespace {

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

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    Handle tmp(std::move(*this));
    id_ = o.id_;
    o.id_ = -1;
  }
  return *this;
}

Handle::~Handle() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
}

Handle create_file(const std::filesystem::path& path) {
  silence_hdf5();
  const Id id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw std::runtime_error("cannot create HDF5 file '" + path.string() + "'");
  return Handle(id);
}

Handle open_file_read(const std::filesystem::path& path) {
  silence_hdf5();
  const Id id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError("cannot open '" + path.string() + "' as an HDF5 file");
  return Handle(id);
}

Handle create_group(Id parent, const std::string& name) {
  return Handle(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "creating group '" + name + "'"));
}

void write_vector(Id parent, const std::string& name, std::span<const double> values,
                  const std::string& units, const std::string& description) {
  const hsize_t n = values.size();
  Handle space(check(H5Screate_simple(1, &n, nullptr), "dataspace for '" + name + "'"));
  Handle props(check(H5Pcreate(H5P_DATASET_CREATE), "properties for '" + name + "'"));
  if (n > 0) {
    const hsize_t chunk = std::min<hsize_t>(n, 16384);
    check_status(H5Pset_chunk(props.id(), 1, &chunk), "chunking '" + name + "'");
    check_status(H5Pset_fletcher32(props.id()), "checksum on '" + name + "'");
    check_status(H5Pset_shuffle(props.id()), "shuffle on '" + name + "'");
    check_status(H5Pset_deflate(props.id(), 4), "compression on '" + name + "'");
  }
  Handle set(check(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space.id(), H5P_DEFAULT,
                              props.id(), H5P_DEFAULT),
                   "creating dataset '" + name + "'"));
  if (n > 0) {
    check_status(H5Dwrite(set.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
                 "writing dataset '" + name + "'");
  }
  write_attribute(set.id(), "units", units);
  write_attribute(set.id(), "description", description);
}

void write_attribute(Id object, const std::string& name, const std::string& value) {
  Handle type(check(H5Tcopy(H5T_C_S1), "string type"));
  check_status(H5Tset_size(type.id(), std::max<std::size_t>(value.size(), 1)), "string size");
  check_status(H5Tset_cset(type.id(), H5T_CSET_UTF8), "string charset");
  check_status(H5Tset_strpad(type.id(), H5T_STR_NULLPAD), "string padding");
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
