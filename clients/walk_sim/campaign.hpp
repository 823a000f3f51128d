// walk-sim campaign (issues 16 and 21): many generated terrains (terrain_generator.hpp) walked in
// Bullet, with perturbations drawn per run, split into shards for a cluster scheduler, and the
// shard reports merged into one with pass rates and charts.
//
//   walk-sim campaign FILE.yaml | --robot R --seed S --count N  [--shard I/N] [--jobs J] [--out DIR]
//   walk-sim campaign ... --index I --out DIR        one run alone (the command every failure names)
//   walk-sim campaign ... --write-scenarios DIR      the scenarios as YAML (walk-scenarios runs them over DDS)
//   walk-sim campaign-merge DIR... [--out DIR]
//
// Every run is a pure function of (campaign, index): its robot is robots[index % robots.size()],
// its terrain and perturbations come from runSeed(seed, index). Shard I of N runs the indices
// i with i % N == I. The shard comes from --shard, else SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN
// of SLURM_ARRAY_TASK_COUNT, else JOB_COMPLETION_INDEX of WALK_SHARD_COUNT (Kubernetes indexed
// Job); with none the local cores run it (one worker process per core, each a shard).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "walk/scenario/scenario.hpp"
#include "walk/scenario/terrain_generator.hpp"

namespace walk::sim_tool {

// A perturbation's distribution: uniform in [min, max] (min == max: fixed). YAML: a number or [min, max].
struct Range {
  double min = 0.0, max = 0.0;
  bool given = false;
  double draw(scenario::SplitMix64& rng) const { return min == max ? min : rng.uniform(min, max); }
};

struct Perturbations {
  Range mass_error;        // fraction f: the planner's link masses x (1 + U[-f, f]) (scenario mass_error)
  Range friction;          // terrain friction coefficient (sim.friction)
  Range motor_gain_scale;  // factor on the motors' kp, kd (sim.motor_gain_scale)
  Range force_noise_N;     // F/T sensor noise (sim.force_noise_N)
  Range torque_noise_Nm;   // (sim.torque_noise_Nm)
  Range motor_delay_s;     // transport delay of the joint commands (sim.motor_delay_s), rounded to whole ms
  // Sensor bias: a magnitude b drawn per run (a number or [min, max]), then every component
  // (joint, axis, foot) its own offset uniform in [-b, b] (sim.encoder_bias_rad, ...).
  Range encoder_bias_rad;   // per joint
  Range imu_tilt_bias_rad;  // per axis of the IMU's orientation
  Range gyro_bias_rad_s;    // per axis
  Range accel_bias_m_s2;    // per axis
  Range force_bias_N;       // per foot and axis
  Range torque_bias_Nm;     // per foot and axis
  // A push on the pelvis: a velocity change of impulse / robot mass at a time drawn over the walk.
  Range push_impulse_Ns;
  Range push_time_fraction{0.2, 0.8, false};  // of the gait's duration
  std::string push_direction = "any";         // any, forward, backward, left, right, sideways
};

struct CampaignSpec {
  std::string name = "campaign";
  std::string file;                // the campaign file ("" when from flags)
  std::vector<std::string> robots;
  int count = 0;
  std::uint64_t seed = 1;
  scenario::TerrainGeneratorSettings terrain;
  Perturbations perturbations;
  // `envelope:` overrides of the robots' capability envelopes (scenario::EnvelopeOverride; NaN
  // keeps the robot's): the generator draws within them and each scenario carries them as its
  // `envelope:` key, so a campaign can measure beyond the robot's stated envelope.
  scenario::EnvelopeOverride envelope;
  bool envelope_given = false;
  // The campaign's identity in shard reports (a hash of everything above except `file`).
  std::string digest() const;
  nlohmann::json toJson() const;
  // The command that re-runs index i alone.
  std::string rerunCommand(int index, const std::string& out_dir) const;
};

// Parses a campaign file (format: docs/SCENARIOS.md "Campaigns"); throws std::invalid_argument
// naming the file and the key.
CampaignSpec loadCampaign(const std::string& path);

struct Shard {
  int index = 0, count = 1;
  std::string source;  // "--shard", "SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"
};
// "I/N" with 0 <= I < N; throws std::invalid_argument naming the text.
Shard parseShard(const std::string& text);
// From the scheduler's environment, or nothing.
std::optional<Shard> shardFromEnvironment();
// The indices of shard s among count runs (i % N == I).
std::vector<int> shardIndices(int count, const Shard& s);

// One run: the generated scenario walked in Bullet (the result JSON of the report's `runs`).
nlohmann::json runCampaignIndex(const CampaignSpec& spec, int index, const std::string& out_dir,
                                bool plots = false);
// The generated scenario of index i (YAML with the perturbations as scenario keys).
scenario::GeneratedScenario campaignScenario(const CampaignSpec& spec, int index);

// Runs one shard and writes DIR/shard-I-of-N.json. Returns the number of failed runs.
int runShard(const CampaignSpec& spec, const Shard& shard, const std::string& out_dir);

// Runs every index with `jobs` worker processes (fork), each writing its shard, then merges.
// Returns the exit code (0: every run passed and no index missing).
int runLocal(const CampaignSpec& spec, int jobs, const std::string& out_dir);

// Merges the shard reports (shard-*.json) found in the folders: checks they are one campaign,
// notices missing and duplicated indices, writes DIR/report.json and the charts, prints a summary.
// Returns 0 when complete and every run passed, 1 when a run failed, 2 when indices are missing
// or a duplicated index has different results.
int mergeShards(const std::vector<std::string>& dirs, const std::string& out_dir);

// The per-index part of a run result that must be identical on any machine (no timing).
nlohmann::json deterministicPart(const nlohmann::json& run);

}  // namespace walk::sim_tool
