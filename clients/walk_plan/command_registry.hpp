// Subcommands of walk-plan register themselves here (one static CommandRegistration per
// cmd_<name>.cpp), so adding a subcommand touches no other file.
//
//   namespace { void setup(CLI::App& app) { auto* sub = app.add_subcommand("x", "..."); ... } }
//   static walk::plan::CommandRegistration reg("x", setup);
//
// A subcommand's callback reports failure by throwing (std::exception): main prints
// "walk-plan <name>: error: <what>" and exits with status 1.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace walk::plan {

using CommandSetup = void (*)(CLI::App& app);

struct RegisteredCommand {
  std::string name;
  CommandSetup setup;
};

// All registered subcommands, sorted by name.
std::vector<RegisteredCommand> registeredCommands();

struct CommandRegistration {
  CommandRegistration(const char* name, CommandSetup setup);
};

}  // namespace walk::plan
