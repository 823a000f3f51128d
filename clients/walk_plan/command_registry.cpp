// Registry of walk-plan subcommands (filled by static CommandRegistration objects).
#include "command_registry.hpp"

#include <algorithm>

namespace walk::plan {

namespace {
std::vector<RegisteredCommand>& registry() {
  static std::vector<RegisteredCommand> commands;  // function-local: safe during static init
  return commands;
}
}  // namespace

CommandRegistration::CommandRegistration(const char* name, CommandSetup setup) {
  registry().push_back({name, setup});
}

std::vector<RegisteredCommand> registeredCommands() {
  std::vector<RegisteredCommand> out = registry();
  std::sort(out.begin(), out.end(),
            [](const RegisteredCommand& a, const RegisteredCommand& b) { return a.name < b.name; });
  return out;
}

}  // namespace walk::plan
