// Seeded terrain generator (issue 16): random stairs (up and down), ramps (up and down), blocks
// (across the path and under one foot), platforms, ledges (a step off the start platform) and
// overhead bars along +x, and a route over them, all within the robot's capability envelope
// (gait::CapabilityEnvelope). A generated scenario is a pure function of (settings, seed, index):
// the random numbers come from SplitMix64 and are turned into doubles by integer arithmetic, so
// the same index gives the same terrain on any machine and standard library. The scenario is
// written as scenario YAML (docs/SCENARIOS.md) and parsed back, so what walk-sim runs is exactly
// what `walk-scenarios` runs from the written file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"

namespace walk::scenario {

enum class FeatureKind { stairs, ramp, block, block_one_foot, platform, ledge, overhead_bar };
const char* featureKindName(FeatureKind kind);  // "stairs", "ramp", ..., "overhead_bar"
// Throws std::invalid_argument naming the value and the known names.
FeatureKind parseFeatureKind(const std::string& name);
std::vector<FeatureKind> allFeatureKinds();

// A deterministic random stream (SplitMix64); uniform() is a + (b - a) * k / 2^53 for a 53-bit k.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform(double a, double b);  // in [a, b)
  int uniformInt(int lo, int hi);      // in [lo, hi]
 private:
  std::uint64_t state_;
};

// The seed of run `index` of a campaign seeded with `seed` (a mix of both: neighbouring indices
// and seeds give unrelated streams).
std::uint64_t runSeed(std::uint64_t seed, std::uint64_t index);

struct TerrainGeneratorSettings {
  std::vector<FeatureKind> kinds = allFeatureKinds();  // drawn with equal chance
  int min_features = 1, max_features = 2;             // per terrain, one after the other along +x
  // Step heights (stairs, blocks, platforms, ledges) in [min, max] x the envelope's largest step
  // (up, and down for descents); ramp angles in [min, max] x the steepest ramp.
  double min_height_fraction = 0.25, max_height_fraction = 1.0;
  double min_ramp_fraction = 0.25, max_ramp_fraction = 1.0;
  // Stair treads in [min, max] x the envelope's shortest tread.
  double min_tread_fraction = 1.2, max_tread_fraction = 1.8;
  int min_stairs = 2, max_stairs = 3;                 // steps per flight
  // Overhead bars: the underside at [1, max] x the envelope's lowest clearance above the ground.
  double max_clearance_fraction = 1.15;
};

// What a generated terrain holds, for the report and the charts.
struct GeneratedFeature {
  FeatureKind kind = FeatureKind::stairs;
  double x_begin_m = 0.0, x_end_m = 0.0;  // along the route
  double step_up_m = 0.0, step_down_m = 0.0;  // largest single step up / down the feature asks
  double ramp_up_deg = 0.0, ramp_down_deg = 0.0;
  double tread_m = 0.0;                   // stairs, blocks: level length along the route
  double clearance_m = 0.0;               // overhead bar: underside above the ground
  std::string side;                       // block_one_foot: "left" or "right"
};

struct GeneratedScenario {
  std::string name;
  std::uint64_t run_seed = 0;
  std::vector<GeneratedFeature> features;
  double max_step_up_m = 0.0, max_step_down_m = 0.0, max_ramp_deg = 0.0;
  std::string yaml;  // the scenario file
};

// The walk options a generated route uses: the server's request defaults of the robot (profile,
// else derived from the leg; `cog_height` in terrain mode).
struct GeneratorWalk {
  gait::PlanDefaults timing;
  double cog_height_m = 0.0;
};
// The robot profile's request defaults, else derivedWalkDefaults: the timing and COG height of a
// route or footstep request that gives none (the server's session, a scenario's route, campaigns).
GeneratorWalk requestWalkDefaults(const RobotRequestDefaults& profile, const gait::GaitLimits& limits);
GeneratorWalk requestWalkDefaults(const Model& model, const gait::GaitLimits& limits);

// Scenario `index` of a campaign: robot (name or URDF path, written as `robot:`), the robot's
// limits (envelope, geometry) and walk defaults, the settings and the campaign seed.
// Extra YAML (perturbations as scenario keys: `mass_error`, `sim`) is appended verbatim.
GeneratedScenario generateScenario(const std::string& robot, const gait::GaitLimits& limits,
                                   const GeneratorWalk& walk, const TerrainGeneratorSettings& settings,
                                   std::uint64_t seed, std::uint64_t index, const std::string& name_prefix = "campaign",
                                   const std::string& extra_yaml = "");

}  // namespace walk::scenario
