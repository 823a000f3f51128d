// walk-plan lqsi: plan the horizontal COG for a ZMP / COG-height reference (chapter 4).
//
//   walk-plan lqsi --in REF.csv --out OUT.csv [--controller lqsi|preview|tracking|modified]
//                  [--dt 0.005] [--qx 10,0,1] [--q 1e6] [--r 1e-3] [--hold zoh|triangular]
//
// REF.csv: header + columns t,zmp_x,zmp_y,zmp_z,cog_z (any order, SI, t = k dt from 0).
// OUT.csv: t,cog_x,cog_y,cog_z,cogd_x,cogd_y,zmp_x,zmp_y,zmp_true_x,zmp_true_y.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "command_registry.hpp"
#include "walk/lqsi/offline_planner.hpp"
#include "walk/lqsi/reference_csv.hpp"

namespace {

using namespace walk::lqsi;

struct LqsiOptions {
  std::string in, out;
  std::string controller = "lqsi";
  double dt_s = 0.005;
  std::vector<double> qx;  // empty: default
  double q = 1e6;
  double r = 1e-3;
  std::string hold = "zoh";
};

Hold parseHold(const std::string& s) {
  if (s == "zoh") return Hold::zero_order;
  if (s == "triangular") return Hold::triangular;
  throw std::invalid_argument("--hold must be zoh or triangular, got '" + s + "'");
}

void writePlanCsv(const std::string& path, const PlanResult& p) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << "t,cog_x,cog_y,cog_z,cogd_x,cogd_y,zmp_x,zmp_y,zmp_true_x,zmp_true_y\n";
  char line[512];
  for (std::size_t k = 0; k < p.t_s.size(); ++k) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  p.t_s[k], p.cog_x_m[k], p.cog_y_m[k], p.cog_z_m[k], p.cogd_x_mps[k],
                  p.cogd_y_mps[k], p.zmp_x_m[k], p.zmp_y_m[k], p.zmp_true_x_m[k],
                  p.zmp_true_y_m[k]);
    f << line;
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

void run(const LqsiOptions& o) {
  PlanOptions plan;
  plan.controller = parsePatternGenerator(o.controller);
  plan.lqsi.dt_s = o.dt_s;
  plan.lqsi.Q = o.q;
  plan.lqsi.R = o.r;
  plan.lqsi.hold = parseHold(o.hold);
  if (!o.qx.empty()) {
    if (o.qx.size() != 3) {
      throw std::invalid_argument("--qx takes the 3 diagonal entries of Qx, e.g. 10,0,1");
    }
    for (double q : o.qx) {
      if (!(q >= 0.0) || !std::isfinite(q)) {
        throw std::invalid_argument("--qx entries must be finite and >= 0, got " + std::to_string(q));
      }
    }
    const Eigen::Matrix3d Qx = Eigen::Vector3d(o.qx[0], o.qx[1], o.qx[2]).asDiagonal();
    plan.lqsi.Qx = Qx;
    plan.modified_qx = Qx;
  }
  const ReferenceSamples ref = readReferenceCsv(o.in, o.dt_s);
  const PlanResult result = planOffline(ref, plan);
  writePlanCsv(o.out, result);
  std::cout << o.controller << ": " << ref.size() << " samples, mean |true ZMP - reference| = "
            << meanTrueZmpError(result, ref) * 1e3 << " mm -> " << o.out << "\n";
}

void setup(CLI::App& app) {
  auto opts = std::make_shared<LqsiOptions>();
  CLI::App* sub = app.add_subcommand(
      "lqsi", "Plan the horizontal COG so the ZMP follows a reference while c_z and the ground "
              "height change (LQSI, chapter 4), or with one of its baselines");
  sub->add_option("--in", opts->in, "Reference CSV: t,zmp_x,zmp_y,zmp_z,cog_z (SI units)")
      ->required();
  sub->add_option("--out", opts->out,
                  "Output CSV: t,cog_x,cog_y,cog_z,cogd_x,cogd_y,zmp_x,zmp_y,zmp_true_x,zmp_true_y")
      ->required();
  sub->add_option("--controller", opts->controller, "lqsi | preview | tracking | modified")
      ->check(CLI::IsMember({"lqsi", "preview", "tracking", "modified"}))
      ->capture_default_str();
  sub->add_option("--dt", opts->dt_s, "Sample time [s]; t must be evenly spaced by it")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--qx", opts->qx,
                  "Diagonal of Qx (lqsi: state-increment weight, default 10,0,1 (4-22); "
                  "modified: state weight, default 0,0.001,0 (4-53))")
      ->delimiter(',')
      ->expected(3);
  sub->add_option("--q", opts->q, "ZMP tracking weight Q (also Q_N)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--r", opts->r, "Input weight R")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--hold", opts->hold, "Discretisation: zoh (4-12) or triangular (Fig. 8-1)")
      ->check(CLI::IsMember({"zoh", "triangular"}))
      ->capture_default_str();
  sub->callback([opts] { run(*opts); });
}

walk::plan::CommandRegistration registration("lqsi", setup);

}  // namespace
