// walk-sim campaign and campaign-merge (campaign.hpp).
#include "campaign.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <thread>

#include "sim_output.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/plot/png_plot.hpp"
#include "walk/scenario/report.hpp"
#include "walk/scenario/scenario_run.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace walk::sim_tool {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

double number(const YAML::Node& n, const std::string& where) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) fail(where, "is not a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(where, "'" + (n.IsScalar() ? n.Scalar() : std::string("(not a scalar)")) + "' is not a number");
  }
}

Range range(const YAML::Node& n, const std::string& where, double lo, double hi) {
  Range r;
  r.given = true;
  if (n.IsSequence()) {
    if (n.size() != 2) fail(where, "must be a number or [min, max]");
    r.min = number(n[0], where + "[0]");
    r.max = number(n[1], where + "[1]");
  } else {
    r.min = r.max = number(n, where);
  }
  if (r.min > r.max) fail(where, "min " + num(r.min) + " is above max " + num(r.max));
  if (r.min < lo || r.max > hi) fail(where, "must lie in [" + num(lo) + ", " + num(hi) + "]");
  return r;
}

void rejectUnknown(const YAML::Node& map, const std::string& where, const std::set<std::string>& known) {
  if (!map.IsMap()) fail(where, "must be a mapping");
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (!known.count(k)) {
      std::string list;
      for (const auto& x : known) list += (list.empty() ? "" : ", ") + x;
      fail(where + ": '" + k + "'", "unknown key (known: " + list + ")");
    }
  }
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

json rangeJson(const Range& r) { return r.given ? json::array({r.min, r.max}) : json(nullptr); }

json envelopeJson(const scenario::EnvelopeOverride& e, bool given) {
  if (!given) return nullptr;
  json j = json::object();
  for (auto [v, key] : {std::pair{e.max_step_up_m, "max_step_up_m"}, {e.max_step_down_m, "max_step_down_m"},
                        {e.max_ramp_deg, "max_ramp_deg"}, {e.min_tread_m, "min_tread_m"},
                        {e.min_overhead_clearance_m, "min_overhead_clearance_m"},
                        {e.max_mean_zmp_error_m, "max_mean_zmp_error_m"}})
    if (std::isfinite(v)) j[key] = v;
  return j;
}

std::string envelopeYaml(const scenario::EnvelopeOverride& e) {
  std::string y;
  for (auto [v, key] : {std::pair{e.max_step_up_m, "max_step_up_m"}, {e.max_step_down_m, "max_step_down_m"},
                        {e.max_ramp_deg, "max_ramp_deg"}, {e.min_tread_m, "min_tread_m"},
                        {e.min_overhead_clearance_m, "min_overhead_clearance_m"},
                        {e.max_mean_zmp_error_m, "max_mean_zmp_error_m"}})
    if (std::isfinite(v)) y += (y.empty() ? "" : ", ") + std::string(key) + ": " + std::to_string(v);
  return "envelope: {" + y + "}\n";
}

// The robot's model and limits, loaded once per process and robot.
struct RobotData {
  std::unique_ptr<Model> model;
  gait::GaitLimits limits;
  scenario::GeneratorWalk walk;
};
const RobotData& robotData(const std::string& robot) {
  static std::map<std::string, RobotData> cache;
  auto it = cache.find(robot);
  if (it != cache.end()) return it->second;
  RobotData d;
  d.model = std::make_unique<Model>(loadRobot(robot));
  d.limits = gait::gaitLimitsFromModel(*d.model);
  d.walk = scenario::requestWalkDefaults(*d.model, d.limits);
  return cache.emplace(robot, std::move(d)).first->second;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

long maxRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace

namespace {

// The perturbations added by issue 21's second part, as (key, range); in the digest only when
// given, so that the digests of campaigns without them stay what they were.
std::vector<std::pair<const char*, const Range*>> laterPerturbations(const Perturbations& p) {
  return {{"motor_delay_s", &p.motor_delay_s},       {"encoder_bias_rad", &p.encoder_bias_rad},
          {"imu_tilt_bias_rad", &p.imu_tilt_bias_rad}, {"gyro_bias_rad_s", &p.gyro_bias_rad_s},
          {"accel_bias_m_s2", &p.accel_bias_m_s2},   {"force_bias_N", &p.force_bias_N},
          {"torque_bias_Nm", &p.torque_bias_Nm}};
}

}  // namespace

std::string CampaignSpec::digest() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a(toJson().dump())));
  return buf;
}

json CampaignSpec::toJson() const {
  json kinds = json::array();
  for (auto k : terrain.kinds) kinds.push_back(scenario::featureKindName(k));
  const auto& t = terrain;
  const auto& p = perturbations;
  json j = {{"name", name},
            {"robots", robots},
            {"count", count},
            {"seed", seed},
            {"terrain",
             {{"kinds", kinds},
              {"features", {t.min_features, t.max_features}},
              {"height_fraction", {t.min_height_fraction, t.max_height_fraction}},
              {"ramp_fraction", {t.min_ramp_fraction, t.max_ramp_fraction}},
              {"tread_fraction", {t.min_tread_fraction, t.max_tread_fraction}},
              {"stairs", {t.min_stairs, t.max_stairs}},
              {"max_clearance_fraction", t.max_clearance_fraction}}},
            {"envelope", envelopeJson(envelope, envelope_given)},
            {"perturbations",
             {{"mass_error", rangeJson(p.mass_error)},
              {"friction", rangeJson(p.friction)},
              {"motor_gain_scale", rangeJson(p.motor_gain_scale)},
              {"force_noise_N", rangeJson(p.force_noise_N)},
              {"torque_noise_Nm", rangeJson(p.torque_noise_Nm)},
              {"push_impulse_Ns", rangeJson(p.push_impulse_Ns)},
              {"push_time_fraction", json::array({p.push_time_fraction.min, p.push_time_fraction.max})},
              {"push_direction", p.push_direction}}}};
  for (const auto& [key, r] : laterPerturbations(p))
    if (r->given) j["perturbations"][key] = rangeJson(*r);
  return j;
}

