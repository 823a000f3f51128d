// The CAN master's per-cycle cost for the small robot's 24 joints on three buses, user-space
// transport included: CanMotors::write (RPDOs + SYNC encoded, queued, sent to the hubs) and
// CanMotors::read (TPDOs received and decoded, heartbeat supervision), against the in-process
// hubs and emulator in lockstep. Per cycle and bus the RPDOs + SYNC go to the hub as one packet
// and the TPDOs come back as one (user_space_bus.hpp: 1-64 frames per SEQPACKET packet).
//   BM_CanMasterCycle24:           CPU time of the master's thread per cycle (its own cost: the
//                                  encoding, the queue and the socket system calls; waiting for the
//                                  emulator does not count);
//   BM_CanMasterCycle24/real_time: the whole lockstep round trip (master -> hub -> emulator, 25
//                                  PID ticks x 24 nodes -> hub -> master), wall time.
#include <benchmark/benchmark.h>

#include "../can/can_rig.hpp"

namespace {

void runCycles(benchmark::State& state) {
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
  cmd.kp.setConstant(300.0);
  cmd.kd.setConstant(3.0);
  for (auto _ : state) {
    motors->write(cmd);
    motors->read(s);
    benchmark::DoNotOptimize(s.q.data());
  }
  if (motors->safeStopped()) state.SkipWithError(motors->alarmText().c_str());
  state.counters["lockstep_timeouts"] = static_cast<double>(motors->master(0).stats().lockstep_timeouts);
}

void BM_CanMasterCycle24(benchmark::State& state) { runCycles(state); }
BENCHMARK(BM_CanMasterCycle24)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CanMasterCycle24)->Name("BM_CanMasterCycle24/real_time")->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace
