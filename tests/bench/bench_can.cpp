// The CAN master's per-cycle cost for the small robot's 24 joints on three buses, user-space
// transport included: CanMotors::write (24 RPDOs with target position + feed-forward torque and
// the 3 SYNCs encoded, queued by priority, sent) and CanMotors::read (the 24 TPDO1s received and
// decoded, heartbeats / EMCY / status handled, heartbeat supervision), against the in-process hub
// (one thread, 3 buses: arbitration and bus time per bus) and emulator (24 nodes, 25 PID ticks
// each per SYNC) in lockstep. Master and emulator each reach the 3 buses over one hub link
// (hub_link.hpp): per cycle one packet out (27 frames) and one back (24 TPDOs + any heartbeats).
//   BM_CanMasterCycle24:             CPU time of the master's thread per cycle (its own cost: the
//                                    encoding, the queue and the socket system calls; waiting for
//                                    the emulator does not count);
//   BM_CanMasterCycle24/real_time:   the whole lockstep round trip, wall time (master -> hub ->
//                                    emulator, 600 PID ticks -> hub -> master: three threads in
//                                    sequence on a shared machine);
//   BM_CanMasterCycle24/master_wall: wall time of write() + read() less the time read() was
//                                    blocked in poll() for the answers: the master's own work in
//                                    wall time, transport system calls included.
//
//   BM_CanBackendWalkCycle / BM_SimBackendWalkCycle: small_flat_10 walked in Bullet by the
//   WalkingController (tests/can/hil_walk.hpp); per walking cycle the wall time of the motors'
//   write() + read() - CAN: the master, the hub, the 24 emulated nodes (25 PID ticks each) and the
//   5 physics steps of BulletJointPlant; sim: SimRunner's 5 physics steps. Counters p50_us,
//   p99_us, max_us (wall) and cpu_p50_us, cpu_p99_us (process CPU time) over the walk's cycles
//   (one walk per iteration); the argument is the Bullet solver iterations.
#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "../can/can_rig.hpp"
#include "../can/hil_walk.hpp"

namespace {

enum class Measure { Cpu, RoundTrip, MasterWall };

void runCycles(benchmark::State& state, Measure measure) {
  const walk::can::CanConfig config = walk::can::test::smallConfig();
  walk::can::test::Rig rig(config);
  const walk::Model& model = walk::can::test::smallModel();
  for (int q = 0; q < 24; ++q) {
    const walk::JointLimits& l = model.bodies[static_cast<std::size_t>(walk::Model::bodyOfQ(q))].limits;
    rig.emulator().setMechanismPosition(q, 0.5 * (l.q_min_rad + l.q_max_rad));
  }
  auto motors = rig.motors(24);
  if (!motors->start(400)) {
    state.SkipWithError("CAN bring-up failed");
    return;
  }
  walk::hw::JointState s(24);
  motors->read(s);
  walk::hw::JointCommand cmd(24);
  cmd.q_target = s.q;
  cmd.tau_ff.setConstant(0.01);
  cmd.kp.setConstant(300.0);
  cmd.kd.setConstant(3.0);
  const std::uint64_t tpdo0 = motors->master(0).stats().tpdo1 + motors->master(1).stats().tpdo1 + motors->master(2).stats().tpdo1;
  std::uint64_t cycles = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double wait0 = motors->lockstepWait_s();
    motors->write(cmd);
    motors->read(s);
    benchmark::DoNotOptimize(s.q.data());
    if (measure == Measure::MasterWall)
      state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - (motors->lockstepWait_s() - wait0));
    ++cycles;
  }
  if (motors->safeStopped()) state.SkipWithError(motors->alarmText().c_str());
  const std::uint64_t tpdo = motors->master(0).stats().tpdo1 + motors->master(1).stats().tpdo1 + motors->master(2).stats().tpdo1 - tpdo0;
  state.counters["lockstep_timeouts"] = static_cast<double>(motors->master(0).stats().lockstep_timeouts + motors->master(1).stats().lockstep_timeouts +
                                                            motors->master(2).stats().lockstep_timeouts);
  state.counters["tpdo_per_cycle"] = cycles ? static_cast<double>(tpdo) / static_cast<double>(cycles) : 0.0;  // 24: every node answered every SYNC
}

void BM_CanMasterCycle24(benchmark::State& state) { runCycles(state, Measure::Cpu); }
void BM_CanMasterCycle24RoundTrip(benchmark::State& state) { runCycles(state, Measure::RoundTrip); }
void BM_CanMasterCycle24MasterWall(benchmark::State& state) { runCycles(state, Measure::MasterWall); }
BENCHMARK(BM_CanMasterCycle24)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CanMasterCycle24RoundTrip)->Name("BM_CanMasterCycle24/real_time")->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CanMasterCycle24MasterWall)->Name("BM_CanMasterCycle24/master_wall")->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {

// Arg: Bullet solver iterations (0: the backend's default).
void walkCycles(benchmark::State& state, walk::can::test::Motors motors) {
  const int iterations = state.range(0) > 0 ? static_cast<int>(state.range(0)) : 0;
  walk::can::test::HilResult last;
  std::vector<double> work, cpu;
  work.reserve(4000);
  cpu.reserve(4000);
  for (auto _ : state) {
    work.clear();
    cpu.clear();
    const walk::can::test::HilResult r = walk::can::test::walkScenario(
        "small_flat_10", motors, [&](double wall_s, double cpu_s) { work.push_back(wall_s); cpu.push_back(cpu_s); }, iterations);
    last = r;
    if (!r.finished || r.fell || r.safe_stopped) {
      state.SkipWithError(("the walk did not finish: " + r.fall_text + r.alarm + r.controller_error).c_str());
      return;
    }
  }
  if (work.empty()) return;
  std::sort(work.begin(), work.end());
  std::sort(cpu.begin(), cpu.end());
  const auto at = [](const std::vector<double>& v, double p) { return 1e6 * v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))]; };
  state.counters["p50_us"] = at(work, 0.5);
  state.counters["p99_us"] = at(work, 0.99);
  state.counters["max_us"] = 1e6 * work.back();
  // CPU time of the whole process (master + hub + emulator threads) per cycle: the work itself,
  // less dependent on how many other builds share the two cores.
  state.counters["cpu_p50_us"] = at(cpu, 0.5);
  state.counters["cpu_p99_us"] = at(cpu, 0.99);
  state.counters["cycles"] = static_cast<double>(work.size());
  // What the walk gave: the worst joint's mean tracking error (Table 7-4 form) and the soles' distance
  // from their final footholds.
  state.counters["worst_joint_deg"] = last.joint_error_mean_rad.size() ? last.joint_error_mean_rad.maxCoeff() * 180.0 / M_PI : 0.0;
  state.counters["foot_error_mm"] = 1e3 * std::max(last.final_foot_error_m[0], last.final_foot_error_m[1]);
}

void BM_CanBackendWalkCycle(benchmark::State& state) { walkCycles(state, walk::can::test::Motors::Can); }
void BM_SimBackendWalkCycle(benchmark::State& state) { walkCycles(state, walk::can::test::Motors::Sim); }
BENCHMARK(BM_CanBackendWalkCycle)->ArgName("iters")->Arg(100)->Arg(30)->Arg(15)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimBackendWalkCycle)->ArgName("iters")->Arg(0)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
