// Shared by the tests and the benchmark: where the vendor models are, and
// loading them.
#pragma once

#include <functional>
#include <memory>
#include <random>
#include <string>

#include "twin/robot_config.h"
#include "twin/robot_model.h"

namespace egotwin::test {

// EGOTWIN_VENDOR_MODELS, else shared/models beside the checkout; "" when absent.
std::string vendorModels();
std::string vendorFile(const std::string& relative);  // "" when absent
std::string assetsDir();
std::string egotwinBinary();

// Loads a vendor URDF, cached per name.
std::shared_ptr<const twin::RobotModel> vendorUrdf(const std::string& relative);
// Loads a preset on the embedded or the vendor models (those through the
// vendor model path), cached per name and source.
std::shared_ptr<const twin::RobotModel> preset(
    const std::string& name, twin::ModelSource source = twin::ModelSource::kEmbedded);
// The same preset, read and compiled afresh (for timing the load).
std::shared_ptr<const twin::RobotModel> loadPreset(
    const std::string& name, twin::ModelSource source = twin::ModelSource::kEmbedded);

// Uniform inside the limits, `margin` (a fraction of each range) away from
// them; continuous joints in [-pi, pi]; mimic followers set from their leaders.
Eigen::VectorXd randomConfiguration(const twin::RobotModel& m, std::mt19937& rng, double margin = 0);

// Runs a command; returns its exit status and fills `output` with stdout+stderr.
int run(const std::string& command, std::string& output);

// `s` as one word of a POSIX shell command, whatever it holds.
std::string shellQuote(const std::string& s);

// What f throws, as its what(); "" when it throws nothing.
std::string errorOf(const std::function<void()>& f);

}  // namespace egotwin::test

// Skips the test, with the reason, when the vendor models are not present.
#define EGOTWIN_REQUIRE_VENDOR()                                                          \
  do {                                                                                    \
    if (::egotwin::test::vendorModels().empty())                                          \
      GTEST_SKIP() << "vendor models not found: set EGOTWIN_VENDOR_MODELS to the folder " \
                      "holding galaxea_r1pro/, tesollo_dg5f/ and inspire_rh56_unitree/";  \
  } while (0)
