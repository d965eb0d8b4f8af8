// A small sweep study for the sweep tests: the paper's vehicle and plan (configs/paper_mc.yaml)
// with a grid over u0 x z0 that crosses the success boundary of both controllers.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "engine/study_reader.h"

namespace perch {

inline std::string SweepTestYaml(const std::string& sweep, const std::string& perturbations =
                                                              "    w0_mps: !Uniform {min: -0.05, max: 0.05}\n") {
  return "name: sweep_test\n"
         "vehicle: {mass_kg: 0.235, inertia_kgm2: 0.002, arm_length_m: 0.075, gravity_mps2: 9.82,\n"
         "          thrust_coefficient_Ns2: 0.0015, motor_gain_per_s: 20, max_thrust_ratio: 1.8}\n"
         "plan: {time_scale: 2.0, pitch_profile: cubic, initial_speed_mps: 3.0}\n"
         "controllers: [{name: GTC, type: gtc}, {name: Mod, type: mod}]\n"
         "monte_carlo:\n  seed: 7\n  perturbations:\n" + perturbations + "sweep:\n" + sweep;
}

inline Study LoadSweepTestStudy(const std::string& sweep) {
  Study study;
  std::string error;
  EXPECT_TRUE(LoadStudyFromText(SweepTestYaml(sweep), "sweep_test.yaml", &study, &error)) << error;
  return study;
}

}  // namespace perch
