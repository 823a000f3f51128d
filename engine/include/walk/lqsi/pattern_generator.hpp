// The pattern generators of chapter 4, one name for the offline planner (offline_planner.hpp),
// the walking controller (ControllerOptions::pattern) and scenario files (controller: pattern):
// lqsi (the varying-height LQSI, 4-23..4-41), preview (the constant-height cart-table preview
// servo, section 4.3), tracking and modified (the optimal-tracking baselines, offline only).
#pragma once

#include <string>

namespace walk::lqsi {

enum class PatternGenerator { lqsi, preview, tracking, modified };

// "lqsi", "preview", "tracking", "modified".
const char* patternGeneratorName(PatternGenerator p);

// The inverse of patternGeneratorName; throws std::invalid_argument naming the text otherwise.
PatternGenerator parsePatternGenerator(const std::string& name);

}  // namespace walk::lqsi
