// The simulated world (issue 5): one physics step of a robot standing on two feet in a crouched
// posture, the servos holding it (motors' servo rows + Bullet step + contact forces), and one
// 5 ms control cycle (5 physics steps with the F/T and IMU sampling). Target (issue 5): the small
// robot's physics step at most 100 us median. Where the step's time goes: docs/SIM.md.
#include <benchmark/benchmark.h>

#include "robots.hpp"
#include "walk/sim/joint_gains.hpp"
#include "walk/sim/sim_runner.hpp"
#include "walk/sim/standing_pose.hpp"

namespace {

walk::sim::MotorParams servoMode(walk::sim::ServoMode mode) {
  walk::sim::MotorParams p;
  p.mode = mode;
  return p;
}

struct Standing {
  explicit Standing(const walk::Model& model, walk::sim::ServoMode mode = walk::sim::ServoMode::Implicit,
                    const walk::sim::WorldParams& params = {})
      : world(model, walk::terrain::Terrain(), params), motors(world, servoMode(mode)), sensors(world), command(model.nq()) {
    const Eigen::VectorXd q0 = walk::sim::crouchedPosture(model);
    const walk::sim::StandingPlacement place = walk::sim::standingPlacement(model, q0);
    world.setRobotState(q0, Eigen::VectorXd::Zero(model.nq()), place.X_WPelvis);
    const walk::sim::JointGains g = mode == walk::sim::ServoMode::Implicit ? walk::sim::servoGains(model)
                                                                           : walk::sim::explicitServoGains(world);
    command.q_target = q0;
    command.kp = g.kp;
    command.kd = g.kd;
    motors.write(command);
    runner = std::make_unique<walk::sim::SimRunner>(world, motors, sensors);
    for (int i = 0; i < 100; ++i) runner->runCycle();  // 0.5 s: settled on both feet
  }
  walk::sim::World world;
  walk::sim::SimulatedMotors motors;
  walk::sim::Sensors sensors;
  walk::hw::JointCommand command;
  std::unique_ptr<walk::sim::SimRunner> runner;
};

const walk::Model& robot(const std::string& name) {
  return name == "small" ? walk::test::smallRobot() : walk::test::adultRobot();
}

int footContactPoints(const Standing& s, const walk::Model& model) {
  return s.world.bodyContact(model.legs[0].foot_body).points + s.world.bodyContact(model.legs[1].foot_body).points;
}

// Solver rows: "shared" = one M^-1 per step from the composite-rigid-body algorithm (the default,
// WorldParams::shared_mass_matrix_rows), "unit" = M^-1 from n + 6 Bullet unit-impulse passes,
// "bullet" = Bullet's own rows (one articulated-body pass per row).
walk::sim::WorldParams rowParams(const std::string& rows) {
  walk::sim::WorldParams p;
  p.shared_mass_matrix_rows = rows != "bullet";
  p.mass_matrix_method =
      rows == "unit" ? walk::sim::MassMatrixMethod::BulletUnitImpulses : walk::sim::MassMatrixMethod::CompositeRigidBody;
  return p;
}

void BM_PhysicsStep(benchmark::State& bench, const std::string& name,
                    walk::sim::ServoMode mode = walk::sim::ServoMode::Implicit, const std::string& rows = "shared") {
  const walk::Model& model = robot(name);
  Standing s(model, mode, rowParams(rows));
  for (auto _ : bench) {
    s.motors.applyTorques();
    s.world.step();
    benchmark::ClobberMemory();
  }
  bench.counters["dof"] = model.nq();
  bench.counters["foot_contacts"] = footContactPoints(s, model);
  bench.counters["solver_iterations"] = s.world.params().solver_iterations;
}

void BM_ControlCycle(benchmark::State& bench, const std::string& name) {
  const walk::Model& model = robot(name);
  Standing s(model);
  walk::hw::JointState state(model.nq());
  for (auto _ : bench) {
    s.motors.read(state);
    s.motors.write(s.command);
    s.runner->runCycle();
    benchmark::DoNotOptimize(s.sensors.readings().zmp.p_W.data());
  }
  bench.counters["physics_steps"] = s.runner->stepsPerCycle();
}

}  // namespace

BENCHMARK_CAPTURE(BM_PhysicsStep, small_standing, std::string("small"))->Name("PhysicsStep/small_standing")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStep, adult_standing, std::string("adult"))->Name("PhysicsStep/adult_standing")->Unit(benchmark::kMicrosecond);
// The same step with the explicit servo (torques added before the step, no servo rows in the
// solver): what the 24 implicit servo rows cost.
BENCHMARK_CAPTURE(BM_PhysicsStep, small_standing_explicit_servo, std::string("small"), walk::sim::ServoMode::Explicit)
    ->Name("PhysicsStep/small_standing_explicit_servo")->Unit(benchmark::kMicrosecond);
// The same small-robot step with Bullet's own solver rows, and with M^-1 from Bullet's unit
// impulses: what the shared inverse inertia saves, and which way of getting it is faster.
BENCHMARK_CAPTURE(BM_PhysicsStep, small_standing_bullet_rows, std::string("small"), walk::sim::ServoMode::Implicit,
                  std::string("bullet"))
    ->Name("PhysicsStep/small_standing_bullet_rows")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStep, small_standing_unit_impulse_rows, std::string("small"),
                  walk::sim::ServoMode::Implicit, std::string("unit"))
    ->Name("PhysicsStep/small_standing_unit_impulse_rows")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStep, adult_standing_bullet_rows, std::string("adult"), walk::sim::ServoMode::Implicit,
                  std::string("bullet"))
    ->Name("PhysicsStep/adult_standing_bullet_rows")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControlCycle, small_standing, std::string("small"))->Name("ControlCycle5ms/small_standing")->Unit(benchmark::kMicrosecond);
// The adult's cycle: issue 5 asks for its 10-step walk at least 3x faster than real time (a cycle
// within 5 ms / 3 = 1.67 ms, the walking controller included).
BENCHMARK_CAPTURE(BM_ControlCycle, adult_standing, std::string("adult"))->Name("ControlCycle5ms/adult_standing")->Unit(benchmark::kMicrosecond);
