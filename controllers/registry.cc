#include "controllers/registry.h"

#include <map>
#include <mutex>
#include <shared_mutex>
#include <stdexcept>

namespace perch {
namespace {

struct Entry {
  ControllerFactory factory;
  std::string plugin;  // the plugin file that added it; empty for a type perch ships
};

// Shipped types register before main; a plugin's later, possibly while another thread builds laws
// (a Python session), hence the lock.
struct Registry {
  std::shared_mutex mutex;
  std::map<std::string, Entry> entries;
  // Set while a plugin's file is being opened: the registrations its static initialisers attempt
  // are collected here instead (plugin_loader.cc refuses the plugin).
  std::vector<std::string>* static_attempts = nullptr;
};

Registry& TheRegistry() {
  static Registry registry;  // constructed on first use: safe at static init
  return registry;
}

}  // namespace

bool RegisterController(const std::string& type, ControllerFactory factory) {
  Registry& registry = TheRegistry();
  std::unique_lock lock(registry.mutex);
  if (registry.static_attempts != nullptr) {
    registry.static_attempts->push_back(type);
    return false;
  }
  if (!registry.entries.emplace(type, Entry{std::move(factory), ""}).second) {
    throw std::logic_error("controller type registered twice: " + type);
  }
  return true;
}

std::unique_ptr<Controller> MakeController(const std::string& type, const ControllerContext& context,
                                           ConfigMap& options) {
  ControllerFactory factory;
  {
    Registry& registry = TheRegistry();
    std::shared_lock lock(registry.mutex);
    if (const auto it = registry.entries.find(type); it != registry.entries.end()) factory = it->second.factory;
  }
  if (!factory) {
    std::string known;
    for (const std::string& name : RegisteredControllerTypes()) known += (known.empty() ? "" : ", ") + name;
    options.Fail("type", options.KeyPath("type") + " = " + type + ". Violated constraint: one of " + known +
                             " (a plugin's types once the study names it under plugins:)");
  }
  std::unique_ptr<Controller> controller = factory(context, options);
  options.RejectUnknownKeys();
  return controller;
}

std::vector<std::string> RegisteredControllerTypes() {
  Registry& registry = TheRegistry();
  std::shared_lock lock(registry.mutex);
  std::vector<std::string> names;
  for (const auto& entry : registry.entries) names.push_back(entry.first);
  return names;
}

std::vector<std::string> ShippedControllerTypes() {
  Registry& registry = TheRegistry();
  std::shared_lock lock(registry.mutex);
  std::vector<std::string> names;
  for (const auto& entry : registry.entries) {
    if (entry.second.plugin.empty()) names.push_back(entry.first);
  }
  return names;
}

std::string PluginOfControllerType(const std::string& type) {
  Registry& registry = TheRegistry();
  std::shared_lock lock(registry.mutex);
  const auto it = registry.entries.find(type);
  return it == registry.entries.end() ? std::string() : it->second.plugin;
}

void CollectStaticRegistrations(std::vector<std::string>* attempts) {
  Registry& registry = TheRegistry();
  std::unique_lock lock(registry.mutex);
  registry.static_attempts = attempts;
}

Status RegisterPluginControllers(const std::string& plugin,
                                 const std::vector<std::pair<std::string, ControllerFactory>>& added) {
  Registry& registry = TheRegistry();
  std::unique_lock lock(registry.mutex);
  for (std::size_t i = 0; i < added.size(); ++i) {
    const std::string& type = added[i].first;
    if (type.empty() || !added[i].second) {
      return Status::BadInput("plugin " + plugin + ": registers " +
                              (type.empty() ? std::string("a controller type with an empty name")
                                            : "controller type " + type + " without a factory"));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (added[j].first == type) return Status::BadInput("plugin " + plugin + ": registers controller type " + type + " twice");
    }
    if (const auto it = registry.entries.find(type); it != registry.entries.end()) {
      return Status::BadInput("plugin " + plugin + ": controller type " + type + " is already " +
                              (it->second.plugin.empty() ? std::string("one of perch's own (shipped) types")
                                                         : "registered by plugin " + it->second.plugin) +
                              ". Violated constraint: a plugin's types are new names");
    }
  }
  for (const auto& [type, factory] : added) registry.entries.emplace(type, Entry{factory, plugin});
  return Status::Ok();
}

}  // namespace perch
