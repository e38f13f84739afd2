#pragma once
/// @file
/// The CLI's command registry. Each subcommand lives in its own cmd_<name>.cc and registers
/// itself with FOOTHOLD_COMMAND; main() builds the CLI11 app from the registry. The commands are
/// thin: they parse options, call the library and print text or one JSON object (--json).

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "foothold/core/error.h"
#include "foothold/robot/robot_model.h"

namespace foothold::cli {

/// A subcommand: `setup` adds its options to `app` and returns the action to run after parsing.
/// The action returns the exit status; it throws InputError for bad input (exit 1).
struct Command {
  std::string name;
  std::string help;
  int order;  // position in `foothold --help`
  std::function<std::function<int()>(CLI::App& app)> setup;
};

/// Adds a command to the registry (called from static initialisers).
bool RegisterCommand(Command command);
/// All registered commands, sorted by `order`.
std::vector<Command> RegisteredCommands();

/// Prints `j` as one JSON object on stdout.
void PrintJson(const nlohmann::json& j);
/// Prints `j` as one JSON object on stdout, keys in insertion order.
void PrintJson(const nlohmann::ordered_json& j);

/// Runs `parse` (the parsing or checking of an option value) and turns an InputError it throws
/// into CLI::ValidationError, which main() reports as a usage error (exit 2); the message, which
/// names the option, is kept.
template <typename Parse>
auto AsOptionError(Parse&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const InputError& e) {
    throw CLI::ValidationError(e.what());
  }
}

/// The robot of a --robot option: the paper's robot when `robot_file` is empty, else the model
/// file (JSON or YAML, LoadRobotModel), its validation warnings printed to stderr. Throws
/// InputError naming the file for a bad one.
RobotModel RobotFromOption(const std::string& robot_file);

}  // namespace foothold::cli

#define FOOTHOLD_CLI_CONCAT_INNER(a, b) a##b
#define FOOTHOLD_CLI_CONCAT(a, b) FOOTHOLD_CLI_CONCAT_INNER(a, b)
/// Registers a command: FOOTHOLD_COMMAND("fk", "leg forward kinematics", 20, SetupFk);
#define FOOTHOLD_COMMAND(name, help, order, setup_fn)                     \
  static const bool FOOTHOLD_CLI_CONCAT(foothold_registered_, __LINE__) = \
      ::foothold::cli::RegisterCommand({name, help, order, setup_fn})
