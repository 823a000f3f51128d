// One emulated motor node driven frame by frame (no bus): the Fig. 7-4 states, the CiA 402
// enabling sequence, PID step response on the DC motor model, IP FIFO of 4, homing, SDO, faults.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "walk/can/canopen.hpp"
#include "walk/can/motor_node.hpp"
#include "walk/can/sdo.hpp"

namespace walk::can {
namespace {

using namespace canopen;

struct NodeFixture {
  CanConfig robot;
  JointCanConfig joint;
  std::vector<CanFrame> out;
  std::unique_ptr<MotorNode> node;
  explicit NodeFixture(DriveMode mode = DriveMode::CyclicSyncPosition, CspInterpolation interpolation = CspInterpolation::Linear,
                       bool lockstep = true) {
    robot.mode = mode;
    robot.interpolation = interpolation;
    joint.joint = "test_joint";
    joint.node = 5;
    joint.q_index = 0;
    joint.gains = {300.0, 3000.0, 3.0};
    joint.q_min_rad = -2.0;
    joint.q_max_rad = 2.0;
    node = std::make_unique<MotorNode>(joint, robot, lockstep);
    node->powerOn(out);
  }
  void send(const CanFrame& f) { node->handle(f, out); }
  void sdoWrite(std::uint16_t index, std::uint8_t sub, std::uint32_t v, int size) {
    out.clear();
    send(sdo::downloadRequest(5, index, sub, v, size));
    ASSERT_EQ(out.size(), 1u);
    ASSERT_EQ(sdo::parse(out[0]).kind, sdo::Kind::DownloadResponse) << "0x" << std::hex << index;
  }
  double cpr() const { return joint.motor.countsPerRad(); }
  // RPDO2 (controlword, acts at once), then RPDO1 (target, velocity offset, torque offset).
  void rpdo(std::uint16_t cw, double q_rad, double tau_ff_permille = 0, double v_ff_rad_s = 0) {
    std::uint8_t c[2];
    putU16(c, cw);
    send(makeFrame(kRpdo2Base + 5, c, 2));
    std::uint8_t d[8];
    putU32(d, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(q_rad * cpr()))));
    putU16(d + 4, static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(v_ff_rad_s * 1e3))));
    putU16(d + 6, static_cast<std::uint16_t>(static_cast<std::int16_t>(tau_ff_permille)));
    send(makeFrame(kRpdo1Base + 5, d, 8));
  }
  void sync() { send(makeFrame(kSyncId, nullptr, 0)); }
  void enable() {
    send(makeFrame(kNmtId, {0x01, 5}));
    rpdo(kCwShutdown, 0);
    rpdo(kCwSwitchOn, 0);
    rpdo(kCwEnableOperation, node->measuredPosition());
  }
  int count(std::uint32_t id) const {
    int n = 0;
    for (const CanFrame& f : out) n += frameId(f) == id;
    return n;
  }
};

TEST(MotorNode, BootsAndFollowsTheCia402Sequence) {
  NodeFixture fx;
  ASSERT_EQ(fx.out.size(), 1u);
  EXPECT_EQ(frameId(fx.out[0]), kHeartbeatBase + 5);
  EXPECT_EQ(fx.out[0].data[0], 0x00) << "boot-up";
  EXPECT_EQ(fx.node->nmtState(), NmtState::PreOperational);
  EXPECT_EQ(fx.node->lastSecondary(), SecondaryState::InitParameters);
  EXPECT_EQ(fx.node->primary(), PrimaryState::Idle);
  fx.out.clear();
  fx.send(makeFrame(kNmtId, {0x01, 0}));
  EXPECT_EQ(fx.node->nmtState(), NmtState::Operational);
  ASSERT_EQ(fx.count(kTpdo2Base + 5), 1) << "statusword on entering operational";
  fx.rpdo(kCwShutdown, 0);
  EXPECT_EQ(fx.node->driveState(), DriveState::ReadyToSwitchOn);
  fx.rpdo(kCwSwitchOn, 0);
  EXPECT_EQ(fx.node->driveState(), DriveState::SwitchedOn);
  fx.rpdo(kCwEnableOperation, 0);
  EXPECT_EQ(fx.node->driveState(), DriveState::OperationEnabled);
  EXPECT_EQ(fx.node->primary(), PrimaryState::PidControl);
  EXPECT_EQ(driveState(fx.node->statusword()), DriveState::OperationEnabled);
}

