// Controller variants by name: each variant's .cc registers a factory with
// PERCH_REGISTER_CONTROLLER("type", Factory), and every study can then name it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "controllers/controller.h"
#include "engine/core/config_reader.h"
#include "engine/core/status.h"
#include "engine/core/flight_computer.h"
#include "engine/core/vehicle.h"

namespace perch {

// What a factory may use: the nominal vehicle (never a dispersed sample's), the study's nominal
// plan (built before the controllers, e.g. for gains scheduled along it) and the variant's own
// options map, which it must read completely (ConfigMap::RejectUnknownKeys), and the flight
// computer the entry runs on (a law with memory may discretise it at the computer's ticks).
struct ControllerContext {
  VehicleParams nominal;
  const Plan* plan = nullptr;
  FlightComputer flight_computer;  // continuous unless the entry (or the study) names a rate
};
using ControllerFactory = std::function<std::unique_ptr<Controller>(const ControllerContext&, ConfigMap& options)>;

// Returns true so it can initialise a namespace-scope variable (static registration). Only for the
// types perch ships: a plugin adds its own in its entry point (controllers/plugin.h).
bool RegisterController(const std::string& type, ControllerFactory factory);
// Throws ConfigError (via options.Fail) for an unknown type.
std::unique_ptr<Controller> MakeController(const std::string& type, const ControllerContext& context,
                                           ConfigMap& options);
std::vector<std::string> RegisteredControllerTypes();  // shipped and loaded plugins' types
// The types perch itself ships: the ones the study format and the schema document.
std::vector<std::string> ShippedControllerTypes();
// The plugin file that added `type` (as loaded: absolute); empty for a shipped or unknown type.
std::string PluginOfControllerType(const std::string& type);

// For the plugin loader (controllers/plugin_loader.cc). While `attempts` is set, RegisterController
// registers nothing and appends the type to it (a plugin's static initialisers, run inside dlopen);
// nullptr ends the collection.
void CollectStaticRegistrations(std::vector<std::string>* attempts);
// Registers a plugin's types, all or none: BadInput naming `plugin` for an empty name, a type added
// twice, or one that a shipped type or another plugin already has.
Status RegisterPluginControllers(const std::string& plugin,
                                 const std::vector<std::pair<std::string, ControllerFactory>>& added);

}  // namespace perch

#define PERCH_CONTROLLER_CONCAT_(a, b) a##b
#define PERCH_CONTROLLER_CONCAT(a, b) PERCH_CONTROLLER_CONCAT_(a, b)
#define PERCH_REGISTER_CONTROLLER(type, factory) \
  static const bool PERCH_CONTROLLER_CONCAT(perch_registered_controller_, __LINE__) = \
      ::perch::RegisterController(type, factory)
