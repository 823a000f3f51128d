#include "height_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

#include "sim_output.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/plot/png_plot.hpp"
#include "walk/scenario/scenario_run.hpp"

namespace fs = std::filesystem;

namespace walk::sim_tool {

FeedbackVariant feedbackVariant(const std::string& name) {
  if (name == "full") return {"full", true, true};
  if (name == "zmp") return {"zmp", true, false};
  if (name == "open") return {"open", false, false};
  throw std::invalid_argument("height-sweep: feedback variant '" + name + "' is not full, zmp or open");
}

nlohmann::json SweepPointResult::toJson() const {
  return {{"max_accel_mps2", max_accel_mps2},
          {"gait_max_accel_mps2", gait_max_accel_mps2},
          {"ok", ok},
          {"commanded_ground_force_negative", hops},
          {"fell", fell},
          {"end_time_s", end_time_s},
          {"why", why},
          {"mean_zmp_error_m", mean_zmp_error_m},
          {"mean_zmp_error_ssp_m", mean_zmp_error_ssp_m},
          {"pattern_zmp_error_m", pattern_zmp_error_m},
          {"pattern_zmp_error_ssp_m", pattern_zmp_error_ssp_m},
          {"pattern_zmp_error_max_m", pattern_zmp_error_max_m},
          {"cz_accel_realised", cz_accel_realised},
          {"min_vertical_force_ratio", min_vertical_force_ratio},
          {"max_stance_tilt_rad", max_stance_tilt_rad},
          {"zmp_offset_clamped_fraction", zmp_offset_clamped},
          {"ankle_clamped_fraction", ankle_clamped},
          {"foot_height_clamped_fraction", foot_height_clamped},
          {"joint_limit_fraction", joint_limit_fraction},
          {"joint_limit_joint", joint_limit_joint},
          {"torque_saturated_fraction", torque_saturated_fraction},
          {"torque_saturated_joint", torque_saturated_joint},
          {"final_0p3s",
           {{"zmp_error_m", final_zmp_error_m},
            {"pattern_zmp_error_m", final_pattern_zmp_error_m},
            {"max_stance_tilt_rad", final_tilt_rad},
            {"ankle_clamped_fraction", final_ankle_clamped},
            {"zmp_offset_clamped_fraction", final_zmp_offset_clamped},
            {"torque_saturated_fraction", final_torque_saturated},
            {"joint_limit_fraction", final_joint_limit}}}};
}

namespace {

// What one control cycle left behind (after ScenarioRun::step()).
struct Cycle {
  double t_s = 0.0;
  bool ssp = false;
  Eigen::Vector2d c_cmd, p_model, p_ref, p_meas;
  bool meas_valid = false;
  double c_z = 0.0, p_z = 0.0, a_z = 0.0, bullet_z = 0.0;
  double tilt_rad = 0.0, fz_ratio = 0.0;
  bool zmp_clamped = false, ankle_clamped = false, height_clamped = false;
  int limit_joint = -1, torque_joint = -1;  // a leg joint at its position / effort limit (-1: none)
};

double mean(double sum, int n) { return n > 0 ? sum / n : 0.0; }

}  // namespace

SweepPointResult runSweepPoint(const scenario::Scenario& base, scenario::PatternGenerator pattern,
                               const FeedbackVariant& variant, double accel_mps2) {
  SweepPointResult pt;
  pt.max_accel_mps2 = accel_mps2;
  scenario::Scenario s = base;
  s.height_sweep->max_accel_mps2 = accel_mps2;
  s.controller.zmp_feedback = variant.zmp_feedback;
  s.controller.stabiliser = variant.stabiliser;
  scenario::RunOptions ro;
  ro.pattern = pattern;
  ro.log = false;
  std::unique_ptr<scenario::ScenarioRun> run;
  try {
    run = std::make_unique<scenario::ScenarioRun>(s, ro);
  } catch (const std::exception& e) {
    pt.why = e.what();
    return pt;
  }
  pt.gait_max_accel_mps2 = run->maxCogZAccel_mps2();
  pt.hops = pt.gait_max_accel_mps2 >= 9.81;

  const Model& model = run->trueModel();
  const control::ControllerOptions& copt = run->controller().options();
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(run->plannerModel());
  const control::StabiliserParams stab = control::resolvedStabiliserParams(copt.stabiliser_params, limits);
  const double zmp_cap = stab.max_zmp_offset_m;
  const double height_cap = stab.max_foot_height_correction_m;
  const double weight_N = model.total_mass_kg * 9.81;
  std::vector<int> leg_q;
  for (int side = 0; side < 2; ++side)
    for (int j = 0; j < 6; ++j) leg_q.push_back(Model::qIndex(model.legs[side].body[j]));

  std::vector<Cycle> cyc;
  cyc.reserve(run->gait().samples.size() + 16);
  int last_k = -1;
  while (run->step()) {
    const control::WalkingController& c = run->controller();
    if (c.cycle() == last_k || c.cycle() <= 0) continue;  // holding after the gait / before the first update
    last_k = c.cycle();
    const control::CycleRecord& r = c.lastRecord();
    const gait::GaitSample& g = run->gait().samples[static_cast<std::size_t>(last_k)];
    sim::World& w = run->world();
    Cycle y;
    y.t_s = r.t_s;
    y.ssp = r.phase == gait::SupportPhase::ssp;
    y.c_cmd = r.p_WCogCommanded.head<2>();
    y.p_model = r.p_WZmpModel.head<2>();
    y.p_ref = r.p_WZmpRef.head<2>();
    y.p_meas = r.p_WZmpMeasured.head<2>();
    y.meas_valid = r.zmp_measured_valid;
    y.c_z = r.p_WCogCommanded.z();
    y.p_z = r.p_WZmpRef.z();
    y.a_z = g.a_WCog.z();
    y.bullet_z = w.cog_W().z();
    const Leg& leg = model.legs[index(r.stance)];
    const Pose X_WS = w.bodyPose(leg.foot_body) * model.frames[static_cast<std::size_t>(leg.sole_frame)].X_BF;
    y.tilt_rad = std::acos(std::clamp(X_WS.R(2, 2), -1.0, 1.0));
    y.fz_ratio = w.totalRobotContactForce_W().z() / weight_N;
    y.zmp_clamped = (r.p_WZmpDesired - r.p_WZmpModel).head<2>().norm() >= 0.999 * zmp_cap;
    for (int side = 0; side < 2; ++side) {
      if (r.ankle_correction_rad[side].cwiseAbs().maxCoeff() >= 0.999 * stab.max_ankle_correction_rad)
        y.ankle_clamped = true;
      if (std::abs(r.foot_height_correction_m[side]) >= 0.999 * height_cap) y.height_clamped = true;
    }
    for (int q : leg_q) {
      const JointLimits& L = model.bodies[static_cast<std::size_t>(Model::bodyOfQ(q))].limits;
      const double qv = w.jointPosition(q);
      if (y.limit_joint < 0 && (qv <= L.q_min_rad + 1e-3 || qv >= L.q_max_rad - 1e-3)) y.limit_joint = q;
      if (y.torque_joint < 0 && std::abs(w.servo(q).servoTorque(w.dt())) >= 0.999 * L.effort_max_Nm) y.torque_joint = q;
    }
    cyc.push_back(y);
  }
  const scenario::RunOutcome o = run->outcome();
  pt.fell = o.fell;
  pt.ok = !o.fell && o.completed && !o.controller_failed && !o.timed_out;
  pt.why = o.fell ? o.fall_description
                  : (o.controller_failed ? o.controller_error : (o.timed_out ? std::string("timed out") : ""));
  pt.mean_zmp_error_m = o.zmp_error.mean_m();
  pt.end_time_s = run->time();

  // Statistics over the cycles; "final": the last 0.3 s.
  const double T = copt.control_period_s, gz = 9.81;
  const int n = static_cast<int>(cyc.size());
  const double t_final = n > 0 ? cyc.back().t_s - 0.3 : 0.0;
  double e_sum = 0, e_ssp = 0, pe_sum = 0, pe_ssp = 0, fe = 0, fpe = 0;
  int ne = 0, ne_ssp = 0, npe = 0, npe_ssp = 0, nfe = 0, nfpe = 0, nfin = 0;
  int n_zc = 0, n_ac = 0, n_hc = 0, n_lim = 0, n_tq = 0, f_ac = 0, f_zc = 0, f_tq = 0, f_lim = 0;
  double ab_ac = 0, ac_ac = 0;
  pt.min_vertical_force_ratio = n > 0 ? 1e9 : 0.0;
  std::map<int, int> lim_count, tq_count;
  for (int k = 0; k < n; ++k) {
    const Cycle& y = cyc[static_cast<std::size_t>(k)];
    const bool fin = y.t_s >= t_final;
    if (y.meas_valid) {
      const double e = (y.p_meas - y.p_ref).norm();
      e_sum += e, ++ne;
      if (y.ssp) e_ssp += e, ++ne_ssp;
      if (fin) fe += e, ++nfe;
    }
    // The pattern's own ZMP error: the true point-mass ZMP of the commanded COG path. Not where
    // g + c_z'' < 0.1 g: there the commanded ground force is (nearly) zero or negative (the robot
    // hops) and the ZMP is undefined.
    if (k > 0 && k + 1 < n && gz + y.a_z >= 0.1 * gz) {
      const Eigen::Vector2d c_dd = (cyc[k + 1].c_cmd - 2.0 * y.c_cmd + cyc[k - 1].c_cmd) / (T * T);
      const Eigen::Vector2d p_true = y.c_cmd - c_dd * (y.c_z - y.p_z) / (gz + y.a_z);
      const double pe = (p_true - y.p_model).norm();
      pe_sum += pe, ++npe;
      pt.pattern_zmp_error_max_m = std::max(pt.pattern_zmp_error_max_m, pe);
      if (y.ssp) pe_ssp += pe, ++npe_ssp;
      if (fin) fpe += pe, ++nfpe;
    }
    if (k >= 2 && k + 2 < n) {
      const double ab = (cyc[k + 2].bullet_z - 2.0 * y.bullet_z + cyc[k - 2].bullet_z) / (4.0 * T * T);
      ab_ac += ab * y.a_z;
      ac_ac += y.a_z * y.a_z;
    }
    pt.min_vertical_force_ratio = std::min(pt.min_vertical_force_ratio, y.fz_ratio);
    pt.max_stance_tilt_rad = std::max(pt.max_stance_tilt_rad, y.tilt_rad);
    n_zc += y.zmp_clamped, n_ac += y.ankle_clamped, n_hc += y.height_clamped;
    if (y.limit_joint >= 0) ++n_lim, ++lim_count[y.limit_joint];
    if (y.torque_joint >= 0) ++n_tq, ++tq_count[y.torque_joint];
    if (fin) {
      ++nfin;
      pt.final_tilt_rad = std::max(pt.final_tilt_rad, y.tilt_rad);
      f_ac += y.ankle_clamped, f_zc += y.zmp_clamped, f_tq += y.torque_joint >= 0, f_lim += y.limit_joint >= 0;
    }
  }
  pt.mean_zmp_error_ssp_m = mean(e_ssp, ne_ssp);
  pt.pattern_zmp_error_m = mean(pe_sum, npe);
  pt.pattern_zmp_error_ssp_m = mean(pe_ssp, npe_ssp);
  pt.cz_accel_realised = ac_ac > 0 ? ab_ac / ac_ac : 0.0;
  pt.zmp_offset_clamped = mean(n_zc, n);
  pt.ankle_clamped = mean(n_ac, n);
  pt.foot_height_clamped = mean(n_hc, n);
  pt.joint_limit_fraction = mean(n_lim, n);
  pt.torque_saturated_fraction = mean(n_tq, n);
  auto most = [&](const std::map<int, int>& m) {
    int best = -1, cnt = 0;
    for (const auto& [q, c] : m)
      if (c > cnt) best = q, cnt = c;
    return best >= 0 ? model.bodies[static_cast<std::size_t>(Model::bodyOfQ(best))].joint_name : std::string();
  };
  pt.joint_limit_joint = most(lim_count);
  pt.torque_saturated_joint = most(tq_count);
  pt.final_zmp_error_m = mean(fe, nfe);
  pt.final_pattern_zmp_error_m = mean(fpe, nfpe);
  pt.final_ankle_clamped = mean(f_ac, nfin);
  pt.final_zmp_offset_clamped = mean(f_zc, nfin);
  pt.final_torque_saturated = mean(f_tq, nfin);
  pt.final_joint_limit = mean(f_lim, nfin);
  return pt;
}

namespace {

void printPoint(const char* pattern, const std::string& variant, const SweepPointResult& p) {
  std::printf(
      "%-7s %-4s a %6.3f (gait %6.3f) %s zmp %5.1f mm (ssp %5.1f) pattern %5.2f mm (ssp %5.2f, max %5.1f) "
      "cz'' realised %4.2f Fz/W min %5.2f tilt %4.1f deg | clamps zmp %3.0f%% ankle %3.0f%% | limit %3.0f%% %s | "
      "torque %3.0f%% %s%s%s\n",
      pattern, variant.c_str(), p.max_accel_mps2, p.gait_max_accel_mps2, p.ok ? "ok  " : "FAIL",
      p.mean_zmp_error_m * 1e3, p.mean_zmp_error_ssp_m * 1e3, p.pattern_zmp_error_m * 1e3,
      p.pattern_zmp_error_ssp_m * 1e3, p.pattern_zmp_error_max_m * 1e3, p.cz_accel_realised,
      p.min_vertical_force_ratio, p.max_stance_tilt_rad * 180.0 / M_PI, 100 * p.zmp_offset_clamped,
      100 * p.ankle_clamped, 100 * p.joint_limit_fraction, p.joint_limit_joint.c_str(),
      100 * p.torque_saturated_fraction, p.torque_saturated_joint.c_str(), p.why.empty() ? "" : "  -> ",
      p.why.c_str());
  if (!p.ok && p.fell)
    std::printf("        last 0.3 s: zmp %5.1f mm pattern %5.2f mm tilt %4.1f deg clamps zmp %3.0f%% ankle %3.0f%% "
                "torque %3.0f%% limit %3.0f%%\n",
                p.final_zmp_error_m * 1e3, p.final_pattern_zmp_error_m * 1e3, p.final_tilt_rad * 180.0 / M_PI,
                100 * p.final_zmp_offset_clamped, 100 * p.final_ankle_clamped, 100 * p.final_torque_saturated,
                100 * p.final_joint_limit);
  std::fflush(stdout);
}

}  // namespace

nlohmann::json runHeightSweep(const scenario::Scenario& base, const std::string& base_file,
                              const SweepSettings& st, const std::string& out_dir) {
  if (!(st.step_mps2 > 0.0) || !(st.to_mps2 >= st.from_mps2) || !(st.from_mps2 > 0.0))
    throw std::invalid_argument("height-sweep: need 0 < --from <= --to and --step > 0 (got from " +
                                std::to_string(st.from_mps2) + ", to " + std::to_string(st.to_mps2) + ", step " +
                                std::to_string(st.step_mps2) + ")");
  if (st.refine < 0 || st.refine > 10) throw std::invalid_argument("height-sweep: --refine must be in 0..10");
  if (!base.height_sweep) throw std::invalid_argument(base_file + ": the scenario has no 'height_sweep'");
  if (st.variants.empty()) throw std::invalid_argument("height-sweep: no feedback variant given");
  fs::create_directories(out_dir);
  const scenario::HeightSweep& hs = *base.height_sweep;
  nlohmann::json j{{"robot", base.robot},
                   {"scenario", base_file},
                   {"mean_height_m", hs.mean_height_m},
                   {"amplitude_m", hs.amplitude_m},
                   {"step_mps2", st.step_mps2},
                   {"refine_bisections", st.refine}};
  std::vector<walk::plot::Chart> charts;
  const scenario::PatternGenerator patterns[2] = {scenario::PatternGenerator::lqsi, scenario::PatternGenerator::preview};
  std::printf("height sweep (4-59) of %s: h0 %.3f m, A %.3f m, patterns LQSI / preview\n", base_file.c_str(),
              hs.mean_height_m, hs.amplitude_m);
  // The grid, plus the edge of the feasible range kEdgeOfFeasible (just below g: at the top of a
  // swing the commanded ground force is 0.1 % of the weight) when the grid spans it.
  constexpr double kG = 9.81, kEdgeOfFeasible = 0.999 * kG;
  std::vector<double> grid;
  for (int i = 0;; ++i) {
    const double a = st.from_mps2 + i * st.step_mps2;
    if (a > st.to_mps2 + 1e-9) break;
    grid.push_back(a);
  }
  if (st.from_mps2 <= kEdgeOfFeasible && st.to_mps2 >= kEdgeOfFeasible) {
    bool near = false;
    for (double a : grid) near = near || std::abs(a - kEdgeOfFeasible) < 1e-3;
    if (!near) grid.push_back(kEdgeOfFeasible);
    std::sort(grid.begin(), grid.end());
  }
  nlohmann::json summary = nlohmann::json::array();
  for (const FeedbackVariant& v : st.variants) {
    walk::plot::Chart chart{base.robot + ", feedback '" + v.name + "' (zmp feedback " + (v.zmp_feedback ? "on" : "off") +
                                ", stabiliser " + (v.stabiliser ? "on" : "off") + ")",
                            "max c_z acceleration A w^2 [m/s^2]", "mean ZMP error [m]", {}};
    double limits[2] = {0.0, 0.0}, limits_below_g[2] = {0.0, 0.0};
    bool fell_below[2] = {false, false}, failed[2] = {false, false};
    nlohmann::json jv;
    for (int p = 0; p < 2; ++p) {
      const char* name = lqsi::patternGeneratorName(patterns[p]);
      std::vector<SweepPointResult> pts;
      double last_ok = 0.0, first_fail = -1.0;
      for (double a : grid) {
        SweepPointResult r = runSweepPoint(base, patterns[p], v, a);
        printPoint(name, v.name, r);
        pts.push_back(r);
        if (!r.ok) {
          first_fail = a;
          break;
        }
        last_ok = a;
      }
      // Bisect between the last walked and the first failed acceleration.
      if (first_fail > 0.0) {
        double lo = last_ok, hi = first_fail;
        for (int b = 0; b < st.refine && lo > 0.0; ++b) {
          const double mid = 0.5 * (lo + hi);
          SweepPointResult r = runSweepPoint(base, patterns[p], v, mid);
          printPoint(name, v.name, r);
          pts.push_back(r);
          (r.ok ? lo : hi) = mid;
        }
        last_ok = lo;
      }
      limits[p] = last_ok;
      failed[p] = first_fail > 0.0;
      std::sort(pts.begin(), pts.end(),
                [](const SweepPointResult& x, const SweepPointResult& y) { return x.max_accel_mps2 < y.max_accel_mps2; });
      // Within the feasible range (no hop): the highest walked point below g, and whether the
      // pattern fell there at all (if not, its limit is only bounded below by that point).
      double below_g = 0.0;
      bool fell_below_g = false;
      for (const SweepPointResult& r : pts) {
        if (r.hops) continue;
        if (r.ok && !fell_below_g) below_g = r.max_accel_mps2;
        if (!r.ok) fell_below_g = true;
      }
      limits_below_g[p] = below_g;
      fell_below[p] = fell_below_g;
      walk::plot::Series meas{std::string(name) + " measured ZMP - ref", {}, {}};
      walk::plot::Series pat{std::string(name) + " pattern's true - model ZMP", {}, {}};
      meas.style = walk::plot::Style::line_points;
      pat.style = walk::plot::Style::line_points;
      pat.dash = walk::plot::Dash::dashed;
      nlohmann::json jp = nlohmann::json::array();
      for (const SweepPointResult& r : pts) {
        jp.push_back(r.toJson());
        if (!r.ok) continue;
        meas.x.push_back(r.max_accel_mps2);
        meas.y.push_back(r.mean_zmp_error_m);
        pat.x.push_back(r.max_accel_mps2);
        pat.y.push_back(r.pattern_zmp_error_m);
      }
      chart.series.push_back(meas);
      chart.series.push_back(pat);
      jv[name] = {{"points", jp},
                  {"limit_mps2", last_ok},
                  {"first_fail_mps2", first_fail},
                  {"limit_below_g_mps2", below_g},
                  {"fell_below_g", fell_below_g}};
    }
    {
      // g: beyond it the commanded ground force at the top of a swing is negative.
      double y_max = 0.0;
      for (const walk::plot::Series& c : chart.series)
        for (double y : c.y) y_max = std::max(y_max, y);
      if (st.to_mps2 >= kG && y_max > 0.0) {
        walk::plot::Series gl{"g: ground force 0 at the top of a swing", {kG, kG}, {0.0, y_max}};
        gl.dash = walk::plot::Dash::dotted;
        gl.color = walk::plot::Rgb{120, 120, 120};
        chart.series.push_back(gl);
      }
    }
    const double ratio = limits[1] > 0.0 ? limits[0] / limits[1] : 0.0;
    const double ratio_g = limits_below_g[1] > 0.0 ? limits_below_g[0] / limits_below_g[1] : 0.0;
    jv["lqsi_over_preview"] = ratio;
    // A lower bound when the LQSI did not fall below g (and exact when both did).
    jv["lqsi_over_preview_below_g"] = ratio_g;
    jv["lqsi_over_preview_below_g_is_lower_bound"] = !fell_below[0] && fell_below[1];
    jv["zmp_feedback"] = v.zmp_feedback;
    jv["stabiliser"] = v.stabiliser;
    j["variants"][v.name] = jv;
    summary.push_back({{"variant", v.name},
                       {"lqsi_limit_mps2", limits[0]},
                       {"preview_limit_mps2", limits[1]},
                       {"lqsi_over_preview", ratio},
                       {"lqsi_failed_in_range", failed[0]},
                       {"preview_failed_in_range", failed[1]},
                       {"lqsi_limit_below_g_mps2", limits_below_g[0]},
                       {"lqsi_fell_below_g", fell_below[0]},
                       {"preview_limit_below_g_mps2", limits_below_g[1]},
                       {"preview_fell_below_g", fell_below[1]},
                       {"lqsi_over_preview_below_g", ratio_g}});
    charts.push_back(chart);
  }
  j["summary"] = summary;
  std::printf("\nlimits (highest max c_z acceleration walked without a fall, bisected %d times; >=: no fall in the "
              "range):\n",
              st.refine);
  for (const auto& s : summary)
    std::printf("  %-5s LQSI %s%6.3f m/s^2  preview %s%6.3f m/s^2  LQSI / preview %s %.3f   |  below g: LQSI %s%6.3f, "
                "preview %s%6.3f, LQSI / preview %s %.3f\n",
                s["variant"].get<std::string>().c_str(), s["lqsi_failed_in_range"].get<bool>() ? "" : ">=",
                s["lqsi_limit_mps2"].get<double>(), s["preview_failed_in_range"].get<bool>() ? "" : ">=",
                s["preview_limit_mps2"].get<double>(),
                !s["preview_failed_in_range"].get<bool>() ? "(preview did not fall in the range)"
                : !s["lqsi_failed_in_range"].get<bool>() ? ">="
                                                         : "=",
                s["lqsi_over_preview"].get<double>(),
                s["lqsi_fell_below_g"].get<bool>() ? "" : ">=", s["lqsi_limit_below_g_mps2"].get<double>(),
                s["preview_fell_below_g"].get<bool>() ? "" : ">=", s["preview_limit_below_g_mps2"].get<double>(),
                !s["preview_fell_below_g"].get<bool>() ? "(preview did not fall below g)"
                : !s["lqsi_fell_below_g"].get<bool>() ? ">="
                                                      : "=",
                s["lqsi_over_preview_below_g"].get<double>());
  std::printf("(a point whose gait reaches |c_z''| >= g commands a negative ground force at the top of a swing: the\n"
              " robot hops; 'below g' limits leave those points out)\n");
  // A robot given as a URDF path is named by its file's stem.
  const std::string label = walk::isUrdfPath(base.robot) ? fs::path(base.robot).stem().string() : base.robot;
  const std::string png = (fs::path(out_dir) / (label + "_height_sweep.png")).string();
  walk::plot::writePng(png, charts);
  const std::string json_path = (fs::path(out_dir) / (label + "_height_sweep.json")).string();
  writeJson(json_path, j);
  std::printf("report: %s, plot: %s\n", json_path.c_str(), png.c_str());
  return j;
}

}  // namespace walk::sim_tool
