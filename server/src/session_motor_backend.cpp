// Session: what the `can` motor backend's safe stop does to the walk (session.hpp, motor_backend.hpp).
//   raised:   an alarm (kind motor fault, source the joint, the master's text: bus, node, joint,
//             cause); the walk in progress stops (status failed) - the drives already hold every
//             joint where it was when the alarm came, so the controller is not run again for it;
//             queued and paused steps are dropped; new plans are refused until the release.
//   released: an alarm message "recovered: ..." and the robot stands in the held posture (the
//             command is set to it, so nothing jumps); a new walk plans from there.
#include <cstdio>

#include "walk/server/session.hpp"

namespace walk::server {

void Session::onMotorBackendChange(CanMotorBackend::Change change, const CanMotorBackend& can, hw::JointCommand& command, std::uint64_t plan_id) {
  Event e;
  e.type = Event::Type::alarm;
  e.t_s = time();
  e.alarm_kind = alarm_kind::kMotorFault;
  e.source.set(can.alarmJoint());
  char msg[480];
  if (change == CanMotorBackend::Change::safe_stop) {
    std::snprintf(msg, sizeof msg, "safe stop: %s; every joint holds its position", can.alarmText().c_str());
    e.text.set(msg);
    emit(e);
    if (walking()) {
      controller_started_ = false;
      emitWalking(walking_status::kFailed, plan_id, 0.0, msg);
    }
    if (pending_) {
      replyTo(pending_->reply, std::string("motors in a safe stop"));
      pending_.reset();
    }
    paused_ = false;
    paused_steps_.clear();
    paused_route_.reset();
    return;
  }
  // Recovered: stand where the drives held the robot.
  hw::JointState state(command.size());
  can.read(state);
  command.q_target = state.q;
  command.q_dot_target.setZero();
  e.source.set("");
  std::snprintf(msg, sizeof msg, "recovered: every CAN node is ready again at t = %.3f s; the safe stop is released, the robot stands in the held posture",
                time());
  e.text.set(msg);
  emit(e);
}

}  // namespace walk::server