std::string CampaignSpec::rerunCommand(int index, const std::string& out_dir) const {
  std::string robots_arg;
  if (!file.empty())
    return "walk-sim campaign " + file + " --index " + std::to_string(index) + " --out " + out_dir;
  for (const auto& r : robots) robots_arg += " --robot " + r;
  return "walk-sim campaign" + robots_arg + " --seed " + std::to_string(seed) + " --count " + std::to_string(count) +
         " --index " + std::to_string(index) + " --out " + out_dir;
}

CampaignSpec loadCampaign(const std::string& path) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail(path, std::string("cannot read the campaign: ") + e.what());
  }
  rejectUnknown(doc, path, {"name", "robot", "robots", "count", "seed", "terrain", "perturbations", "envelope"});
  CampaignSpec c;
  c.file = path;
  c.name = fs::path(path).stem().string();
  if (doc["name"]) c.name = doc["name"].as<std::string>();
  const fs::path base = fs::path(path).parent_path();
  auto robotName = [&](const std::string& r) {
    return isUrdfPath(r) ? absoluteRobotPath(r, base.string()) : r;
  };
  if (doc["robot"]) c.robots.push_back(robotName(doc["robot"].as<std::string>()));
  if (doc["robots"]) {
    if (!doc["robots"].IsSequence()) fail(path + ": robots", "must be a list of robot names or URDF paths");
    for (const auto& r : doc["robots"]) c.robots.push_back(robotName(r.as<std::string>()));
  }
  if (c.robots.empty()) fail(path, "missing field 'robot' (or 'robots')");
  if (!doc["count"]) fail(path, "missing field 'count'");
  const double count = number(doc["count"], path + ": count");
  if (!(count >= 1 && count <= 1e7 && count == std::floor(count))) fail(path + ": count", "must be a whole number >= 1");
  c.count = static_cast<int>(count);
  if (doc["seed"]) {
    const double s = number(doc["seed"], path + ": seed");
    if (!(s >= 0 && s == std::floor(s) && s < 9.0e15)) fail(path + ": seed", "must be a whole number >= 0");
    c.seed = static_cast<std::uint64_t>(s);
  }
  if (const YAML::Node e = doc["envelope"]) {
    const std::string w = path + ": envelope";
    rejectUnknown(e, w, {"max_step_up_m", "max_step_down_m", "max_ramp_deg", "min_tread_m", "min_overhead_clearance_m",
                         "max_mean_zmp_error_m"});
    auto& o = c.envelope;
    for (auto [field, key] : {std::pair{&o.max_step_up_m, "max_step_up_m"}, {&o.max_step_down_m, "max_step_down_m"},
                              {&o.max_ramp_deg, "max_ramp_deg"}, {&o.min_tread_m, "min_tread_m"},
                              {&o.min_overhead_clearance_m, "min_overhead_clearance_m"},
                              {&o.max_mean_zmp_error_m, "max_mean_zmp_error_m"}}) {
      if (e[key]) *field = range(e[key], w + ": " + key, 1e-4, 60.0).max;
    }
    c.envelope_given = true;
  }
  if (const YAML::Node t = doc["terrain"]) {
    const std::string w = path + ": terrain";
    rejectUnknown(t, w, {"kinds", "features", "height_fraction", "ramp_fraction", "tread_fraction", "stairs",
                         "max_clearance_fraction"});
    auto& g = c.terrain;
    if (t["kinds"]) {
      g.kinds.clear();
      for (const auto& k : t["kinds"]) {
        try {
          g.kinds.push_back(scenario::parseFeatureKind(k.as<std::string>()));
        } catch (const std::invalid_argument& e) {
          fail(w + ": kinds", e.what());
        }
      }
      if (g.kinds.empty()) fail(w + ": kinds", "must name at least one kind");
    }
    if (t["features"]) {
      const Range r = range(t["features"], w + ": features", 1, 10);
      g.min_features = static_cast<int>(r.min);
      g.max_features = static_cast<int>(r.max);
    }
    if (t["stairs"]) {
      const Range r = range(t["stairs"], w + ": stairs", 1, 20);
      g.min_stairs = static_cast<int>(r.min);
      g.max_stairs = static_cast<int>(r.max);
    }
    if (t["height_fraction"]) {
      const Range r = range(t["height_fraction"], w + ": height_fraction", 0.01, 3.0);
      g.min_height_fraction = r.min;
      g.max_height_fraction = r.max;
    }
    if (t["ramp_fraction"]) {
      const Range r = range(t["ramp_fraction"], w + ": ramp_fraction", 0.01, 3.0);
      g.min_ramp_fraction = r.min;
      g.max_ramp_fraction = r.max;
    }
    if (t["tread_fraction"]) {
      const Range r = range(t["tread_fraction"], w + ": tread_fraction", 0.5, 10.0);
      g.min_tread_fraction = r.min;
      g.max_tread_fraction = r.max;
    }
    if (t["max_clearance_fraction"])
      g.max_clearance_fraction = range(t["max_clearance_fraction"], w + ": max_clearance_fraction", 0.5, 3.0).max;
  }
  if (const YAML::Node p = doc["perturbations"]) {
    const std::string w = path + ": perturbations";
    rejectUnknown(p, w, {"mass_error", "friction", "motor_gain_scale", "force_noise_N", "torque_noise_Nm", "push",
                         "motor_delay_s", "encoder_bias_rad", "imu_tilt_bias_rad", "gyro_bias_rad_s", "accel_bias_m_s2",
                         "force_bias_N", "torque_bias_Nm"});
    auto& q = c.perturbations;
    if (p["mass_error"]) q.mass_error = range(p["mass_error"], w + ": mass_error", 0.0, 0.9);
    if (p["friction"]) q.friction = range(p["friction"], w + ": friction", 0.01, 5.0);
    if (p["motor_gain_scale"]) q.motor_gain_scale = range(p["motor_gain_scale"], w + ": motor_gain_scale", 0.05, 20.0);
    if (p["force_noise_N"]) q.force_noise_N = range(p["force_noise_N"], w + ": force_noise_N", 0.0, 1e4);
    if (p["torque_noise_Nm"]) q.torque_noise_Nm = range(p["torque_noise_Nm"], w + ": torque_noise_Nm", 0.0, 1e3);
    if (p["motor_delay_s"]) q.motor_delay_s = range(p["motor_delay_s"], w + ": motor_delay_s", 0.0, 0.1);
    if (p["encoder_bias_rad"]) q.encoder_bias_rad = range(p["encoder_bias_rad"], w + ": encoder_bias_rad", 0.0, 0.5);
    if (p["imu_tilt_bias_rad"]) q.imu_tilt_bias_rad = range(p["imu_tilt_bias_rad"], w + ": imu_tilt_bias_rad", 0.0, 0.5);
    if (p["gyro_bias_rad_s"]) q.gyro_bias_rad_s = range(p["gyro_bias_rad_s"], w + ": gyro_bias_rad_s", 0.0, 10.0);
    if (p["accel_bias_m_s2"]) q.accel_bias_m_s2 = range(p["accel_bias_m_s2"], w + ": accel_bias_m_s2", 0.0, 50.0);
    if (p["force_bias_N"]) q.force_bias_N = range(p["force_bias_N"], w + ": force_bias_N", 0.0, 1e4);
    if (p["torque_bias_Nm"]) q.torque_bias_Nm = range(p["torque_bias_Nm"], w + ": torque_bias_Nm", 0.0, 1e3);
    if (const YAML::Node push = p["push"]) {
      rejectUnknown(push, w + ": push", {"impulse_Ns", "time_fraction", "direction"});
      if (!push["impulse_Ns"]) fail(w + ": push", "missing field 'impulse_Ns'");
      q.push_impulse_Ns = range(push["impulse_Ns"], w + ": push: impulse_Ns", 0.0, 1e4);
      if (push["time_fraction"]) q.push_time_fraction = range(push["time_fraction"], w + ": push: time_fraction", 0.0, 1.0);
      if (push["direction"]) {
        q.push_direction = push["direction"].as<std::string>();
        static const std::set<std::string> dirs{"any", "forward", "backward", "left", "right", "sideways"};
        if (!dirs.count(q.push_direction))
          fail(w + ": push: direction", "'" + q.push_direction + "' is not any, forward, backward, left, right or sideways");
      }
    }
  }
  return c;
}

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  s.source = "--shard";
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t a = 0, b = 0;
    s.index = std::stoi(text.substr(0, slash), &a);
    s.count = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("shard '" + text + "' is not I/N (e.g. 0/4)");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw std::invalid_argument("shard '" + text + "': need 0 <= I < N");
  return s;
}

