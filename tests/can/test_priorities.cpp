// RTNET priorities on the wire: a saturating SDO transfer never delays a SYNC or an EMCY by more
// than one frame time. A discrete-event model of one 1 Mbit/s bus (BusArbiter: identifier
// arbitration, exact frame bit times): the master's SendQueue feeds its controller on every
// transmit-complete (as a CAN driver does), bulk frames only into an empty controller; the nodes'
// controllers hold their EMCYs. Contrast: the same traffic through a plain FIFO of the depth of
// the SocketCAN qdisc (txqueuelen 10).
#include <deque>

#include <gtest/gtest.h>

#include "walk/can/bus_arbiter.hpp"
#include "walk/can/canopen.hpp"
#include "walk/can/frame.hpp"
#include "walk/can/sdo.hpp"
#include "walk/can/send_queue.hpp"

namespace walk::can {
namespace {

constexpr double kBitrate = 1e6;

struct Result {
  double max_sync_delay_s = 0.0, max_emcy_delay_s = 0.0, max_frame_s = 0.0;
  int syncs = 0, emcys = 0, sdo_frames = 0;
};

// Runs 100 ms: 3000 SDO requests queued at t = 0 (far more than the bus carries: saturation),
// a SYNC posted every 5 ms by the master, an EMCY posted by node 7 every 7.3 ms. The delay of a
// frame is the time from its posting to its start on the wire, less the bus time of frames of
// other traffic sent in between (for a SYNC: the EMCYs, which may hold the wire when the SYNC is
// posted or beat a bulk frame already in the master's controller; for an EMCY: the SYNCs, which
// win arbitration against it): what remains is the blocking by the SDO transfer.
Result simulate(bool priority_queue) {
  BusArbiter bus(kBitrate, 2);
  const int master = 0, node = 1;
  SendQueue queue(4096);
  std::deque<CanFrame> fifo;  // the plain FIFO alternative
  constexpr int kFifoDepth = 10;
  for (int i = 0; i < 3000; ++i) {
    const CanFrame f = sdo::downloadRequest(1 + i % 24, canopen::kPidGains, 1, static_cast<std::uint32_t>(i) * 2654435761u, 4);
    if (priority_queue) queue.push(f);
    else fifo.push_back(f);
  }
  Result r;
  double next_sync = 0.0005, next_emcy = 0.0011;
  std::deque<double> sync_posted, emcy_posted;
  double emcy_higher_s = 0.0;  // SYNC bus time since the oldest pending EMCY was posted
  double sync_other_s = 0.0;   // EMCY bus time since the oldest pending SYNC was posted
  int in_controller = 0;       // master frames in its controller FIFO, not yet on the wire
  auto refill = [&](double now) {
    if (priority_queue) {
      CanFrame f;
      Priority p;
      // Cyclic/alarm frames go straight in; a bulk frame only into an empty controller.
      while (in_controller < kFifoDepth && queue.pop(f, p, in_controller == 0)) {
        bus.enqueue(master, f, now);
        ++in_controller;
        if (p == Priority::Bulk) break;
      }
    } else {
      while (in_controller < kFifoDepth && !fifo.empty()) {
        bus.enqueue(master, fifo.front(), now);
        fifo.pop_front();
        ++in_controller;
      }
    }
  };
  // Posts the events up to time `until`, in time order.
  auto post = [&](double until) {
    while (next_sync <= until || next_emcy <= until) {
      if (next_sync <= next_emcy) {
        const CanFrame s = makeFrame(canopen::kSyncId, nullptr, 0);
        if (priority_queue) queue.push(s);
        else fifo.push_back(s);
        if (sync_posted.empty()) sync_other_s = 0.0;
        sync_posted.push_back(next_sync);
        refill(next_sync);
        next_sync += 0.005;
      } else {
        bus.enqueue(node, makeFrame(canopen::kEmcyBase + 7, {0x10, 0x23, 0x03, 0, 0, 0, 0, 0}), next_emcy);
        if (emcy_posted.empty()) emcy_higher_s = 0.0;
        emcy_posted.push_back(next_emcy);
        next_emcy += 0.0073;
      }
    }
  };
  refill(0.0);
  double t = 0.0;
  while (t < 0.1) {
    Transmission tx;
    if (!bus.transmit(tx)) {  // idle bus: jump to the next event
      t = std::min(next_sync, next_emcy);
      post(t);
      continue;
    }
    if (tx.port == master) --in_controller;  // on the wire: it left the controller's FIFO
    post(tx.end_s);                          // what happens while it is on the wire
    t = tx.end_s;
    r.max_frame_s = std::max(r.max_frame_s, tx.end_s - tx.start_s);
    const std::uint32_t id = frameId(tx.frame);
    if (id == canopen::kSyncId) {
      r.max_sync_delay_s = std::max(r.max_sync_delay_s, tx.start_s - sync_posted.front() - sync_other_s);
      sync_posted.pop_front();
      sync_other_s = 0.0;
      ++r.syncs;
      if (!emcy_posted.empty() && tx.start_s >= emcy_posted.front()) emcy_higher_s += tx.end_s - tx.start_s;
    } else if (canopen::functionCode(id) == canopen::kEmcyBase) {
      r.max_emcy_delay_s = std::max(r.max_emcy_delay_s, tx.start_s - emcy_posted.front() - emcy_higher_s);
      if (!sync_posted.empty() && tx.end_s > sync_posted.front()) sync_other_s += tx.end_s - std::max(tx.start_s, sync_posted.front());
      emcy_posted.pop_front();
      emcy_higher_s = 0.0;
      ++r.emcys;
    } else {
      ++r.sdo_frames;
    }
    refill(tx.end_s);  // transmit complete: the driver feeds the controller
  }
  for (double posted : sync_posted) r.max_sync_delay_s = std::max(r.max_sync_delay_s, t - posted);  // still waiting
  return r;
}

TEST(Priorities, SaturatingSdoNeverDelaysSyncOrEmcyByMoreThanOneFrame) {
  const Result r = simulate(true);
  const double frame_s = worstCaseFrameBits(8) / kBitrate;
  std::printf("priority queue: %d SDO frames, %d SYNC (max delay %.1f us), %d EMCY (max delay %.1f us); one frame <= %.0f us\n", r.sdo_frames, r.syncs,
              1e6 * r.max_sync_delay_s, r.emcys, 1e6 * r.max_emcy_delay_s, 1e6 * frame_s);
  EXPECT_GE(r.syncs, 19);
  EXPECT_GE(r.emcys, 13);
  EXPECT_GT(r.sdo_frames, 600) << "the SDO transfer saturates the bus";
  EXPECT_LE(r.max_sync_delay_s, frame_s + 1e-12);
  EXPECT_LE(r.max_emcy_delay_s, frame_s + 1e-12);
}

TEST(Priorities, APlainFifoLetsSdoDelayTheSync) {
  const Result r = simulate(false);
  const double frame_s = worstCaseFrameBits(8) / kBitrate;
  std::printf("plain FIFO: SYNC max delay %.1f us (%.0f frames), EMCY max delay %.1f us\n", 1e6 * r.max_sync_delay_s, r.max_sync_delay_s / frame_s,
              1e6 * r.max_emcy_delay_s);
  EXPECT_GT(r.max_sync_delay_s, 5 * frame_s);
  EXPECT_LE(r.max_emcy_delay_s, frame_s + 1e-12) << "EMCY wins arbitration on the wire regardless";
}

TEST(Priorities, ClassesOfTheSendQueue) {
  EXPECT_EQ(classify(makeFrame(canopen::kNmtId, {1, 0})), Priority::Alarm);
  EXPECT_EQ(classify(makeFrame(canopen::kEmcyBase + 3, {0, 0})), Priority::Alarm);
  EXPECT_EQ(classify(makeFrame(canopen::kSyncId, nullptr, 0)), Priority::Cyclic);
  EXPECT_EQ(classify(makeFrame(canopen::kRpdo1Base + 3, {0})), Priority::Cyclic);
  EXPECT_EQ(classify(sdo::uploadRequest(3, 0x6041, 0)), Priority::Bulk);
  SendQueue q(4);
  q.push(sdo::uploadRequest(3, 0x6041, 0));
  q.push(makeFrame(canopen::kRpdo1Base + 1, {1}));
  q.push(makeFrame(canopen::kSyncId, nullptr, 0));
  q.push(makeFrame(canopen::kNmtId, {1, 0}));
  CanFrame f;
  Priority p;
  ASSERT_TRUE(q.pop(f, p, true));
  EXPECT_EQ(frameId(f), canopen::kNmtId);
  ASSERT_TRUE(q.pop(f, p, true));
  EXPECT_EQ(frameId(f), canopen::kRpdo1Base + 1) << "the RPDOs of a cycle stay ahead of its SYNC";
  ASSERT_TRUE(q.pop(f, p, true));
  EXPECT_EQ(frameId(f), canopen::kSyncId);
  EXPECT_FALSE(q.pop(f, p, false)) << "bulk waits for an idle controller";
  ASSERT_TRUE(q.pop(f, p, true));
  EXPECT_EQ(p, Priority::Bulk);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.push(makeFrame(canopen::kSyncId, nullptr, 0)));
  EXPECT_FALSE(q.push(makeFrame(canopen::kSyncId, nullptr, 0)));
  EXPECT_EQ(q.overflows(), 1u);
}

}  // namespace
}  // namespace walk::can
