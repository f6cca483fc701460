// Loading librths_formats.so (io/formats_module.hpp): from the directory librths.so was loaded
// from, where the build tree and an install (CMAKE_INSTALL_LIBDIR) both put it.
#include "io/formats_module.hpp"

#include <dlfcn.h>

#include "rths/io/data_paths.hpp"

#include <stdexcept>
#include <string>

namespace rths::formats {
namespace {

const Module* load() {
  const auto path = rths::library_directory() / kModuleFile;
  const std::string why = "cannot read or write HDF5 and MATLAB files: rths's module '" + path.string() + "' ";
  // RTLD_LOCAL: the module's hidden rths::h5 and HDF5's symbols stay out of the global scope.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw std::runtime_error(why + "does not load (" + dlerror() + "); is rths fully built or installed?");
  using Entry = const Module* (*)();
  auto* entry = reinterpret_cast<Entry>(dlsym(handle, kEntryPoint));
  if (!entry) throw std::runtime_error(why + "has no " + kEntryPoint);
  const Module* table = entry();
  if (!table || table->version != kModuleVersion) {
    throw std::runtime_error(why + "is of another version (" + std::to_string(table ? table->version : 0) +
                             ", this librths needs " + std::to_string(kModuleVersion) + "): reinstall rths");
  }
  return table;  // the module stays loaded
}

}  // namespace

const Module& module() {
  static const Module* const table = load();  // once (a failed load throws and is retried)
  return *table;
}

}  // namespace rths::formats
