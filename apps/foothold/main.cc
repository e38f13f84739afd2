// foothold: the command-line front end. Each subcommand is in its own cmd_<name>.cc.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <iostream>
#include <limits>
#include <new>
#include <sstream>
#include <string>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/shipped_data.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/urdf_robot.h"

namespace foothold::cli {
namespace {
std::vector<Command>& Registry() {
  static std::vector<Command> registry;
  return registry;
}
}  // namespace

bool RegisterCommand(Command command) {
  Registry().push_back(std::move(command));
  return true;
}

std::vector<Command> RegisteredCommands() {
  auto commands = Registry();
  std::stable_sort(commands.begin(), commands.end(),
                   [](const Command& a, const Command& b) { return a.order < b.order; });
  return commands;
}

void PrintJson(const nlohmann::json& j) {
  std::cout << j.dump(2) << std::endl;
}
void PrintJson(const nlohmann::ordered_json& j) {
  std::cout << j.dump(2) << std::endl;
}

RobotModel RobotFromOption(const std::string& robot_file, MissingStance missing) {
  if (robot_file.empty()) return RobotModel::Paper();
  RobotModel model = LoadRobotModel(robot_file, missing);
  for (const std::string& w : model.ValidationWarnings()) {
    std::cerr << "foothold: warning: robot '" << robot_file << "': " << w << "\n";
  }
  const UrdfRobot* urdf = model.kinematics->Urdf();
  if (urdf != nullptr && urdf->stance_proposed) {
    std::cerr << "foothold: note: robot '" << robot_file << "': no stance file beside it; the "
              << "stance is proposed from the URDF (`foothold robot " << robot_file
              << " --stance-out " << StanceFileFor(robot_file) << "` writes it to edit)\n";
  }
  return model;
}

CLI::Validator IntRange(long long min, long long max) {
  // An int option bounded only below reads "at least MIN".
  const std::string range = max == std::numeric_limits<int>::max()
                                ? "at least " + std::to_string(min)
                                : "from " + std::to_string(min) + " to " + std::to_string(max);
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        long long value = 0;
        const char* last = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), last, value);
        if (ec != std::errc() || ptr != last || value < min || value > max) {
          return "must be a whole number " + range + ", got '" + text + "'";
        }
        return {};
      },
      "INT " + range);
}

CLI::Validator FiniteIn(double lo, double hi, bool open_lo) {
  std::ostringstream range;
  range << "a finite number in " << (open_lo ? "(" : "[") << lo << ", " << hi << "]";
  if (hi == std::numeric_limits<double>::max()) {
    range.str("");
    range << "a finite number " << (open_lo ? "> " : ">= ") << lo;
    if (lo == -hi) range.str("a finite number");
  }
  return CLI::Validator(
      [lo, hi, open_lo, text = range.str()](std::string& value) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(value, v) || !std::isfinite(v) || v < lo || v > hi ||
            (open_lo && v == lo)) {
          return "'" + value + "' is not " + text;
        }
        return {};
      },
      range.str());
}

CLI::Option* AddSeedOption(CLI::App& app, std::uint64_t& seed, const std::string& help,
                           const std::string& name) {
  // CLI11 reads "-1" into an unsigned integer as 2^64 - 1: only plain digits are a seed.
  const CLI::Validator digits(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* last = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), last, value);
        if (text.empty() || text.front() == '-' || ec != std::errc() || ptr != last) {
          return "the seed must be a whole number from 0 to 18446744073709551615, got '" + text +
                 "'";
        }
        return {};
      },
      "UINT64");
  return app.add_option(name, seed, help + "; 0 to 18446744073709551615")->check(digits);
}

}  // namespace foothold::cli

namespace {

// "fk, ik, ...": the subcommand names in `foothold --help` order.
std::string SubcommandList() {
  std::string names;
  for (const auto& command : foothold::cli::RegisteredCommands()) {
    names += (names.empty() ? "" : ", ") + command.name;
  }
  return names;
}

// The CMake option that builds `name` when this build left that subcommand out (its optional part
// is off; FOOTHOLD_LEFT_OUT_COMMANDS, "scan:FOOTHOLD_WITH_SIM,..."), else empty.
std::string LeftOutBy(const std::string& name) {
  const std::string list = FOOTHOLD_LEFT_OUT_COMMANDS;
  std::size_t start = 0;
  while (start < list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, end - start);
    const std::size_t colon = item.find(':');
    if (item.substr(0, colon) == name) return item.substr(colon + 1);
    start = end + 1;
  }
  return {};
}