std::optional<Shard> shardFromEnvironment() {
  auto env = [](const char* name) -> std::optional<int> {
    const char* v = std::getenv(name);
    if (!v || !*v) return std::nullopt;
    try {
      return std::stoi(v);
    } catch (const std::exception&) {
      throw std::invalid_argument(std::string("environment ") + name + "='" + v + "' is not a whole number");
    }
  };
  if (const auto id = env("SLURM_ARRAY_TASK_ID")) {
    const auto count = env("SLURM_ARRAY_TASK_COUNT");
    if (!count) throw std::invalid_argument("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
    const int min = env("SLURM_ARRAY_TASK_MIN").value_or(0);
    Shard s{*id - min, *count, "SLURM_ARRAY_TASK_ID"};
    if (s.index < 0 || s.index >= s.count)
      throw std::invalid_argument("SLURM_ARRAY_TASK_ID " + std::to_string(*id) + " - SLURM_ARRAY_TASK_MIN " +
                                  std::to_string(min) + " is not in [0, SLURM_ARRAY_TASK_COUNT " +
                                  std::to_string(*count) + ")");
    return s;
  }
  if (const auto id = env("JOB_COMPLETION_INDEX")) {
    const auto count = env("WALK_SHARD_COUNT");
    if (!count) throw std::invalid_argument("JOB_COMPLETION_INDEX is set but WALK_SHARD_COUNT (the Job's completions) is not");
    Shard s{*id, *count, "JOB_COMPLETION_INDEX"};
    if (s.index < 0 || s.index >= s.count)
      throw std::invalid_argument("JOB_COMPLETION_INDEX " + std::to_string(*id) + " is not in [0, WALK_SHARD_COUNT " +
                                  std::to_string(*count) + ")");
    return s;
  }
  return std::nullopt;
}

std::vector<int> shardIndices(int count, const Shard& s) {
  std::vector<int> out;
  for (int i = s.index; i < count; i += s.count) out.push_back(i);
  return out;
}

namespace {

struct DrawnPerturbations {
  double mass_error = 0.0, friction = 0.8, motor_gain_scale = 1.0, force_noise_N = 0.0, torque_noise_Nm = 0.0;
  unsigned mass_seed = 1, sensor_seed = 7;
  double push_impulse_Ns = 0.0, push_time_fraction = 0.0, push_direction_rad = 0.0;  // direction in the heading frame
  bool push = false;
  double motor_delay_s = 0.0;
  // Bias magnitudes drawn per run and the offsets drawn from them.
  double encoder_bias_rad = 0.0, imu_tilt_bias_rad = 0.0, gyro_bias_rad_s = 0.0, accel_bias_m_s2 = 0.0,
         force_bias_N = 0.0, torque_bias_Nm = 0.0;
  std::vector<double> encoder_bias;
  std::array<double, 3> imu_tilt{}, gyro{}, accel{};
  std::array<double, 6> force{}, torque{};  // left xyz, right xyz
};

// A whole number of milliseconds (the generated scenarios' physics step).
double wholeMs(double t_s) { return std::round(t_s * 1000.0) / 1000.0; }

DrawnPerturbations drawPerturbations(const Perturbations& p, std::uint64_t run_seed, int num_joints) {
  scenario::SplitMix64 rng(run_seed ^ 0x5DEECE66Dull);
  DrawnPerturbations d;
  // Every draw happens whether or not it is used, so adding one perturbation keeps the others.
  const double me = p.mass_error.draw(rng), fr = p.friction.draw(rng), gs = p.motor_gain_scale.draw(rng);
  const double fn = p.force_noise_N.draw(rng), tn = p.torque_noise_Nm.draw(rng);
  const double pi = p.push_impulse_Ns.draw(rng), pt = p.push_time_fraction.draw(rng);
  const double dir_u = rng.uniform(0.0, 1.0);
  d.mass_seed = static_cast<unsigned>(rng.next() & 0x7fffffffu);
  d.sensor_seed = static_cast<unsigned>(rng.next() & 0x7fffffffu);
  if (p.mass_error.given) d.mass_error = me;
  if (p.friction.given) d.friction = fr;
  if (p.motor_gain_scale.given) d.motor_gain_scale = gs;
  if (p.force_noise_N.given) d.force_noise_N = fn;
  if (p.torque_noise_Nm.given) d.torque_noise_Nm = tn;
  if (p.push_impulse_Ns.given) {
    d.push = true;
    d.push_impulse_Ns = pi;
    d.push_time_fraction = pt;
    const std::string& dir = p.push_direction;
    if (dir == "forward") d.push_direction_rad = 0.0;
    else if (dir == "backward") d.push_direction_rad = M_PI;
    else if (dir == "left") d.push_direction_rad = 0.5 * M_PI;
    else if (dir == "right") d.push_direction_rad = -0.5 * M_PI;
    else if (dir == "sideways") d.push_direction_rad = dir_u < 0.5 ? 0.5 * M_PI : -0.5 * M_PI;
    else d.push_direction_rad = 2.0 * M_PI * dir_u - M_PI;
  }
  // Drawn after every earlier draw (the runs of campaigns without them stay as they were).
  const double md = p.motor_delay_s.draw(rng), eb = p.encoder_bias_rad.draw(rng), tb = p.imu_tilt_bias_rad.draw(rng),
               gb = p.gyro_bias_rad_s.draw(rng), ab = p.accel_bias_m_s2.draw(rng), fb = p.force_bias_N.draw(rng),
               qb = p.torque_bias_Nm.draw(rng);
  if (p.motor_delay_s.given) d.motor_delay_s = wholeMs(md);
  const auto offsets = [&rng](double b, double* out, int n) {
    for (int i = 0; i < n; ++i) out[i] = rng.uniform(-b, b);
  };
  if (p.encoder_bias_rad.given) {
    d.encoder_bias_rad = eb;
    d.encoder_bias.resize(static_cast<std::size_t>(num_joints));
    offsets(eb, d.encoder_bias.data(), num_joints);
  }
  if (p.imu_tilt_bias_rad.given) offsets(d.imu_tilt_bias_rad = tb, d.imu_tilt.data(), 3);
  if (p.gyro_bias_rad_s.given) offsets(d.gyro_bias_rad_s = gb, d.gyro.data(), 3);
  if (p.accel_bias_m_s2.given) offsets(d.accel_bias_m_s2 = ab, d.accel.data(), 3);
  if (p.force_bias_N.given) offsets(d.force_bias_N = fb, d.force.data(), 6);
  if (p.torque_bias_Nm.given) offsets(d.torque_bias_Nm = qb, d.torque.data(), 6);
  return d;
}

std::string listYaml(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

std::string perturbationYaml(const Perturbations& p, const DrawnPerturbations& d) {
  std::string y;
  if (p.mass_error.given) y += "mass_error: {fraction: " + num(d.mass_error) + ", seed: " + std::to_string(d.mass_seed) + "}\n";
  std::string sim;
  auto add = [&sim](const std::string& kv) { sim += (sim.empty() ? "" : ", ") + kv; };
  if (p.friction.given) add("friction: " + num(d.friction));
  if (p.motor_gain_scale.given) add("motor_gain_scale: " + num(d.motor_gain_scale));
  if (p.force_noise_N.given) add("force_noise_N: " + num(d.force_noise_N));
  if (p.torque_noise_Nm.given) add("torque_noise_Nm: " + num(d.torque_noise_Nm));
  if (p.force_noise_N.given || p.torque_noise_Nm.given) add("sensor_seed: " + std::to_string(d.sensor_seed));
  if (p.motor_delay_s.given) add("motor_delay_s: " + num(d.motor_delay_s));
  if (p.encoder_bias_rad.given)
    add("encoder_bias_rad: " + listYaml(d.encoder_bias.data(), static_cast<int>(d.encoder_bias.size())));
  if (p.imu_tilt_bias_rad.given) add("imu_tilt_bias_rad: " + listYaml(d.imu_tilt.data(), 3));
  if (p.gyro_bias_rad_s.given) add("gyro_bias_rad_s: " + listYaml(d.gyro.data(), 3));
  if (p.accel_bias_m_s2.given) add("accel_bias_m_s2: " + listYaml(d.accel.data(), 3));
  if (p.force_bias_N.given)
    add("force_bias_N: {left: " + listYaml(d.force.data(), 3) + ", right: " + listYaml(d.force.data() + 3, 3) + "}");
  if (p.torque_bias_Nm.given)
    add("torque_bias_Nm: {left: " + listYaml(d.torque.data(), 3) + ", right: " + listYaml(d.torque.data() + 3, 3) + "}");
  if (!sim.empty()) y += "sim: {" + sim + "}\n";
  return y;
}

json featureJson(const scenario::GeneratedFeature& f) {
  json j = {{"kind", scenario::featureKindName(f.kind)}, {"x_begin_m", f.x_begin_m}, {"x_end_m", f.x_end_m}};
  if (f.step_up_m > 0) j["step_up_m"] = f.step_up_m;
  if (f.step_down_m > 0) j["step_down_m"] = f.step_down_m;
  if (f.ramp_up_deg > 0) j["ramp_up_deg"] = f.ramp_up_deg;
  if (f.ramp_down_deg > 0) j["ramp_down_deg"] = f.ramp_down_deg;
  if (f.tread_m > 0) j["tread_m"] = f.tread_m;
  if (f.clearance_m > 0) j["clearance_m"] = f.clearance_m;
  if (!f.side.empty()) j["side"] = f.side;
  return j;
}

}  // namespace

scenario::GeneratedScenario campaignScenario(const CampaignSpec& spec, int index) {
  const std::string& robot = spec.robots[static_cast<std::size_t>(index) % spec.robots.size()];
  const RobotData& rd = robotData(robot);
  const std::uint64_t rs = scenario::runSeed(spec.seed, static_cast<std::uint64_t>(index));
  const DrawnPerturbations d = drawPerturbations(spec.perturbations, rs, rd.model->nq());
  gait::GaitLimits limits = rd.limits;
  std::string extra = perturbationYaml(spec.perturbations, d);
  if (spec.envelope_given) {
    const scenario::EnvelopeOverride& o = spec.envelope;
    gait::CapabilityEnvelope& e = limits.envelope;
    if (std::isfinite(o.max_step_up_m)) e.max_step_up_m = o.max_step_up_m;
    if (std::isfinite(o.max_step_down_m)) e.max_step_down_m = o.max_step_down_m;
    if (std::isfinite(o.max_ramp_deg)) e.max_ramp_rad = o.max_ramp_deg * M_PI / 180.0;
    if (std::isfinite(o.min_tread_m)) e.min_tread_m = o.min_tread_m;
    if (std::isfinite(o.min_overhead_clearance_m)) e.min_overhead_clearance_m = o.min_overhead_clearance_m;
    if (std::isfinite(o.max_mean_zmp_error_m)) e.max_mean_zmp_error_m = o.max_mean_zmp_error_m;
    extra += envelopeYaml(o);
  }
  return scenario::generateScenario(robot, limits, rd.walk, spec.terrain, spec.seed,
                                    static_cast<std::uint64_t>(index), spec.name, extra);
}

json runCampaignIndex(const CampaignSpec& spec, int index, const std::string& out_dir, bool plots) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string& robot = spec.robots[static_cast<std::size_t>(index) % spec.robots.size()];
  const scenario::GeneratedScenario g = campaignScenario(spec, index);
  const DrawnPerturbations d = drawPerturbations(spec.perturbations, g.run_seed, robotData(robot).model->nq());
  json r;
  r["index"] = index;
  r["robot"] = robot;
  r["run_seed"] = g.run_seed;
  r["scenario"] = g.name;
  json feats = json::array();
  for (const auto& f : g.features) feats.push_back(featureJson(f));
  r["features"] = feats;
  r["max_step_up_m"] = g.max_step_up_m;
  r["max_step_down_m"] = g.max_step_down_m;
  r["max_ramp_deg"] = g.max_ramp_deg;
  json pj = json::object();
  const Perturbations& p = spec.perturbations;
  if (p.mass_error.given) pj["mass_error"] = d.mass_error;
  if (p.friction.given) pj["friction"] = d.friction;
  if (p.motor_gain_scale.given) pj["motor_gain_scale"] = d.motor_gain_scale;
  if (p.force_noise_N.given) pj["force_noise_N"] = d.force_noise_N;
  if (p.torque_noise_Nm.given) pj["torque_noise_Nm"] = d.torque_noise_Nm;
  if (p.motor_delay_s.given) pj["motor_delay_s"] = d.motor_delay_s;
  if (p.encoder_bias_rad.given) pj["encoder_bias_rad"] = d.encoder_bias_rad;  // the magnitudes b
  if (p.imu_tilt_bias_rad.given) pj["imu_tilt_bias_rad"] = d.imu_tilt_bias_rad;
  if (p.gyro_bias_rad_s.given) pj["gyro_bias_rad_s"] = d.gyro_bias_rad_s;
  if (p.accel_bias_m_s2.given) pj["accel_bias_m_s2"] = d.accel_bias_m_s2;
  if (p.force_bias_N.given) pj["force_bias_N"] = d.force_bias_N;
  if (p.torque_bias_Nm.given) pj["torque_bias_Nm"] = d.torque_bias_Nm;
  if (d.push) {
    pj["push_impulse_Ns"] = d.push_impulse_Ns;
    pj["push_time_fraction"] = d.push_time_fraction;
    pj["push_direction_deg"] = d.push_direction_rad * 180.0 / M_PI;
  }
  r["perturbations"] = pj;
  r["rerun"] = spec.rerunCommand(index, out_dir);
  double setup_s = 0.0, walk_s = 0.0;
  try {
    const scenario::Scenario s = scenario::parseScenario(g.yaml, g.name + ".yaml", ".");
    const auto t1 = std::chrono::steady_clock::now();
    scenario::RunOptions ro;
    ro.log = plots;
    scenario::ScenarioRun run(s, ro);
    setup_s = secondsSince(t1);
    const auto t2 = std::chrono::steady_clock::now();
    const double t_push = d.push_time_fraction * run.gait().duration();
    bool pushed = !d.push || d.push_impulse_Ns <= 0.0;
    while (run.step()) {
      if (!pushed && run.time() >= t_push) {
        // The push: the pelvis (and with it every link) gets a velocity change of J / m.
        sim::World& w = run.world();
        const int n = run.trueModel().nq();
        Eigen::VectorXd q(n), qd(n);
        w.jointState(q, qd);
        const Pose X = w.pelvisPose();
        const double heading = std::atan2(X.R(1, 0), X.R(0, 0)) + d.push_direction_rad;
        const Eigen::Vector3d dv =
            d.push_impulse_Ns / run.trueModel().total_mass_kg * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
        w.setRobotState(q, qd, X, w.pelvisPointVelocity_W(X.p) + dv, w.pelvisAngularVelocity_W());
        pushed = true;
      }
    }
    walk_s = secondsSince(t2);
    const scenario::Verdict v = run.verdict();
    const scenario::RunOutcome o = run.outcome();
    r["passed"] = v.passed;
    r["rejected"] = false;
    r["summary"] = v.passed ? "all expectations met" : v.summary();
    r["fell"] = o.fell;
    if (o.fell) r["fall"] = o.fall_description;
    r["completed"] = o.completed;
    if (o.controller_failed) r["controller_error"] = o.controller_error;
    r["goal_distance_m"] = (o.final_feet_middle - Eigen::Vector2d(o.goal.x_m, o.goal.y_m)).norm();
    r["mean_zmp_error_m"] = o.zmp_error.mean_m();
    r["max_zmp_error_m"] = o.zmp_error.max_m();
    r["sim_time_s"] = o.sim_time_s;
    r["steps"] = run.plan().steps.size();
    if (plots) {
      fs::create_directories(out_dir);
      const std::string png = (fs::path(out_dir) / (g.name + ".png")).string();
      writeRunPlots(png, run);
      r["plot"] = png;
    }
  } catch (const std::exception& e) {
    r["passed"] = false;
    r["rejected"] = true;
    r["summary"] = std::string("rejected: ") + e.what();
  }
  r["timing"] = {{"wall_s", secondsSince(t0)}, {"setup_s", setup_s}, {"walk_s", walk_s}};
  return r;
}

json deterministicPart(const json& run) {
  json j = run;
  j.erase("timing");
  j.erase("rerun");
  j.erase("plot");
  return j;
}

namespace {

std::string shardFile(const std::string& dir, const Shard& s) {
  return (fs::path(dir) / ("shard-" + std::to_string(s.index) + "-of-" + std::to_string(s.count) + ".json")).string();
}

void writeJsonAtomic(const std::string& path, const json& j) {
  const std::string tmp = path + ".tmp";
  writeJson(tmp, j);
  fs::rename(tmp, path);
}

}  // namespace

int runShard(const CampaignSpec& spec, const Shard& shard, const std::string& out_dir) {
  fs::create_directories(out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  json runs = json::array();
  int failed = 0;
  const std::vector<int> idx = shardIndices(spec.count, shard);
  for (int i : idx) {
    json r = runCampaignIndex(spec, i, out_dir);
    std::printf("[shard %d/%d] %5d %-6s %-4s %s\n", shard.index, shard.count, i, r["robot"].get<std::string>().c_str(),
                r["passed"].get<bool>() ? "PASS" : "FAIL",
                r["passed"].get<bool>() ? "" : r["summary"].get<std::string>().c_str());
    std::fflush(stdout);
    failed += r["passed"].get<bool>() ? 0 : 1;
    runs.push_back(std::move(r));
    // Rewritten after every run: a shard stopped early leaves the runs it finished (the merge
    // names the rest as missing).
    json report = {{"campaign", spec.toJson()},
                   {"digest", spec.digest()},
                   {"shard", {{"index", shard.index}, {"count", shard.count}, {"source", shard.source}}},
                   {"runs", runs},
                   {"finished", runs.size() == idx.size()},
                   {"wall_s", secondsSince(t0)},
                   {"max_rss_kb", maxRssKb()}};
    writeJsonAtomic(shardFile(out_dir, shard), report);
  }
  return failed;
}

int runLocal(const CampaignSpec& spec, int jobs, const std::string& out_dir) {
  if (jobs < 1) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::min(jobs, spec.count);
  fs::create_directories(out_dir);
  // Stale shard files of another split would be merged too.
  for (const auto& e : fs::directory_iterator(out_dir)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("shard-", 0) == 0 && e.path().extension() == ".json") fs::remove(e.path());
  }
  std::fflush(stdout);
  std::vector<pid_t> pids;
  for (int k = 0; k < jobs; ++k) {
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("campaign: fork failed");
    if (pid == 0) {
      int rc = 0;
      try {
        runShard(spec, Shard{k, jobs, "local"}, out_dir);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "walk-sim: campaign worker %d: %s\n", k, e.what());
        rc = 3;
      }
      std::fflush(stdout);
      _exit(rc);
    }
    pids.push_back(pid);
  }
  bool worker_failed = false;
  for (pid_t pid : pids) {
    int status = 0;
    waitpid(pid, &status, 0);
    worker_failed = worker_failed || !WIFEXITED(status) || WEXITSTATUS(status) != 0;
  }
  const int rc = mergeShards({out_dir}, out_dir);
  return worker_failed ? 2 : rc;
}

