// Seeded terrain generator (terrain_generator.hpp).
#include "walk/scenario/terrain_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "walk/kinematics/robot_facts.hpp"

namespace walk::scenario {

namespace {

constexpr double kDeg = 180.0 / M_PI;

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

// Builds the terrain list along +x; every feature starts and ends at ground level (z = 0) except
// the ledge, which is the start platform.
class Course {
 public:
  Course(const gait::GaitLimits& L, const TerrainGeneratorSettings& s, SplitMix64& rng)
      : L_(L), s_(s), rng_(rng) {
    step_ = 0.25 * L.leg_length_m;  // the route planner's forward step
    foot_ = L.footLength();
    width_ = 4.0 * L.hip_width_m + 2.0 * foot_;
    gap_ = 3.0 * step_ + foot_;
    x_ = gap_;
  }

  double height(double limit) { return limit * rng_.uniform(s_.min_height_fraction, s_.max_height_fraction); }
  double ramp(double limit) { return limit * rng_.uniform(s_.min_ramp_fraction, s_.max_ramp_fraction); }
  double tread() {
    return L_.envelope.min_tread_m * rng_.uniform(s_.min_tread_fraction, s_.max_tread_fraction);
  }

  void box(double x0, double x1, double y0, double y1, double top) {
    objects_ += "  - {id: o" + std::to_string(++count_) + ", type: box, center: [" + num(0.5 * (x0 + x1)) + ", " +
                num(0.5 * (y0 + y1)) + ", " + num(0.5 * top) + "], size: [" + num(x1 - x0) + ", " + num(y1 - y0) +
                ", " + num(top) + "]}\n";
  }
  void slope(double x0, double x1, double h0, double h1) {
    objects_ += "  - {id: o" + std::to_string(++count_) + ", type: slope, center: [" + num(0.5 * (x0 + x1)) +
                ", 0.0], length: " + num(x1 - x0) + ", width: " + num(width_) + ", height_start: " + num(h0) +
                ", height_end: " + num(h1) + "}\n";
  }
  void overhead(double x0, double x1, double underside, double thickness) {
    objects_ += "  - {id: o" + std::to_string(++count_) + ", type: overhead, center: [" + num(0.5 * (x0 + x1)) +
                ", 0.0, " + num(underside + 0.5 * thickness) + "], size: [" + num(x1 - x0) + ", " + num(width_) +
                ", " + num(thickness) + "]}\n";
  }

