#include "rths/control/plugin_loader.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <map>
#include <mutex>

#include <fmt/core.h>

#include "rths/error.hpp"
#include "rths/plugin.hpp"
#include "util/file_hash.hpp"

namespace rths {
namespace {

/// A plug-in's controller as rths holds it: every call goes to the plug-in's object; the library
/// stays loaded while it lives; and it knows the plug-in's batched form, if any.
class PluginController final : public Controller, public BuiltForLoopStep {
 public:
  PluginController(Controller* inner, rths_plugin_destroy_fn destroy, std::shared_ptr<void> library,
                   const BatchedController* batched, double dt_s)
      : inner_(inner), destroy_(destroy), library_(std::move(library)), batched_(batched), dt_s_(dt_s) {}
  ~PluginController() override { destroy_(inner_); }
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;

  std::string name() const override { return inner_->name(); }
  int num_continuous_states() const override { return inner_->num_continuous_states(); }
  int num_discrete_states() const override { return inner_->num_discrete_states(); }
  void initialize(std::span<double> xc, std::span<double> xd) const override { inner_->initialize(xc, xd); }
  void update_discrete(const ControllerInputs& in, std::span<const double> xc, std::span<double> xd) const override {
    inner_->update_discrete(in, xc, xd);
  }
  double evaluate(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
                  std::span<double> dxc) const override {
    return inner_->evaluate(in, xc, xd, dxc);
  }
  std::vector<SignalInfo> signal_info() const override { return inner_->signal_info(); }
  void signals(const ControllerInputs& in, std::span<const double> xc, std::span<const double> xd,
               std::span<double> out) const override {
    inner_->signals(in, xc, xd, out);
  }
  int tracking_estimate_signal() const override { return inner_->tracking_estimate_signal(); }
  const BatchedController* batched() const { return batched_; }
  double built_for_dt_s() const override { return dt_s_; }

 private:
  Controller* inner_;
  rths_plugin_destroy_fn destroy_;
  std::shared_ptr<void> library_;  // released after the object is destroyed
  const BatchedController* batched_;
  double dt_s_;  // the context's loop step the plug-in was created with, s
};

/// The file to dlopen for the plug-in at `path`. dlopen of a path this process has loaded before
/// returns the library loaded then (and a C++ plug-in's unique symbols keep it loaded): when
/// the file's bytes are no longer those first loaded from that path (the plug-in was rebuilt),
/// the new bytes are loaded from a private copy, `copy`, which the caller removes once loaded.
std::string file_to_load(const std::filesystem::path& path, std::filesystem::path& copy) {
  static std::mutex mutex;
  static std::map<std::string, std::uint64_t> first_loaded;  // absolute path → hash of its bytes then
  const std::uint64_t hash = file_content_hash(path);
  const std::string key = std::filesystem::absolute(path).lexically_normal().string();
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto [it, first] = first_loaded.emplace(key, hash);
    // A path without '/' would make dlopen search the library path instead of the file given.
    if (first || it->second == hash) return path.has_parent_path() ? path.string() : "./" + path.string();
  }
  static std::atomic<int> copies{0};
  copy = std::filesystem::temp_directory_path() /
         fmt::format("rths-plugin-{:016x}-{}-{}.so", hash, ::getpid(), copies.fetch_add(1));
  std::error_code ec;
  std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) {
    throw InputError(fmt::format("plug-in '{}' changed since this process loaded it, and its new version cannot be "
                                 "copied to '{}' to load it: {}",
                                 path.string(), copy.string(), ec.message()));
  }
  return copy.string();
}

}  // namespace

const BatchedController* plugin_batched_form(const Controller& controller) {
  const auto* p = dynamic_cast<const PluginController*>(&controller);
  return p ? p->batched() : nullptr;
}

std::shared_ptr<Controller> load_plugin_controller(const std::filesystem::path& path, const ControllerContext& context,
                                                   const ControllerParameters& parameters) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(fmt::format("plug-in '{}' does not exist or is not a file", path.string()));
  }
  std::filesystem::path copy;
  const std::string file = file_to_load(path, copy);
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!copy.empty()) std::filesystem::remove(copy, ec);  // loaded (or not): the mapping stays
  if (!handle) {
    const char* err = ::dlerror();
    throw InputError(fmt::format("plug-in '{}' is not a loadable shared library: {}", path.string(),
                                 err ? err : "unknown error"));
  }
  std::shared_ptr<void> library(handle, [](void* h) { ::dlclose(h); });
  auto symbol = [&](const char* name) { return ::dlsym(handle, name); };
  auto* abi = reinterpret_cast<rths_plugin_abi_version_fn>(symbol("rths_plugin_abi_version"));
  if (!abi) {
    throw InputError(fmt::format("'{}' is not an rths controller plug-in: it has no entry symbol "
                                 "rths_plugin_abi_version (define one with RTHS_CONTROLLER_PLUGIN)",
                                 path.string()));
  }
  const int version = abi();
  if (version != RTHS_PLUGIN_ABI_VERSION) {
    throw InputError(fmt::format("plug-in '{}' was built for plug-in ABI version {}, but this rths ({}) uses version "
                                 "{}: rebuild it against this rths",
                                 path.string(), version, kVersion, RTHS_PLUGIN_ABI_VERSION));
  }
  auto* create = reinterpret_cast<rths_plugin_create_fn>(symbol("rths_plugin_create"));
  auto* destroy = reinterpret_cast<rths_plugin_destroy_fn>(symbol("rths_plugin_destroy"));
  if (!create || !destroy) {
    throw InputError(fmt::format("plug-in '{}' lacks rths_plugin_create or rths_plugin_destroy", path.string()));
  }
  char error[1024] = {0};
  Controller* raw = create(&context, &parameters, error, sizeof error);
  if (!raw) {
    throw InputError(fmt::format("plug-in '{}' failed to build its controller: {}", path.string(), error));
  }
  // Plug-ins built before rths 0.2 have no rths_plugin_batched, and one built for other lanes
  // (another kBatchLanes or alignment) cannot share them: those run one run at a time.
  auto* batched_of = reinterpret_cast<rths_plugin_batched_fn>(symbol("rths_plugin_batched"));
  auto* layout = reinterpret_cast<rths_plugin_batched_layout_fn>(symbol("rths_plugin_batched_layout"));
  const bool same_lanes = layout && layout() == batched_layout();
  const BatchedController* batched = batched_of && same_lanes ? batched_of(raw) : nullptr;
  return std::make_shared<PluginController>(raw, destroy, std::move(library), batched, context.dt_s);
}

}  // namespace rths
