#include "rths/control/controller_registry.hpp"

#include <deque>
#include <mutex>
#include <vector>
#include <stdexcept>

#include "rths/control/amb_controller.hpp"
#include "rths/control/asmc_controller.hpp"
#include "rths/control/blocks_controller.hpp"
#include "rths/control/nsmc_controller.hpp"
#include "rths/control/pi_p_controller.hpp"
#include "rths/control/smc_controller.hpp"

namespace rths {
namespace {

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

ControllerType with_basis(ControllerType t, std::uint8_t basis) {
  t.margin_basis = basis;
  return t;
}

/// The built-in types: one line each, with the basis of their margins (docs/model.md §13): PI-P
/// and blocks are linear laws; SMC's and NSMC's sliding surfaces enter through sat/|·| terms
/// that are not differentiable at rest; AMB and ASMC adapt, and are analysed frozen.
std::deque<ControllerType>& registry() {
  using namespace margin_basis;
  static std::deque<ControllerType> types = {
      with_basis(PiPController::type(), kExact),
      with_basis(SmcController::type(), kLinearised | kNonSmooth),
      with_basis(AmbController::type(), kFrozen),
      with_basis(NsmcController::type(), kLinearised | kNonSmooth),
      with_basis(AsmcController::type(), kLinearised | kNonSmooth | kFrozen),
      with_basis(BlocksController::type(), kExact),
  };
  return types;
}

}  // namespace

std::vector<const ControllerType*> controller_types() {
  std::lock_guard lock(registry_mutex());
  std::vector<const ControllerType*> out;
  for (const auto& t : registry()) out.push_back(&t);
  return out;
}

const ControllerType* find_controller_type(const std::string& name) {
  std::lock_guard lock(registry_mutex());
  for (const auto& t : registry()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

std::string controller_type_list() {
  std::string out;
  for (const auto* t : controller_types()) out += (out.empty() ? "" : ", ") + t->name;
  return out;
}

std::string controller_types_markdown() {
  std::string out;
  for (const auto* t : controller_types()) {
    out += "### `type = \"" + t->name + "\"`\n\n" + t->summary + ".\n\nStability margins: " +
           margin_basis_text(t->margin_basis) + " (docs/model.md §13).\n\n" + t->parameters.markdown() + "\n";
  }
  return out;
}

std::string controller_types_text() {
  std::string out;
  for (const auto* t : controller_types()) {
    out += t->name + ": " + t->summary + "\n  stability margins: " + margin_basis_text(t->margin_basis) + "\n" +
           t->parameters.text() + "\n";
  }
  return out;
}

void register_controller_type(ControllerType type) {
  std::lock_guard lock(registry_mutex());
  for (const auto& t : registry()) {
    if (t.name == type.name) throw std::logic_error("controller type '" + type.name + "' is registered twice");
  }
  registry().push_back(std::move(type));
}

}  // namespace rths