  GeneratedFeature add(FeatureKind kind, bool first) {
    const gait::CapabilityEnvelope& e = L_.envelope;
    const double w2 = 0.5 * width_;
    GeneratedFeature f;
    f.kind = kind;
    f.x_begin_m = x_;
    switch (kind) {
      case FeatureKind::stairs: {
        const int n_up = rng_.uniformInt(s_.min_stairs, s_.max_stairs);
        const double h_up = height(e.max_step_up_m);
        const double H = n_up * h_up;
        int n_down = rng_.uniformInt(s_.min_stairs, s_.max_stairs);
        n_down = std::max(n_down, static_cast<int>(std::ceil(H / e.max_step_down_m - 1e-9)));
        const double h_down = H / n_down;
        const double tread_m = tread();
        const double landing = rng_.uniform(2.0, 3.0) * foot_;
        double x = x_;
        for (int i = 1; i <= n_up; ++i, x += tread_m) box(x, x + tread_m, -w2, w2, i * h_up);
        box(x, x + landing, -w2, w2, H);
        x += landing;
        for (int i = n_down - 1; i >= 1; --i, x += tread_m) box(x, x + tread_m, -w2, w2, i * h_down);
        x_ = x;
        f.step_up_m = h_up;
        f.step_down_m = h_down;
        f.tread_m = tread_m;
        break;
      }
      case FeatureKind::ramp: {
        const double a_up = ramp(e.max_ramp_rad), a_down = ramp(e.max_ramp_rad);
        const double len_up = rng_.uniform(2.0, 4.0) * foot_;
        const double H = len_up * std::tan(a_up);
        const double len_down = H / std::tan(a_down);
        const double landing = rng_.uniform(2.0, 4.0) * foot_;
        slope(x_, x_ + len_up, 0.0, H);
        box(x_ + len_up, x_ + len_up + landing, -w2, w2, H);
        slope(x_ + len_up + landing, x_ + len_up + landing + len_down, H, 0.0);
        x_ += len_up + landing + len_down;
        f.ramp_up_deg = a_up * kDeg;
        f.ramp_down_deg = a_down * kDeg;
        break;
      }
      case FeatureKind::block:
      case FeatureKind::platform: {
        const double h = height(std::min(e.max_step_up_m, e.max_step_down_m));
        const double len = kind == FeatureKind::block ? tread() : rng_.uniform(3.0, 6.0) * foot_;
        box(x_, x_ + len, -w2, w2, h);
        x_ += len;
        f.step_up_m = f.step_down_m = h;
        f.tread_m = len;
        break;
      }
      case FeatureKind::block_one_foot: {
        // Under one foot only: the inner edge leaves the sole and twice the planner's edge margin
        // (5 mm) on the block, the other foot clear beside it.
        const bool left = rng_.uniformInt(0, 1) == 0;
        const double h = height(std::min(e.max_step_up_m, e.max_step_down_m));
        const double len = rng_.uniform(3.0, 6.0) * foot_;
        const double inner = std::max(0.0, 0.5 * L_.hip_width_m - 0.5 * L_.footWidth() - 0.01);
        const double outer = 0.5 * L_.hip_width_m + 0.5 * L_.footWidth() + foot_;
        if (left) box(x_, x_ + len, inner, outer, h);
        else box(x_, x_ + len, -outer, -inner, h);
        x_ += len;
        f.step_up_m = f.step_down_m = h;
        f.tread_m = len;
        f.side = left ? "left" : "right";
        break;
      }
      case FeatureKind::ledge: {
        // The start platform (under the feet at t = 0) ending in a ledge ahead: a step down only.
        const double h = height(e.max_step_down_m);
        const double edge = rng_.uniform(1.0, 3.0) * step_ + 0.5 * foot_;
        box(-gap_, edge, -w2, w2, h);
        f.x_begin_m = edge;
        f.step_down_m = h;
        x_ = edge;
        (void)first;
        break;
      }
      case FeatureKind::overhead_bar: {
        const double c = e.min_overhead_clearance_m * rng_.uniform(1.0, s_.max_clearance_fraction);
        const double depth = rng_.uniform(0.5, 1.5) * foot_;
        overhead(x_, x_ + depth, c, 0.1 * L_.leg_length_m);
        x_ += depth;
        f.clearance_m = c;
        break;
      }
    }
    f.x_end_m = x_;
    x_ += gap_;
    return f;
  }

  double goalX() const { return x_ - gap_ + 3.0 * step_ + 0.5 * foot_; }
  const std::string& objects() const { return objects_; }

 private:
  const gait::GaitLimits& L_;
  const TerrainGeneratorSettings& s_;
  SplitMix64& rng_;
  double step_ = 0, foot_ = 0, width_ = 0, gap_ = 0, x_ = 0;
  int count_ = 0;
  std::string objects_;
};

}  // namespace

const char* featureKindName(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::stairs: return "stairs";
    case FeatureKind::ramp: return "ramp";
    case FeatureKind::block: return "block";
    case FeatureKind::block_one_foot: return "block_one_foot";
    case FeatureKind::platform: return "platform";
    case FeatureKind::ledge: return "ledge";
    case FeatureKind::overhead_bar: return "overhead_bar";
  }
  return "?";
}

std::vector<FeatureKind> allFeatureKinds() {
  return {FeatureKind::stairs,   FeatureKind::ramp,  FeatureKind::block,       FeatureKind::block_one_foot,
          FeatureKind::platform, FeatureKind::ledge, FeatureKind::overhead_bar};
}

FeatureKind parseFeatureKind(const std::string& name) {
  std::string known;
  for (FeatureKind k : allFeatureKinds()) {
    if (name == featureKindName(k)) return k;
    known += (known.empty() ? "" : ", ") + std::string(featureKindName(k));
  }
  throw std::invalid_argument("terrain kind '" + name + "' is not one of " + known);
}

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double SplitMix64::uniform(double a, double b) {
  const double u = static_cast<double>(next() >> 11) * 0x1.0p-53;
  return a + (b - a) * u;
}

int SplitMix64::uniformInt(int lo, int hi) {
  if (hi <= lo) return lo;
  const std::uint64_t n = static_cast<std::uint64_t>(hi - lo) + 1;
  return lo + static_cast<int>(next() % n);
}

std::uint64_t runSeed(std::uint64_t seed, std::uint64_t index) {
  SplitMix64 a(seed);
  SplitMix64 b(a.next() ^ (index * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull));
  return b.next();
}

