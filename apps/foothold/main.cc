// foothold: the command-line front end. Each subcommand is in its own cmd_<name>.cc.
#include <exception>
#include <iostream>

#include "command.h"
#include "foothold/core/error.h"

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

RobotModel RobotFromOption(const std::string& robot_file) {
  if (robot_file.empty()) return RobotModel::Paper();
  RobotModel model = LoadRobotModel(robot_file);
  for (const std::string& w : model.ValidationWarnings()) {
    std::cerr << "foothold: warning: robot model file '" << robot_file << "': " << w << "\n";
  }
  return model;
}

}  // namespace foothold::cli

int main(int argc, char** argv) {
  using namespace foothold;
  CLI::App app{"foothold: learned foothold selection for quadruped robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "foothold 0.1.0");
  std::function<int()> action;
  std::vector<std::pair<CLI::App*, std::function<std::function<int()>(CLI::App&)>>> subs;
  for (const auto& command : cli::RegisteredCommands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.help);
    auto run = command.setup(*sub);
    sub->callback([&action, run] { action = run; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "foothold: error: " << e.what() << "\n";
    return 2;
  }
  try {
    return action ? action() : 2;
  } catch (const InputError& e) {
    std::cerr << "foothold: error: " << e.what() << "\n";
    return 1;
  } catch (const CLI::ParseError& e) {
    std::cerr << "foothold: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "foothold: error: " << e.what() << "\n";
    return 1;
  }
}
