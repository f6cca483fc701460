// A plug-in that claims another plug-in ABI version.
#include <rths/plugin.hpp>
extern "C" __attribute__((visibility("default"))) int rths_plugin_abi_version() { return RTHS_PLUGIN_ABI_VERSION + 1; }
