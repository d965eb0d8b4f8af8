// The plugins the loader must refuse, one per PERCH_TEST_PLUGIN_KIND (tests/controllers/CMakeLists.txt
// builds this file once per kind): each is a reproducer of one refusal in controllers/plugin_loader.h.
#include <memory>
#include <stdexcept>

#include "controllers/plugin.h"

namespace {

[[maybe_unused]] std::unique_ptr<perch::Controller> MakeNothing(const perch::ControllerContext&, perch::ConfigMap&) { return nullptr; }

}  // namespace

#define KIND_api_version 1
#define KIND_not_a_plugin 2
#define KIND_no_entry 3
#define KIND_registers_nothing 4
#define KIND_clash_shipped 5
#define KIND_clash_plugin 6
#define KIND_static_registration 7
#define KIND_entry_throws 8
#define KIND_twice 9
#define KIND_CAT_(kind) KIND_##kind
#define KIND_CAT(kind) KIND_CAT_(kind)
#define KIND KIND_CAT(PERCH_TEST_PLUGIN_KIND)

#if KIND == KIND_api_version
// Another API version; its entry point must never run (it would register "test_never").
extern "C" __attribute__((visibility("default"))) const std::uint32_t perch_plugin_api_version = 999;
extern "C" __attribute__((visibility("default"))) void perch_plugin_register(perch::PluginRegistrar& registrar) {
  registrar.AddController("test_never", MakeNothing);
}
#elif KIND == KIND_not_a_plugin
extern "C" __attribute__((visibility("default"))) int some_library_function() { return 1; }
#elif KIND == KIND_no_entry
extern "C" __attribute__((visibility("default"))) const std::uint32_t perch_plugin_api_version = perch::kPluginApiVersion;
#elif KIND == KIND_registers_nothing
PERCH_CONTROLLER_PLUGIN(registrar) { (void)registrar; }
#elif KIND == KIND_clash_shipped
PERCH_CONTROLLER_PLUGIN(registrar) { registrar.AddController("gtc", MakeNothing); }
#elif KIND == KIND_clash_plugin
// test_hold's type under another file; "test_clash_first" comes first so that all-or-none shows.
PERCH_CONTROLLER_PLUGIN(registrar) {
  registrar.AddController("test_clash_first", MakeNothing);
  registrar.AddController("test_hold", MakeNothing);
}
#elif KIND == KIND_static_registration
PERCH_REGISTER_CONTROLLER("test_static", MakeNothing);
PERCH_CONTROLLER_PLUGIN(registrar) { registrar.AddController("test_static_entry", MakeNothing); }
#elif KIND == KIND_entry_throws
PERCH_CONTROLLER_PLUGIN(registrar) {
  (void)registrar;
  throw std::runtime_error("no licence file");
}
#elif KIND == KIND_twice
PERCH_CONTROLLER_PLUGIN(registrar) {
  registrar.AddController("test_twice", MakeNothing);
  registrar.AddController("test_twice", MakeNothing);
}
#else
#error unknown PERCH_TEST_PLUGIN_KIND
#endif