GeneratorWalk requestWalkDefaults(const Model& model, const gait::GaitLimits& limits) {
  return requestWalkDefaults(model.profile.request, limits);
}

GeneratorWalk requestWalkDefaults(const RobotRequestDefaults& p, const gait::GaitLimits& limits) {
  const DerivedWalkDefaults derived = derivedWalkDefaults(limits.leg_length_m, limits.zero_posture_cog_height_m);
  auto pick = [](double from_profile, double derived_value) {
    return std::isfinite(from_profile) ? from_profile : derived_value;
  };
  GeneratorWalk w;
  w.timing.step_time_s = pick(p.step_time_s, derived.step_time_s);
  w.timing.dsp_time_s = pick(p.dsp_time_s, derived.dsp_time_s);
  w.timing.swing_height_m = pick(p.swing_height_m, derived.swing_height_m);
  w.timing.initial_dsp_s = pick(p.initial_dsp_s, w.timing.initial_dsp_s);
  w.timing.final_dsp_s = pick(p.final_dsp_s, w.timing.final_dsp_s);
  w.cog_height_m = pick(p.cog_height_m, derived.cog_height_m);
  return w;
}

GeneratedScenario generateScenario(const std::string& robot, const gait::GaitLimits& limits, const GeneratorWalk& walk,
                                   const TerrainGeneratorSettings& settings, std::uint64_t seed, std::uint64_t index,
                                   const std::string& name_prefix, const std::string& extra_yaml) {
  if (settings.kinds.empty()) throw std::invalid_argument("terrain generator: no terrain kinds to draw from");
  if (settings.min_features < 1 || settings.max_features < settings.min_features)
    throw std::invalid_argument("terrain generator: need 1 <= min_features <= max_features");
  GeneratedScenario g;
  g.run_seed = runSeed(seed, index);
  g.name = name_prefix + "_" + std::to_string(index);
  SplitMix64 rng(g.run_seed);
  Course course(limits, settings, rng);
  const int n = rng.uniformInt(settings.min_features, settings.max_features);
  std::vector<FeatureKind> later;  // a ledge is the start platform: only as the first feature
  for (FeatureKind k : settings.kinds)
    if (k != FeatureKind::ledge) later.push_back(k);
  for (int i = 0; i < n; ++i) {
    const std::vector<FeatureKind>& pool = i == 0 || later.empty() ? settings.kinds : later;
    const FeatureKind k = pool[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(pool.size()) - 1))];
    if (i > 0 && k == FeatureKind::ledge) break;  // only ledges allowed: one per terrain
    g.features.push_back(course.add(k, i == 0));
  }
  for (const GeneratedFeature& f : g.features) {
    g.max_step_up_m = std::max(g.max_step_up_m, f.step_up_m);
    g.max_step_down_m = std::max(g.max_step_down_m, f.step_down_m);
    g.max_ramp_deg = std::max({g.max_ramp_deg, f.ramp_up_deg, f.ramp_down_deg});
  }
  std::string kinds;
  for (const GeneratedFeature& f : g.features) kinds += (kinds.empty() ? "" : ", ") + std::string(featureKindName(f.kind));
  std::string& y = g.yaml;
  y += "# Generated by walk-sim campaign (walk::scenario::generateScenario): seed " + std::to_string(seed) +
       ", index " + std::to_string(index) + ".\n";
  y += "name: " + g.name + "\n";
  y += "description: 'generated terrain: " + kinds + "'\n";
  y += "robot: " + robot + "\n";
  y += "terrain:\n" + course.objects();
  y += "route:\n  waypoints:\n    - {x: " + num(course.goalX()) + ", y: 0.0, yaw: 0.0}\n";
  y += "timing: {step_time_s: " + num(walk.timing.step_time_s) + ", dsp_time_s: " + num(walk.timing.dsp_time_s) +
       ", swing_height_m: " + num(walk.timing.swing_height_m) + ", initial_dsp_s: " + num(walk.timing.initial_dsp_s) +
       ", final_dsp_s: " + num(walk.timing.final_dsp_s) + "}\n";
  y += "cog_height: {mode: terrain, height_m: " + num(walk.cog_height_m) + "}\n";
  y += "expect: {goal_tolerance_m: 0.05, no_fall: true, max_mean_zmp_error_m: " +
       num(limits.envelope.max_mean_zmp_error_m) + "}\n";
  y += extra_yaml;
  return g;
}

}  // namespace walk::scenario
