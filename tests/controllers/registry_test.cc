// Tests for controllers/registry.h: the shipped variants are registered (the library is linked
// whole), a registered factory receives the nominal vehicle and its own options, unknown types and
// unread options are rejected with file, line and key, and a type cannot be registered twice.
#include "controllers/registry.h"

#include <memory>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace perch {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

// A variant registered by this test: thrust = its "thrust_N" option, moment = the nominal mass
// (so the test can see which vehicle the factory was given).
class EchoController : public Controller {
 public:
  EchoController(double thrust_N, double mass_kg) : thrust_N_(thrust_N), mass_kg_(mass_kg) {}
  ControlOutput Compute(double, const State&, const Plan&) const override {
    ControlOutput out;
    out.command = {thrust_N_, mass_kg_};
    return out;
  }

 private:
  double thrust_N_, mass_kg_;
};

std::unique_ptr<Controller> MakeEcho(const ControllerContext& context, ConfigMap& options) {
  double thrust_N = 1.0;
  options.Read("thrust_N", &thrust_N);
  return std::make_unique<EchoController>(thrust_N, context.nominal.mass_kg);
}

PERCH_REGISTER_CONTROLLER("registry_test_echo", MakeEcho);

struct Options {
  explicit Options(const std::string& text)
      : resolved(YAML::NodeType::Map),
        map(ParseYaml(text, "c.yaml"), "controllers[0]", std::make_shared<const std::string>("c.yaml"), resolved) {
    std::string type;
    map.Read("type", &type);  // as the study loader does before MakeController
  }
  YAML::Node resolved;
  ConfigMap map;
};

TEST(RegistryTest, ShippedVariantsAreRegistered) {
  const std::vector<std::string> types = RegisteredControllerTypes();
  EXPECT_THAT(types, Contains("gtc"));
  EXPECT_THAT(types, Contains("mod"));
  EXPECT_THAT(types, Contains("registry_test_echo"));
}

TEST(RegistryTest, FactoryGetsTheNominalVehicleAndItsOptions) {
  Options options("type: registry_test_echo\nthrust_N: 2.5\n");
  VehicleParams nominal;
  nominal.mass_kg = 0.3;
  const std::unique_ptr<Controller> c = MakeController("registry_test_echo", ControllerContext{nominal, nullptr, {}}, options.map);
  ASSERT_NE(c, nullptr);
  Plan plan;  // unused by the echo
  const ControlOutput out = c->Compute(0.0, State{}, plan);
  EXPECT_EQ(out.command.thrust_N, 2.5);
  EXPECT_EQ(out.command.moment_Nm, 0.3);
  EXPECT_EQ(options.resolved["thrust_N"].as<std::string>(), "2.5");
}

TEST(RegistryTest, RejectsUnknownType) {
  Options options("name: X\ntype: pid\n");
  try {
    MakeController("pid", ControllerContext{}, options.map);
    FAIL() << "accepted an unknown type";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()),
                HasSubstr("c.yaml:2: controllers[0].type = pid. Violated constraint: one of gtc, mod"));
  }
}

TEST(RegistryTest, RejectsOptionsTheFactoryDidNotRead) {
  Options options("type: registry_test_echo\nthrust_N: 2\nthrust: 3\n");
  try {
    MakeController("registry_test_echo", ControllerContext{}, options.map);
    FAIL() << "accepted an unread key";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("c.yaml:3: unknown key controllers[0].thrust"));
  }
}

TEST(RegistryTest, RegisteringATypeTwiceIsAProgrammerError) {
  EXPECT_THROW(RegisterController("gtc", MakeEcho), std::logic_error);
}

}  // namespace
}  // namespace perch
