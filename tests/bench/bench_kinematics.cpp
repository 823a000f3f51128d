// Kinematics of chapter 3 on the shipped robots (small: 24 DOF, adult: 50 DOF) and the test
// biped (18 DOF). FkAndTaskJacobians is the per-IK-iteration cost the issue budgets: forward
// kinematics with the stance foot held, then every task Jacobian of (3-39) assembled into the
// preallocated global Jacobian (stance-foot orientation, swing-foot pose, hands and head
// positions, COG, angular momentum about z). The other benchmarks break that cost down.
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "test_models.hpp"
#include "walk/kinematics/cog_jacobian.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/frame_jacobian.hpp"
#include "walk/kinematics/global_jacobian.hpp"
#include "walk/kinematics/momentum_jacobian.hpp"
#include "walk/model/urdf_loader.hpp"

namespace {

const walk::Model& kinBenchModel(const std::string& name) {
  static std::map<std::string, walk::Model> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, name == "test_biped" ? walk::test::makeTestBiped() : walk::loadUrdf(walk::robotUrdfPath(name)))
             .first;
  return it->second;
}

void FkAndTaskJacobians(benchmark::State& state, const std::string& name) {
  const walk::Model& model = kinBenchModel(name);
  const Eigen::VectorXd q = walk::test::randomPosture(model, 42);
  const walk::TaskSet tasks = walk::makeBipedTaskSet(model);
  walk::KinematicsData kin(model);
  walk::GlobalJacobianWorkspace ws(model);
  Eigen::MatrixXd J(tasks.rows(), model.nq());
  const walk::JacobianRoot root = walk::JacobianRoot::fixedFoot(walk::Side::Left);
  for (auto _ : state) {
    walk::forwardKinematicsFixedFoot(model, q, root.stance, walk::Pose::Identity(), kin);
    walk::assembleGlobalJacobian(model, kin, root, tasks, ws, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
  state.counters["rows"] = tasks.rows();
  state.counters["dof"] = model.nq();
}

void ForwardKinematicsFixedFoot(benchmark::State& state, const std::string& name) {
  const walk::Model& model = kinBenchModel(name);
  const Eigen::VectorXd q = walk::test::randomPosture(model, 42);
  walk::KinematicsData kin(model);
  for (auto _ : state) {
    walk::forwardKinematicsFixedFoot(model, q, walk::Side::Left, walk::Pose::Identity(), kin);
    benchmark::DoNotOptimize(kin.p_WCog.data());
    benchmark::ClobberMemory();
  }
}

// One Jacobian kind at a fixed posture (kinematics outside the loop), F-form, left stance.
enum class Kind { SwingFootPose, Cog, Momentum };

void Jacobian(benchmark::State& state, const std::string& name, Kind kind) {
  const walk::Model& model = kinBenchModel(name);
  const walk::JacobianRoot root = walk::JacobianRoot::fixedFoot(walk::Side::Left);
  walk::KinematicsData kin(model);
  walk::forwardKinematicsFixedFoot(model, walk::test::randomPosture(model, 42), root.stance, walk::Pose::Identity(), kin);
  walk::MomentumData md(model);
  Eigen::MatrixXd J6(6, model.nq()), J_P(3, model.nq()), J_L(3, model.nq());
  const int swing_sole = model.legs[walk::index(walk::Side::Right)].sole_frame;
  for (auto _ : state) {
    switch (kind) {
      case Kind::SwingFootPose: walk::frameJacobian(model, kin, swing_sole, root, J6); break;
      case Kind::Cog: walk::cogJacobian(model, kin, root, J_P); break;
      case Kind::Momentum: walk::momentumJacobians(model, kin, root, md, J_P, J_L); break;
    }
    benchmark::DoNotOptimize(J6.data());
    benchmark::DoNotOptimize(J_P.data());
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK_CAPTURE(FkAndTaskJacobians, small, std::string("small"));
BENCHMARK_CAPTURE(FkAndTaskJacobians, adult, std::string("adult"));
BENCHMARK_CAPTURE(FkAndTaskJacobians, test_biped, std::string("test_biped"));
BENCHMARK_CAPTURE(ForwardKinematicsFixedFoot, small, std::string("small"));
BENCHMARK_CAPTURE(ForwardKinematicsFixedFoot, adult, std::string("adult"));
BENCHMARK_CAPTURE(Jacobian, small_swing_foot_pose, std::string("small"), Kind::SwingFootPose);
BENCHMARK_CAPTURE(Jacobian, small_cog, std::string("small"), Kind::Cog);
BENCHMARK_CAPTURE(Jacobian, small_momentum, std::string("small"), Kind::Momentum);
BENCHMARK_CAPTURE(Jacobian, adult_swing_foot_pose, std::string("adult"), Kind::SwingFootPose);
BENCHMARK_CAPTURE(Jacobian, adult_cog, std::string("adult"), Kind::Cog);
BENCHMARK_CAPTURE(Jacobian, adult_momentum, std::string("adult"), Kind::Momentum);
