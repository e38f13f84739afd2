#pragma once
/// @file
/// The CLI's command registry. Each subcommand lives in its own cmd_<name>.cc and registers
/// itself with FOOTHOLD_COMMAND; main() builds the CLI11 app from the registry. The commands are
/// thin: they parse options, call the library and print text or one JSON object (--json).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/robot/robot_model.h"

namespace foothold::cli {

/// A subcommand: `setup` adds its options to `app` and returns the action to run after parsing.
/// The action returns the exit status; it throws UsageError for a bad option value (exit 2) and
/// InputError for bad input data (exit 1).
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

/// The robot of a --robot option: the paper's robot when `robot_file` is empty, else the model
/// file (JSON or YAML, LoadRobotModel), its validation warnings printed to stderr. Throws
/// InputError naming the file for a bad one. With MissingStance::kPropose (fk, ik, robot) a
/// URDF without its stance file gets a proposed stance, and a note on stderr says so.
RobotModel RobotFromOption(const std::string& robot_file,
                           MissingStance missing = MissingStance::kRefuse);

/// The help of every --robot option.
inline constexpr const char* kRobotOptionHelp =
    "robot: paper, go1, anymal_c, a URDF (.urdf with its .stance.yaml beside it; fk, ik and robot "
    "propose a stance without one), a stance file "
    "(.stance.yaml) or a model file (.json, .yaml) of the paper's kinematics; default paper";

/// Adds the seed option `name` (e.g. "--seed") to `app`, bound to `seed`: a whole number from 0
/// to 18446744073709551615 (2^64 - 1), stated in the help after `help`. A negative, fractional or
/// larger value is a usage error (CLI11 ValidationError, exit 2) naming the option.
CLI::Option* AddSeedOption(CLI::App& app, std::uint64_t& seed, const std::string& help,
                           const std::string& name = "--seed");

/// A CLI11 check for an integer option: the value is a whole number from `min` to `max`. A bad
/// value is a usage error (CLI11 ValidationError, exit 2) naming the option and the range.
CLI::Validator IntRange(long long min, long long max);

/// A CLI11 check for a number option: a finite number in [lo, hi] (> lo when `open_lo`); its help
/// type reads "FLOAT:a finite number ...". A bad value is a usage error (CLI11 ValidationError,
/// exit 2) naming the option; CLI::Range alone lets NaN through.
CLI::Validator FiniteIn(double lo, double hi, bool open_lo = false);

/// A CLI11 check that an option's value is not empty: `--robot ""` is an error naming the option,
/// not the option's default.
inline CLI::Validator NonEmptyValue() {
  return CLI::Validator(
      [](std::string& value) { return value.empty() ? std::string("the value is empty") : ""; }, "",
      "non-empty");
}

/// Largest |--heading| [deg]: a million degrees, far beyond any use; beyond it the conversion to
/// radians overflows (1e308 deg) or loses the angle's fraction of a turn.
inline constexpr double kMaxHeadingDeg = 1e6;

/// A CLI11 check for a --heading option [deg]: a finite number within +-kMaxHeadingDeg (the same
/// check everywhere).
inline CLI::Validator FiniteHeading() {
  return FiniteIn(-kMaxHeadingDeg, kMaxHeadingDeg);
}

/// Runs `parse`, a library parse of a value that is read both from files and from options (a
/// leg name, a number list, a strategy: an InputError, bad data, when it comes from a file), and
/// rethrows its InputError as UsageError: from an option, a bad value exits with 2. The option
/// structs' Validate() throw UsageError themselves (error.h) and need no wrapping.
template <typename Parse>
auto ParseOptionValue(Parse&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const UsageError&) {
    throw;
  } catch (const InputError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace foothold::cli

#define FOOTHOLD_CLI_CONCAT_INNER(a, b) a##b
#define FOOTHOLD_CLI_CONCAT(a, b) FOOTHOLD_CLI_CONCAT_INNER(a, b)
/// Registers a command: FOOTHOLD_COMMAND("fk", "leg forward kinematics", 20, SetupFk);
#define FOOTHOLD_COMMAND(name, help, order, setup_fn)                     \
  static const bool FOOTHOLD_CLI_CONCAT(foothold_registered_, __LINE__) = \
      ::foothold::cli::RegisterCommand({name, help, order, setup_fn})