namespace {

struct Bin {
  int n = 0, passed = 0;
};

json rateJson(const Bin& b) {
  return {{"runs", b.n}, {"passed", b.passed}, {"pass_rate", b.n > 0 ? static_cast<double>(b.passed) / b.n : 0.0}};
}

// Pass rate per bin of a value (runs whose value is given), one series per robot.
void passRateChart(const std::string& path, const std::string& title, const std::string& x_label,
                   const std::vector<json>& runs, const std::vector<std::string>& robots,
                   const std::function<std::optional<double>(const json&)>& value, double bin_width, json& table) {
  std::vector<plot::Series> series;
  bool any = false;
  for (const std::string& robot : robots) {
    std::map<long, Bin> bins;
    for (const json& r : runs) {
      if (r["robot"] != robot) continue;
      const auto v = value(r);
      if (!v) continue;
      Bin& b = bins[std::lround(std::floor(*v / bin_width))];
      ++b.n;
      b.passed += r["passed"].get<bool>() ? 1 : 0;
    }
    plot::Series s{robot, {}, {}};
    s.style = plot::Style::line_points;
    json rows = json::array();
    for (const auto& [k, b] : bins) {
      const double centre = (k + 0.5) * bin_width;
      s.x.push_back(centre);
      s.y.push_back(100.0 * b.passed / b.n);
      json row = rateJson(b);
      row["from"] = k * bin_width;
      row["to"] = (k + 1) * bin_width;
      rows.push_back(row);
    }
    table[robot] = rows;
    if (!s.x.empty()) {
      any = true;
      series.push_back(std::move(s));
    }
  }
  if (!any) return;
  plot::Chart c;
  c.title = title;
  c.x_label = x_label;
  c.y_label = "pass rate [%]";
  c.series = std::move(series);
  c.y_range = plot::AxisRange{0.0, 105.0};
  plot::writePng(path, c, 900, 500);
}

}  // namespace

