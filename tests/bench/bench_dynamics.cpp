// Newton-Euler inverse dynamics (2-19..2-28), stance foot fixed: one pass, on the shipped robots
// (small: 24 DOF, adult: 50 DOF) and the test biped (18 DOF). Kinematics are computed once
// outside the timed loop; NewtonEulerWithKinematics times forward kinematics + Newton-Euler.
#include <benchmark/benchmark.h>

#include <random>

#include "test_models.hpp"
#include "walk/dynamics/newton_euler.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/model/urdf_loader.hpp"

namespace {

walk::Model benchModel(const std::string& name) {
  if (name == "test_biped") return walk::test::makeTestBiped();
  return walk::loadUrdf(walk::robotUrdfPath(name));
}

struct State {
  Eigen::VectorXd q, q_dot, q_ddot;
};

State randomState(const walk::Model& model) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s{walk::test::randomPosture(model, 42), Eigen::VectorXd(model.nq()), Eigen::VectorXd(model.nq())};
  for (int i = 0; i < model.nq(); ++i) {
    s.q_dot[i] = 2.0 * u(rng);
    s.q_ddot[i] = 10.0 * u(rng);
  }
  return s;
}

void BM_NewtonEuler(benchmark::State& bench, const std::string& name) {
  const walk::Model model = benchModel(name);
  const State s = randomState(model);
  walk::KinematicsData kin(model);
  walk::NewtonEulerData ne(model);
  walk::forwardKinematicsFixedFoot(model, s.q, walk::Side::Left, walk::Pose::Identity(), kin);
  for (auto _ : bench) {
    walk::newtonEulerFixedFoot(model, kin, s.q_dot, s.q_ddot, walk::Side::Left, ne);
    benchmark::DoNotOptimize(ne.tau.data());
    benchmark::DoNotOptimize(ne.ground);
    benchmark::ClobberMemory();
  }
  bench.counters["dof"] = model.nq();
}

void BM_NewtonEulerWithKinematics(benchmark::State& bench, const std::string& name) {
  const walk::Model model = benchModel(name);
  const State s = randomState(model);
  walk::KinematicsData kin(model);
  walk::NewtonEulerData ne(model);
  for (auto _ : bench) {
    walk::forwardKinematicsFixedFoot(model, s.q, walk::Side::Left, walk::Pose::Identity(), kin);
    walk::newtonEulerFixedFoot(model, kin, s.q_dot, s.q_ddot, walk::Side::Left, ne);
    benchmark::DoNotOptimize(ne.tau.data());
    benchmark::ClobberMemory();
  }
  bench.counters["dof"] = model.nq();
}

}  // namespace

BENCHMARK_CAPTURE(BM_NewtonEuler, small, std::string("small"))->Name("NewtonEuler/small");
BENCHMARK_CAPTURE(BM_NewtonEuler, adult, std::string("adult"))->Name("NewtonEuler/adult");
BENCHMARK_CAPTURE(BM_NewtonEuler, test_biped, std::string("test_biped"))->Name("NewtonEuler/test_biped");
BENCHMARK_CAPTURE(BM_NewtonEulerWithKinematics, small, std::string("small"))->Name("NewtonEulerWithKinematics/small");
BENCHMARK_CAPTURE(BM_NewtonEulerWithKinematics, adult, std::string("adult"))->Name("NewtonEulerWithKinematics/adult");