bool IsSubcommand(const std::string& name) {
  for (const auto& command : foothold::cli::RegisteredCommands()) {
    if (command.name == name) return true;
  }
  return false;
}

// What --version prints: the version, this program, and where it found the shipped robots and
// default weights (docs/ARCHITECTURE.md, "Shipped data").
std::string VersionText() {
  std::string robots, weights = foothold::DefaultWeightsPath();
  try {
    robots = foothold::ShippedRobotsDir();
  } catch (const foothold::InputError& e) {
    robots = std::string("none: ") + e.what();
  }
  if (weights.empty()) weights = "none";
  return "foothold 0.1.0\nprogram: " + foothold::LoadedModulePath() + "\nrobots: " + robots +
         "\ndefault weights: " + weights;
}

// An error message on stderr; returns `status`.
int Fail(const char* what, int status) {
  std::cerr << "foothold: error: " << what << "\n";
  return status;
}

}  // namespace

// Exit status: 0 success; 2 bad usage (unknown subcommand or option, missing required option,
// bad option value: UsageError and CLI11's errors); 1 bad input data (every other InputError:
// a file missing, malformed, too large or inconsistent) and any other failure.
int main(int argc, char** argv) {
  using namespace foothold;
  CLI::App app{"foothold: learned foothold selection for quadruped robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", VersionText);
  // Every option's --help line shows its default value ("--ahead FLOAT=0.1"); subcommands copy
  // these option defaults when they are added below.
  app.option_defaults()->always_capture_default();
  std::function<int()> action;
  std::vector<std::pair<CLI::App*, std::function<std::function<int()>(CLI::App&)>>> subs;
  for (const auto& command : cli::RegisteredCommands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.help);
    auto run = command.setup(*sub);
    // A required option's value is always given: its captured default would only mislead.
    for (CLI::Option* option : sub->get_options()) {
      if (option->get_required()) option->default_str("");
    }
    sub->callback([&action, run] { action = run; });
  }
  if (argc > 1 && argv[1][0] != '-' && !IsSubcommand(argv[1])) {
    if (const std::string option = LeftOutBy(argv[1]); !option.empty()) {
      const std::string message = std::string("'") + argv[1] +
                                  "' is left out of this build of foothold (configured with -D" +
                                  option + "=OFF); configure with -D" + option + "=ON to build it";
      return Fail(message.c_str(), 2);
    }
    const std::string message = std::string("'") + argv[1] +
                                "' is not a subcommand; the subcommands are " + SubcommandList() +
                                " (foothold --help)";
    return Fail(message.c_str(), 2);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RequiredError& e) {
    if (app.get_subcommands().empty()) {
      const std::string message = "a subcommand is required; the subcommands are " +
                                  SubcommandList() + " (foothold --help)";
      return Fail(message.c_str(), 2);
    }
    return Fail(e.what(), 2);
  } catch (const CLI::ParseError& e) {
    return Fail(e.what(), 2);
  }
  try {
    return action ? action() : 2;
  } catch (const UsageError& e) {
    return Fail(e.what(), 2);
  } catch (const InputError& e) {
    return Fail(e.what(), 1);
  } catch (const CLI::ParseError& e) {
    return Fail(e.what(), 2);
  } catch (const std::bad_alloc&) {
    // Every limit is checked before allocating (docs/RELIABILITY.md); this is what is left when
    // the machine, or a limit set on the process, gives less memory than the inputs need.
    return Fail(
        "out of memory: the inputs need more memory than the process may allocate (a "
        "limit set on it, or a machine smaller than the limits of docs/RELIABILITY.md "
        "assume)",
        1);
  } catch (const std::exception& e) {
    return Fail(e.what(), 1);
  }
}
