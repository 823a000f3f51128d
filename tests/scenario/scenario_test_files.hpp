#pragma once
// The suite (scenarios/*.yaml, walked by walk-scenarios) and the open scenarios that do not pass
// yet (scenarios/open/*.yaml, scenarios/open/README.md): both must load and plan.
#include <string>
#include <vector>

#include "walk/scenario/scenario.hpp"

namespace walk::test {

inline std::vector<std::string> shippedAndOpenScenarioFiles() {
  std::vector<std::string> files = scenario::listScenarioFiles(scenario::scenarioDir());
  const std::vector<std::string> open = scenario::listScenarioFiles(scenario::scenarioDir() + "/open");
  files.insert(files.end(), open.begin(), open.end());
  return files;
}

}  // namespace walk::test
