// The host side of controller plugins (controllers/plugin.h): opening a study's `plugins:` files
// into the registry, once per file per process, with every refusal a bad input naming the file.
#pragma once

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace perch {

struct LoadedPlugin {
  std::string path;                // absolute, as opened
  std::string hash;                // ConfigHash of the file's bytes (the run's identity, like a cases file)
  std::vector<std::string> types;  // the controller types it added
};

// Opens the plugin at absolute `path` and registers its types, or returns BadInput naming the file:
// missing or unreadable, not a shared library, not a perch plugin (no API version symbol), another
// plugin-API version, no entry point, registering from a static initialiser, registering nothing,
// or a type that a shipped law or another plugin already has. A file already loaded in this
// process is not opened again (its types stay registered); one whose content changed since is
// refused, since the process still runs the old code.
Status LoadControllerPlugin(const std::string& path, LoadedPlugin* loaded);

// How plugins are opened: the dynamic loader by default. The fuzz target installs one that never
// calls dlopen (tests/fuzz/config_fuzz.cc), so the loader's handling of the key is fuzzed alone.
using PluginOpener = Status (*)(const std::string& path, LoadedPlugin* loaded);
void SetPluginOpenerForTesting(PluginOpener opener);

}  // namespace perch
