// The one exported function of librths_formats.so (io/formats_module.hpp): the table of the
// module's functions, for librths to call.
#include "io/formats_module.hpp"

namespace {

/// Closes any HDF5 identifier rths holds (a Handle's close, in the module).
bool close_id(rths::h5::Id id) { return rths::h5::Handle(id).close(); }

}  // namespace

extern "C" __attribute__((visibility("default"))) const rths::formats::Module* rths_formats_module() {
  namespace h5 = rths::h5;
  static const rths::formats::Module table{
      .version = rths::formats::kModuleVersion,
      .close_id = close_id,
      .create_file = h5::create_file,
      .close_file = h5::close_file,
      .open_file_read = h5::open_file_read,
      .open_file_rw = h5::open_file_rw,
      .create_group = h5::create_group,
      .open_group = h5::open_group,
      .exists = h5::exists,
      .write_vector = h5::write_vector,
      .write_matrix = h5::write_matrix,
      .write_int8_vector = h5::write_int8_vector,
      .write_int64_vector = h5::write_int64_vector,
      .write_string_vector = h5::write_string_vector,
      .write_string = h5::write_string,
      .write_string_attribute = h5::write_attribute,
      .write_double_attribute = h5::write_attribute,
      .write_int_attribute = h5::write_attribute,
      .read_vector = h5::read_vector,
      .read_matrix = h5::read_matrix,
      .read_int8_vector = h5::read_int8_vector,
      .read_int64_vector = h5::read_int64_vector,
      .read_string_vector = h5::read_string_vector,
      .read_string = h5::read_string,
      .read_int_attribute = h5::read_int_attribute,
      .read_string_attribute = h5::read_string_attribute,
      .has_attribute = h5::has_attribute,
      .read_double_attribute = h5::read_double_attribute,
      .read_mat_matrices = rths::formats::read_mat_matrices_unchecked,
      .read_motion_mat = rths::formats::read_motion_mat_unchecked,
  };
  return &table;
}
