// SDO frames, CiA 402 state decoding and candump log lines.
#include <gtest/gtest.h>

#include "walk/can/candump_log.hpp"
#include "walk/can/canopen.hpp"
#include "walk/can/sdo.hpp"

namespace walk::can {
namespace {

TEST(Sdo, ExpeditedDownloadAndUploadRoundTrip) {
  const CanFrame w = sdo::downloadRequest(5, 0x6065, 0, 0x01020304, 4);
  EXPECT_EQ(frameId(w), 0x605u);
  EXPECT_EQ(w.data[0], 0x23);
  sdo::Message m = sdo::parse(w);
  EXPECT_EQ(m.kind, sdo::Kind::DownloadRequest);
  EXPECT_EQ(m.index, 0x6065);
  EXPECT_EQ(m.value, 0x01020304u);
  EXPECT_EQ(m.size, 4);
  const CanFrame w2 = sdo::downloadRequest(5, 0x1017, 0, 50, 2);
  EXPECT_EQ(w2.data[0], 0x2B);
  EXPECT_EQ(sdo::parse(w2).size, 2);
  const CanFrame r = sdo::uploadResponse(5, 0x6041, 0, 0x0637, 2);
  EXPECT_EQ(frameId(r), 0x585u);
  m = sdo::parse(r);
  EXPECT_EQ(m.kind, sdo::Kind::UploadResponse);
  EXPECT_EQ(m.value, 0x0637u);
  const CanFrame a = sdo::abort(5, 0x1234, 1, sdo::kAbortNoObject, true);
  m = sdo::parse(a);
  EXPECT_EQ(m.kind, sdo::Kind::Abort);
  EXPECT_EQ(m.value, sdo::kAbortNoObject);
  EXPECT_THROW(sdo::downloadRequest(5, 0x6065, 0, 1, 5), std::invalid_argument);
  EXPECT_FLOAT_EQ(sdo::bitsFloat(sdo::floatBits(3.25f)), 3.25f);
}

TEST(Cia402, StatuswordDecoding) {
  using canopen::DriveState;
  EXPECT_EQ(canopen::driveState(0x0240), DriveState::SwitchOnDisabled);
  EXPECT_EQ(canopen::driveState(0x0231), DriveState::ReadyToSwitchOn);
  EXPECT_EQ(canopen::driveState(0x0233), DriveState::SwitchedOn);
  EXPECT_EQ(canopen::driveState(0x1637), DriveState::OperationEnabled);
  EXPECT_EQ(canopen::driveState(0x0208), DriveState::Fault);
  EXPECT_EQ(canopen::controlwordTowardsEnabled(DriveState::SwitchOnDisabled), canopen::kCwShutdown);
  EXPECT_EQ(canopen::controlwordTowardsEnabled(DriveState::ReadyToSwitchOn), canopen::kCwSwitchOn);
  EXPECT_EQ(canopen::controlwordTowardsEnabled(DriveState::SwitchedOn), canopen::kCwEnableOperation);
}

TEST(Candump, LinesRoundTripInCanUtilsFormat) {
  char buf[96];
  const CanFrame f = makeFrame(0x123, {0xDE, 0xAD, 0xBE, 0xEF});
  formatCandumpLine(buf, sizeof buf, 1436509052.249713, "can0", f);
  EXPECT_STREQ(buf, "(1436509052.249713) can0 123#DEADBEEF");
  const CandumpRecord r = parseCandumpLine(buf);
  EXPECT_EQ(r.iface, "can0");
  EXPECT_EQ(r.frame.can_id, 0x123u);
  EXPECT_EQ(r.frame.len, 4);
  EXPECT_EQ(r.frame.data[3], 0xEF);
  EXPECT_NEAR(r.t_s, 1436509052.249713, 1e-6);
  formatCandumpLine(buf, sizeof buf, 1.0, "vcan0", makeFrame(0x080, nullptr, 0));
  EXPECT_STREQ(buf, "(1.000000) vcan0 080#");
  CanFrame e = makeFrame(0x100, {1});
  e.can_id = 0x1234567 | CAN_EFF_FLAG;
  formatCandumpLine(buf, sizeof buf, 2.5, "can1", e);
  EXPECT_STREQ(buf, "(2.500000) can1 01234567#01");
  EXPECT_EQ(parseCandumpLine(buf).frame.can_id, 0x1234567u | CAN_EFF_FLAG);
  EXPECT_THROW(parseCandumpLine("1.0 can0 123#00"), std::invalid_argument);
  EXPECT_THROW(parseCandumpLine("(1.0) can0 12G#00"), std::invalid_argument);
  EXPECT_THROW(parseCandumpLine("(1.0) can0 123#0"), std::invalid_argument);
}

}  // namespace
}  // namespace walk::can
