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
#include <chrono>

#include <benchmark/benchmark.h>

#include "../can/can_rig.hpp"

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
