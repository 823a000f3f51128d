// walk-plan: offline walking-pattern planning. Subcommands live in cmd_<name>.cpp.
#include <exception>
#include <iostream>

#include "command_registry.hpp"

int main(int argc, char** argv) {
  CLI::App app{"walk-plan: offline walking-pattern planning (LQSI pattern generator and tools)"};
  app.require_subcommand(1);
  for (const auto& cmd : walk::plan::registeredCommands()) cmd.setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    const auto subs = app.get_subcommands();
    std::cerr << "walk-plan" << (subs.empty() ? "" : " " + subs.front()->get_name())
              << ": error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
