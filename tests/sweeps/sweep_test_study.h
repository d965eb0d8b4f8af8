// A small sweep study for the sweep tests: the paper's vehicle and plan (configs/paper_mc.yaml)
// with a grid over u0 x z0 that crosses the success boundary of both controllers. The controllers
// are pinned to the defaults before issue 13 (planned pitch, moment-first mixer, the 5 rad/s pole
// rule's gains), whose boundaries these grids were laid out to cross, and whose counts they
// recorded; the tests are about the sweep, not the law.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "engine/study/study_reader.h"
#include "tests/status_testing.h"

namespace perch {

inline const std::string kPreIssue13Options =
    "pitch_command: planned, mixer: moment_first, position_gain_Npm: 5.875, velocity_gain_Nspm: "
    "2.3499999999999996, pitch_gain_Nmprad: 0.45, pitch_rate_gain_Nmsprad: 0.048";

inline std::string SweepTestYaml(const std::string& sweep, const std::string& perturbations =
                                                              "    w0_mps: !Uniform {min: -0.05, max: 0.05}\n") {
  return "name: sweep_test\n"
         "vehicle: {mass_kg: 0.235, inertia_kgm2: 0.002, arm_length_m: 0.075, gravity_mps2: 9.82,\n"
         "          thrust_coefficient_Ns2: 0.0015, motor_gain_per_s: 20, max_thrust_ratio: 1.8}\n"
         "plan: {time_scale: 2.0, pitch_profile: cubic, initial_speed_mps: 3.0}\n"
         "controllers: [{name: GTC, type: gtc, " + kPreIssue13Options + "},\n"
         "              {name: Mod, type: mod, " + kPreIssue13Options + "}]\n"
         "monte_carlo:\n  seed: 7\n  perturbations:\n" + perturbations + "sweep:\n" + sweep;
}

inline Study LoadSweepTestStudy(const std::string& sweep) {
  Study study;
  EXPECT_TRUE(IsOk(LoadStudyFromText(SweepTestYaml(sweep), "sweep_test.yaml", &study)));
  return study;
}

}  // namespace perch