TEST(MotorNode, PidTracksAStepThroughTheGearbox) {
  NodeFixture fx;
  fx.enable();
  fx.node->setLoadTorque(1.0);  // a constant load at the joint
  for (int i = 0; i < 200; ++i) {  // 1 s
    fx.rpdo(kCwEnableOperation, 0.1);  // a step inside the following-error window (0.2 rad)
    fx.sync();
  }
  EXPECT_NEAR(fx.node->truePosition(), 0.1, 2e-4) << "the integral removes the load's error";
  EXPECT_NEAR(fx.node->motor().jointTorque(), 1.0, 0.1);
  EXPECT_NEAR(fx.node->time_s(), 1.0, 1e-9) << "lockstep: one control period per SYNC";
  const NodeCounters& c = fx.node->counters();
  EXPECT_EQ(c.primary_ticks[static_cast<std::size_t>(PrimaryState::PidControl)], 5000u) << "PID at 5 kHz";
  EXPECT_EQ(c.secondary_runs[static_cast<std::size_t>(SecondaryState::ReadSensors)], 200u);
  // TPDO1 after each SYNC: position in counts, the encoder quantisation of the true angle.
  fx.out.clear();
  fx.rpdo(kCwEnableOperation, 0.1);
  fx.sync();
  ASSERT_EQ(fx.count(kTpdo1Base + 5), 1);
  for (const CanFrame& f : fx.out) {
    if (frameId(f) == kTpdo1Base + 5) {
      const double q = static_cast<std::int32_t>(getU32(f.data)) / fx.cpr();
      EXPECT_LE(std::abs(q - fx.node->truePosition()), 1.0 / fx.cpr());
      EXPECT_NEAR(static_cast<std::int16_t>(getU16(f.data + 6)) * 1e-3 * fx.joint.motor.ratedTorqueNm(), 1.0, 0.1);
    }
  }
}

TEST(MotorNode, StaticFrictionHoldsAnUnpoweredJoint) {
  NodeFixture fx;
  fx.node->setMechanismPosition(0.5);
  fx.node->setLoadTorque(0.5 * fx.joint.motor.coulomb_Nm);
  for (int i = 0; i < 20; ++i) fx.sync();
  EXPECT_DOUBLE_EQ(fx.node->truePosition(), 0.5);
  fx.node->setLoadTorque(0.5);  // above the friction: it falls
  for (int i = 0; i < 20; ++i) fx.sync();
  EXPECT_LT(fx.node->truePosition(), 0.45);
}

// CSP with velocity offsets: the cubic (Hermite) reference through (set-point, velocity offset)
// pairs reproduces a parabola q = a t^2 between the set-points (to the encoder's quantisation),
// where the linear ramp is off by up to a T^2 / 4 in the middle of a period.
double midPeriodErrorOnAParabola(CspInterpolation interpolation) {
  NodeFixture fx(DriveMode::CyclicSyncPosition, interpolation, /*lockstep=*/false);
  fx.enable();
  const double T = fx.robot.control_period_s, a = 20.0, tick = 1.0 / 5000.0;  // up to 4 rad/s: within the motor's reach
  double worst = 0.0;
  for (int k = 0; k <= 20; ++k) {
    const double t = k * T;
    fx.rpdo(kCwEnableOperation, a * t * t, 0, 2.0 * a * t);
    fx.sync();  // free running: sample, then latch the set-point for the next period
    // The reference moves from set-point k-1 to set-point k over the next 25 ticks: after 12 it
    // stands for t - T + 12 ticks.
    fx.node->advance(12 * tick, fx.out);
    const double tm = t - T + 12 * tick;
    if (k > 1) worst = std::max(worst, std::abs(fx.node->reference() - a * tm * tm));
    fx.node->advance(13 * tick, fx.out);
  }
  return worst;
}

TEST(MotorNode, CubicInterpolationFollowsPositionAndVelocityOffsets) {
  const double T = 0.005, a = 20.0;
  const double cubic = midPeriodErrorOnAParabola(CspInterpolation::Cubic);
  const double linear = midPeriodErrorOnAParabola(CspInterpolation::Linear);
  EXPECT_LT(cubic, 2e-5) << "the Hermite cubic of a parabola is the parabola";
  EXPECT_NEAR(linear, a * T * T * 0.48 * 0.52, 2e-5) << "the chord of a parabola misses it by a T^2 s (1 - s)";
}

TEST(MotorNode, InterpolatedPositionBuffersFourSetpoints) {
  NodeFixture fx(DriveMode::InterpolatedPosition);
  fx.sdoWrite(kModesOfOperation, 0, 7, 1);
  fx.enable();
  const std::uint16_t cw = kCwEnableOperation | kCwOperationModeBit4;
  for (int k = 1; k <= 4; ++k) fx.rpdo(cw, 0.01 * k);
  EXPECT_EQ(fx.node->ipBufferLevel(), 4);
  fx.rpdo(cw, 0.05);
  EXPECT_EQ(fx.node->counters().ip_overflows, 1u) << "a fifth set-point does not fit";
  for (int k = 0; k < 4; ++k) fx.sync();
  EXPECT_EQ(fx.node->ipBufferLevel(), 0);
  EXPECT_NEAR(fx.node->reference(), 0.04, 1e-4);
  fx.sync();
  EXPECT_EQ(fx.node->counters().ip_underflows, 1u);
  // Read the buffer size over SDO: 0x60C4 sub 2.
  fx.out.clear();
  fx.send(sdo::uploadRequest(5, kInterpolationBuffer, 2));
  ASSERT_EQ(fx.out.size(), 1u);
  EXPECT_EQ(sdo::parse(fx.out[0]).value, 4u);
}

