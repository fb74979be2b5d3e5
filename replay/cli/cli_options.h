// Options several `egotwin` subcommands share: choice options parsed by the
// same table as the server's jobs, and the robot-loading options.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "replay/commands/options.h"
#include "replay/pipeline/robot_loading.h"

namespace egotwin::cli {

// A choice option (replay/commands/options.h): parsed and refused by the
// same table as the server's jobs, its names listed in --help. Target is E
// or std::optional<E>.
template <typename E, typename Target>
CLI::Option* addChoiceOption(CLI::App* cmd, const std::string& flag, Target& target, const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          flag,
          [&target, flag](const std::string& text) {
            try {
              target = replay::parseChoice<E>(flag, text);
            } catch (const replay::OptionError& e) {
              throw CLI::ValidationError(flag, e.reason());
            }
          },
          help)
      ->type_name("{" + replay::choiceList<E>() + "}");
}

// --model-source.
void addModelSourceOption(CLI::App* cmd, std::optional<twin::ModelSource>& source);
// --model-path, --allow-missing-meshes and --model-source.
void addModelOptions(CLI::App* cmd, replay::RobotRequest& r);
// --robot or --urdf (one of them required when the command runs), and the model options.
void addRobotOptions(CLI::App* cmd, replay::RobotRequest& r);

}  // namespace egotwin::cli