int mergeShards(const std::vector<std::string>& dirs, const std::string& out_dir) {
  std::optional<json> campaign;
  std::string digest;
  std::map<int, json> by_index;
  std::map<int, int> seen;
  std::vector<std::string> conflicts;
  json shards = json::array();
  for (const std::string& dir : dirs) {
    if (!fs::is_directory(dir)) throw std::invalid_argument("campaign-merge: '" + dir + "' is not a folder");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string f = e.path().filename().string();
      if (f.rfind("shard-", 0) == 0 && e.path().extension() == ".json") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      std::ifstream in(f);
      json j;
      try {
        in >> j;
      } catch (const std::exception& e) {
        throw std::invalid_argument("campaign-merge: " + f.string() + ": not a shard report (" + e.what() + ")");
      }
      if (!j.contains("digest") || !j.contains("runs"))
        throw std::invalid_argument("campaign-merge: " + f.string() + ": not a shard report (no digest / runs)");
      if (!campaign) {
        campaign = j["campaign"];
        digest = j["digest"];
      } else if (j["digest"] != digest) {
        throw std::invalid_argument("campaign-merge: " + f.string() + " is of another campaign (digest " +
                                    j["digest"].get<std::string>() + ", the others " + digest + ")");
      }
      shards.push_back({{"file", f.string()}, {"shard", j["shard"]}, {"runs", j["runs"].size()},
                        {"wall_s", j.value("wall_s", 0.0)}, {"max_rss_kb", j.value("max_rss_kb", 0)}});
      for (const json& r : j["runs"]) {
        const int i = r["index"].get<int>();
        if (++seen[i] > 1) {
          if (deterministicPart(by_index[i]) != deterministicPart(r)) conflicts.push_back(std::to_string(i));
          continue;
        }
        by_index[i] = r;
      }
    }
  }
  if (!campaign) throw std::invalid_argument("campaign-merge: no shard reports (shard-*.json) in the folders given");
  const int count = (*campaign)["count"].get<int>();
  std::vector<int> missing, duplicated;
  for (int i = 0; i < count; ++i)
    if (!by_index.count(i)) missing.push_back(i);
  for (const auto& [i, n] : seen)
    if (n > 1) duplicated.push_back(i);

  std::vector<json> runs;
  for (auto& [i, r] : by_index) runs.push_back(r);
  std::vector<std::string> robots = (*campaign)["robots"].get<std::vector<std::string>>();
  Bin all;
  std::map<std::string, Bin> per_robot;
  std::map<std::string, std::map<std::string, Bin>> per_kind;
  json failures = json::array();
  for (const json& r : runs) {
    const bool ok = r["passed"].get<bool>();
    const std::string robot = r["robot"];
    ++all.n;
    all.passed += ok;
    ++per_robot[robot].n;
    per_robot[robot].passed += ok;
    std::set<std::string> kinds;
    for (const json& f : r["features"]) kinds.insert(f["kind"].get<std::string>());
    for (const std::string& k : kinds) {
      ++per_kind[robot][k].n;
      per_kind[robot][k].passed += ok;
    }
    if (!ok)
      failures.push_back({{"index", r["index"]}, {"robot", robot}, {"run_seed", r["run_seed"]},
                          {"features", r["features"]}, {"summary", r["summary"]}, {"rerun", r["rerun"]}});
  }
  json report;
  report["campaign"] = *campaign;
  report["digest"] = digest;
  report["complete"] = missing.empty();
  report["missing_indices"] = missing;
  report["duplicated_indices"] = duplicated;
  report["conflicting_duplicates"] = conflicts;
  report["shards"] = shards;
  report["pass"] = rateJson(all);
  for (const auto& [robot, b] : per_robot) {
    report["per_robot"][robot] = rateJson(b);
    for (const auto& [k, kb] : per_kind[robot]) report["per_robot_terrain"][robot][k] = rateJson(kb);
  }
  report["failures"] = failures;
  // The largest push survived per robot and direction (forward: within 45 degrees of the heading,
  // backward: within 45 degrees of its opposite, sideways: the rest): the largest impulse of a run
  // that walked without a fall (whatever else it failed), and the smallest impulse that fell.
  {
    struct PushStats {
      int pushed = 0, fell = 0;
      double largest_survived_Ns = -1.0, smallest_fallen_Ns = INFINITY;
      int largest_survived_index = -1, smallest_fallen_index = -1;
    };
    std::map<std::string, std::map<std::string, PushStats>> push;
    for (const json& r : runs) {
      const json& p = r["perturbations"];
      if (!p.contains("push_impulse_Ns") || r.value("rejected", false)) continue;
      const double a = std::abs(p["push_direction_deg"].get<double>());
      const std::string dir = a <= 45.0 ? "forward" : a >= 135.0 ? "backward" : "sideways";
      PushStats& ps = push[r["robot"].get<std::string>()][dir];
      const double J = p["push_impulse_Ns"].get<double>();
      ++ps.pushed;
      if (r.value("fell", false)) {
        ++ps.fell;
        if (J < ps.smallest_fallen_Ns) ps.smallest_fallen_Ns = J, ps.smallest_fallen_index = r["index"].get<int>();
      } else if (J > ps.largest_survived_Ns) {
        ps.largest_survived_Ns = J, ps.largest_survived_index = r["index"].get<int>();
      }
    }
    json pj = json::object();
    for (const auto& [robot, dirs] : push)
      for (const auto& [dir, ps] : dirs) {
        json d = {{"runs", ps.pushed}, {"fell", ps.fell}};
        if (ps.largest_survived_index >= 0)
          d["largest_survived_Ns"] = ps.largest_survived_Ns, d["largest_survived_index"] = ps.largest_survived_index;
        if (ps.smallest_fallen_index >= 0)
          d["smallest_fallen_Ns"] = ps.smallest_fallen_Ns, d["smallest_fallen_index"] = ps.smallest_fallen_index;
        pj[robot][dir] = d;
      }
    if (!push.empty()) report["push"] = pj;
  }
  fs::create_directories(out_dir);
  json charts;
  auto chart = [&](const char* file, const char* title, const char* x_label,
                   const std::function<std::optional<double>(const json&)>& value, double bin) {
    const std::string path = (fs::path(out_dir) / file).string();
    json table;
    passRateChart(path, title, x_label, runs, robots, value, bin, table);
    charts[file] = table;
  };
  auto stepValue = [](const json& r) -> std::optional<double> {
    const double h = std::max(r["max_step_up_m"].get<double>(), r["max_step_down_m"].get<double>());
    if (h <= 0.0) return std::nullopt;
    return 100.0 * h;  // cm
  };
  auto slopeValue = [](const json& r) -> std::optional<double> {
    const double a = r["max_ramp_deg"].get<double>();
    if (a <= 0.0) return std::nullopt;
    return a;
  };
  chart("pass_rate_step_height.png", "Pass rate against the largest step (up or down)", "step height [cm]", stepValue, 1.0);
  chart("pass_rate_slope.png", "Pass rate against the steepest ramp", "ramp angle [deg]", slopeValue, 2.0);
  for (const char* key : {"mass_error", "friction", "motor_gain_scale", "push_impulse_Ns", "motor_delay_s",
                          "encoder_bias_rad", "imu_tilt_bias_rad", "force_bias_N", "torque_bias_Nm"}) {
    double lo = INFINITY, hi = -INFINITY;
    for (const json& r : runs)
      if (r["perturbations"].contains(key)) {
        lo = std::min(lo, r["perturbations"][key].get<double>());
        hi = std::max(hi, r["perturbations"][key].get<double>());
      }
    if (!(hi > lo)) continue;
    const std::string file = std::string("pass_rate_") + key + ".png";
    const std::string k = key;
    chart(file.c_str(), ("Pass rate against " + k).c_str(), key,
          [k](const json& r) -> std::optional<double> {
            if (!r["perturbations"].contains(k)) return std::nullopt;
            return r["perturbations"][k].get<double>();
          },
          (hi - lo) / 8.0);
  }
  // Push recovery: impulse against the phase of the gait, walked and fallen.
  {
    plot::Series ok{"walked", {}, {}}, bad{"failed", {}, {}};
    ok.style = bad.style = plot::Style::points;
    for (const json& r : runs) {
      const json& p = r["perturbations"];
      if (!p.contains("push_impulse_Ns")) continue;
      plot::Series& s = r["passed"].get<bool>() ? ok : bad;
      s.x.push_back(p["push_time_fraction"].get<double>());
      s.y.push_back(p["push_impulse_Ns"].get<double>());
    }
    if (!ok.x.empty() || !bad.x.empty()) {
      plot::Chart c{"Push recovery: impulse against the time of the push", "push time / gait duration",
                    "impulse [N s]", {}};
      if (!ok.x.empty()) c.series.push_back(ok);
      if (!bad.x.empty()) c.series.push_back(bad);
      plot::writePng((fs::path(out_dir) / "push_recovery.png").string(), c, 900, 500);
      charts["push_recovery.png"] = "points";
    }
  }
  report["charts"] = charts;
  report["runs"] = runs;
  writeJsonAtomic((fs::path(out_dir) / "report.json").string(), report);

  std::printf("\ncampaign %s (digest %s): %d of %d runs, %zu shard report(s)\n", (*campaign)["name"].get<std::string>().c_str(),
              digest.c_str(), static_cast<int>(runs.size()), count, shards.size());
  for (const auto& [robot, b] : per_robot) {
    std::printf("  %-8s pass %d / %d (%.1f %%)\n", robot.c_str(), b.passed, b.n, b.n ? 100.0 * b.passed / b.n : 0.0);
    for (const auto& [k, kb] : per_kind[robot])
      std::printf("    %-16s %d / %d (%.1f %%)\n", k.c_str(), kb.passed, kb.n, kb.n ? 100.0 * kb.passed / kb.n : 0.0);
  }
  if (report.contains("push"))
    for (const auto& [robot, dirs] : report["push"].items())
      for (const auto& [dir, d] : dirs.items())
        std::printf("  push %-6s %-8s %d walked without a fall of %d; largest survived %s N s, smallest fallen %s N s\n",
                    robot.c_str(), dir.c_str(), d["runs"].get<int>() - d["fell"].get<int>(), d["runs"].get<int>(),
                    d.contains("largest_survived_Ns") ? num(d["largest_survived_Ns"].get<double>()).c_str() : "-",
                    d.contains("smallest_fallen_Ns") ? num(d["smallest_fallen_Ns"].get<double>()).c_str() : "-");
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 20; ++k) list += (k ? ", " : "") + std::to_string(missing[k]);
    std::printf("  MISSING %zu index(es): %s%s (re-run their shards)\n", missing.size(), list.c_str(),
                missing.size() > 20 ? ", ..." : "");
  }
  if (!duplicated.empty())
    std::printf("  duplicated %zu index(es) (a re-run shard), %zu with different results\n", duplicated.size(),
                conflicts.size());
  for (const json& f : failures)
    std::printf("  FAIL %d (%s): %s\n       %s\n", f["index"].get<int>(), f["robot"].get<std::string>().c_str(),
                f["summary"].get<std::string>().c_str(), f["rerun"].get<std::string>().c_str());
  std::printf("report: %s/report.json\n", out_dir.c_str());
  if (!missing.empty() || !conflicts.empty()) return 2;
  return failures.empty() ? 0 : 1;
}

}  // namespace walk::sim_tool