TEST(MotorNode, HomingRunsTheMechanismInitialisation) {
  NodeFixture fx;
  fx.joint.home_switch_rad = 0.1;
  fx.node = std::make_unique<MotorNode>(fx.joint, fx.robot, true);
  fx.node->powerOn(fx.out);
  fx.node->setMechanismPosition(-0.2, 0.7);  // the encoder is 0.7 rad off before homing
  fx.sdoWrite(kModesOfOperation, 0, 6, 1);
  fx.sdoWrite(kHomingMethod, 0, 19, 1);
  fx.sdoWrite(kHomingSpeed, 1, static_cast<std::uint32_t>(0.5 * fx.cpr()), 4);
  fx.sdoWrite(kHomeOffset, 0, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(0.1 * fx.cpr()))), 4);
  fx.enable();
  fx.rpdo(kCwEnableOperation | kCwOperationModeBit4, 0);
  EXPECT_EQ(fx.node->primary(), PrimaryState::MechanismInit);
  int n = 0;
  while (!fx.node->homed() && n < 400) {
    fx.rpdo(kCwEnableOperation | kCwOperationModeBit4, 0);
    fx.sync();
    ++n;
  }
  ASSERT_TRUE(fx.node->homed());
  EXPECT_EQ(fx.node->primary(), PrimaryState::PidControl);
  EXPECT_NEAR(fx.node->measuredPosition(), fx.node->truePosition(), 2.0 / fx.cpr()) << "encoder calibrated at the switch";
  EXPECT_GT(fx.node->counters().secondary_runs[static_cast<std::size_t>(SecondaryState::SetEncoder)], 0u);
  EXPECT_TRUE(fx.node->statusword() & kSwOperationModeBit12) << "homing attained";
}

TEST(MotorNode, SdoAbortsUnknownObjectsAndBadValues) {
  NodeFixture fx;
  fx.out.clear();
  fx.send(sdo::uploadRequest(5, 0x5555, 0));
  ASSERT_EQ(fx.out.size(), 1u);
  EXPECT_EQ(sdo::parse(fx.out[0]).kind, sdo::Kind::Abort);
  EXPECT_EQ(sdo::parse(fx.out[0]).value, sdo::kAbortNoObject);
  fx.out.clear();
  fx.send(sdo::downloadRequest(5, kModesOfOperation, 0, 3, 1));
  EXPECT_EQ(sdo::parse(fx.out[0]).value, sdo::kAbortValueRange);
  fx.out.clear();
  fx.send(sdo::downloadRequest(5, kPidGains, 1, sdo::floatBits(-1.0f), 4));
  EXPECT_EQ(sdo::parse(fx.out[0]).value, sdo::kAbortValueRange);
  fx.sdoWrite(kProducerHeartbeatTime, 0, 50, 2);
  fx.out.clear();
  for (int i = 0; i < 20; ++i) fx.sync();  // 100 ms
  EXPECT_EQ(fx.count(kHeartbeatBase + 5), 3) << "heartbeats at 0, 50 and 100 ms";
}

TEST(MotorNode, FaultsSendEmcyAndFaultResetNeedsTheCauseGone) {
  NodeFixture fx;
  fx.enable();
  fx.out.clear();
  std::vector<CanFrame> emcy_frames;  // the EMCY frames the node emits (not checked here)
  fx.node->injectFault(NodeFault::OverCurrent, emcy_frames);
  for (int i = 0; i < 3; ++i) {
    fx.rpdo(kCwEnableOperation, 0);
    fx.sync();
  }
  EXPECT_EQ(fx.node->driveState(), DriveState::Fault);
  ASSERT_EQ(fx.count(kEmcyBase + 5), 1);
  for (const CanFrame& f : fx.out) {
    if (frameId(f) == kEmcyBase + 5) {
      EXPECT_EQ(getU16(f.data), kEmcyOverCurrent);
    }
  }
  EXPECT_EQ(fx.node->primary(), PrimaryState::Idle) << "motor off in fault";
  fx.rpdo(kCwFaultReset, 0);
  EXPECT_EQ(fx.node->driveState(), DriveState::Fault) << "the cause is still there";
  fx.node->clearFault(emcy_frames);
  fx.rpdo(0, 0);
  fx.out.clear();
  fx.rpdo(kCwFaultReset, 0);
  EXPECT_EQ(fx.node->driveState(), DriveState::SwitchOnDisabled);
  ASSERT_EQ(fx.count(kEmcyBase + 5), 1);
  EXPECT_EQ(getU16(fx.out[0].data), kEmcyNoError);
}

}  // namespace
}  // namespace walk::can
