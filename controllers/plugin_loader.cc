#include "controllers/plugin_loader.h"

#include <dlfcn.h>

#include <cstdint>
#include <exception>
#include <map>
#include <mutex>

#include "controllers/plugin.h"
#include "controllers/registry.h"
#include "engine/core/hash.h"
#include "engine/core/text_file.h"

namespace perch {
namespace {

Status Refused(const std::string& path, const std::string& why) {
  return Status::BadInput("plugin " + path + ": " + why);
}

std::string DynamicLoaderError() {
  const char* error = dlerror();
  return error != nullptr ? error : "no reason given";
}

// A plugin stays open for the life of the process once it registered: its types' factories and
// every law they built run its code.
struct OpenPlugins {
  std::mutex mutex;
  std::map<std::string, LoadedPlugin> by_path;
};

OpenPlugins& Open() {
  static OpenPlugins open;
  return open;
}

// Runs the entry point and registers what it added; `handle` is closed on any refusal (the
// registrar, which holds the plugin's factories, goes first).
Status RegisterFrom(void* handle, const std::string& path, LoadedPlugin* loaded) {
  const auto* version = static_cast<const std::uint32_t*>(dlsym(handle, PERCH_PLUGIN_API_VERSION_SYMBOL));
  if (version == nullptr) {
    return Refused(path, "not a perch controller plugin: it defines no " PERCH_PLUGIN_API_VERSION_SYMBOL
                         " (a plugin defines its entry point with PERCH_CONTROLLER_PLUGIN, controllers/plugin.h)");
  }
  if (*version != kPluginApiVersion) {
    return Refused(path, "built for perch's plugin API version " + std::to_string(*version) +
                             "; this perch loads version " + std::to_string(kPluginApiVersion) +
                             ". Rebuild the plugin against this perch (find_package(perch))");
  }
  using Entry = void (*)(PluginRegistrar&);
  const auto entry = reinterpret_cast<Entry>(dlsym(handle, PERCH_PLUGIN_REGISTER_SYMBOL));
  if (entry == nullptr) {
    return Refused(path, "defines the plugin API version but no entry point " PERCH_PLUGIN_REGISTER_SYMBOL
                         " (PERCH_CONTROLLER_PLUGIN defines both)");
  }
  PluginRegistrar registrar;
  try {
    entry(registrar);
  } catch (const std::exception& e) {
    return Refused(path, std::string("its entry point threw: ") + e.what());
  }
  if (registrar.added().empty()) {
    return Refused(path, "registers no controller type (its entry point calls registrar.AddController for each)");
  }
  if (Status s = RegisterPluginControllers(path, registrar.added()); !s.ok()) return s;
  for (const auto& added : registrar.added()) loaded->types.push_back(added.first);
  return Status::Ok();
}

Status OpenWithDynamicLoader(const std::string& path, LoadedPlugin* loaded) {
  std::string bytes;
  if (const FileRead read = ReadFile(path, kDataFileLimitBytes, &bytes); read != FileRead::kOk) {
    return Status::BadInput(read == FileRead::kCannotOpen
                                ? "plugin " + path + ": cannot open it (" + OpenFailureReason(path) + ")"
                                : "plugin " + FileReadMessage(read, path, kDataFileLimitBytes));
  }
  loaded->path = path;
  loaded->hash = ConfigHash(bytes);
  OpenPlugins& open = Open();
  std::lock_guard lock(open.mutex);
  if (const auto it = open.by_path.find(path); it != open.by_path.end()) {
    if (it->second.hash == loaded->hash) {
      *loaded = it->second;
      return Status::Ok();
    }
    return Refused(path, "has changed since this process loaded it (content hash " + it->second.hash + " then, " +
                             loaded->hash + " now); the process still runs the old code. Start a new perch "
                             "(or Python session) to load the new build");
  }
  std::vector<std::string> static_attempts;
  CollectStaticRegistrations(&static_attempts);
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  CollectStaticRegistrations(nullptr);
  if (handle == nullptr) {
    return Refused(path, "does not load as a shared library: " + DynamicLoaderError());
  }
  Status status = static_attempts.empty()
                      ? RegisterFrom(handle, path, loaded)
                      : Refused(path, "registers controller type " + static_attempts.front() +
                                          " from a static initialiser (PERCH_REGISTER_CONTROLLER), which runs before "
                                          "perch can check the plugin. A plugin adds its types in its entry point "
                                          "(PERCH_CONTROLLER_PLUGIN, controllers/plugin.h)");
  if (!status.ok()) {
    dlclose(handle);
    return status;
  }
  open.by_path.emplace(path, *loaded);
  return Status::Ok();
}

PluginOpener g_opener = OpenWithDynamicLoader;

}  // namespace

Status LoadControllerPlugin(const std::string& path, LoadedPlugin* loaded) {
  *loaded = LoadedPlugin{};
  return g_opener(path, loaded);
}

void SetPluginOpenerForTesting(PluginOpener opener) { g_opener = opener != nullptr ? opener : OpenWithDynamicLoader; }

}  // namespace perch
