// Session: what the robot's safe stop (hw::RobotInterface; the `can` backend's motor nodes,
// motor_backend.hpp) does to the walk (session.hpp).
//   raised while walking: an alarm (kind motor fault, source the joint, the master's text: bus,
//             node, joint, cause; the faulted joint is reported limp - a lost node's motor is
//             unpowered, a drive in Fault has its H-bridge off, a silent node cannot be relied on);
//             the walk's status is failed and the controller is told to stop (abort: the step in
//             progress finishes - the swing foot lands - the COG settles in double support, the
//             queue is cleared). The healthy joints keep following the controller meanwhile, so
//             the balance corrections and feed-forward torques stay on.
//   held:     step() ends the following once the stop has finished (the controller holds its
//             final standing posture), at once when the robot was not walking (standing, paused)
//             or fell or the stop was refused: every joint holds the last command (its targets
//             and feed-forward torques: the posture the servos were holding; fallen: the measured
//             position); an alarm "held: ...".
//   either:   queued and paused steps are dropped; new plans are refused until the release.
//   released: only once held; an alarm message "recovered: ..." and the robot stands in the held
//             posture (the command is set to it, so nothing jumps); a new walk plans from there.
#include <cstdio>

#include "walk/server/session.hpp"

#include "session_internal.hpp"

namespace walk::server {

void Session::onSafeStop(SafeStopEvent change) {
  const hw::RobotInterface& robot = rig_->robot();
  hw::JointCommand& command = rig_->command;
  const std::uint64_t plan_id = walk_ ? walk_->id : 0;
  Event e;
  e.type = Event::Type::alarm;
  e.t_s = time();
  e.alarm_kind = alarm_kind::kMotorFault;
  e.source.set(robot.alarmJoint());
  char msg[480];
  const bool fallen = mode() == robot_mode::kFallen;
  const std::string joint = robot.alarmJoint();
  if (change == SafeStopEvent::raised) {
    if (walking() && !fallen) {
      std::snprintf(msg, sizeof msg,
                    "safe stop: %s; %s is limp (unpowered or unheard); the healthy joints follow the controller, which stops: "
                    "the step in progress finishes into double support, then every joint holds",
                    robot.alarmText().c_str(), joint.c_str());
      e.text.set(msg);
      emit(e);
      // The session's own stop path (abort: back to double support, queue cleared); submit()
      // lets a stop through a following safe stop. Refused, the session holds at once (step()).
      const HandlerResult h = abort(monotonicSeconds());
      if (h.reason)
        std::snprintf(msg, sizeof msg, "safe stop (motor fault of %s): the stop into double support was refused: %s", joint.c_str(), h.reason->c_str());
      else
        std::snprintf(msg, sizeof msg, "safe stop (motor fault of %s): the walk is aborted, stopping into double support", joint.c_str());
      emitWalking(walking_status::kFailed, plan_id, 0.0, msg);
      return;
    }
    std::snprintf(msg, sizeof msg, "safe stop: %s; every joint holds its posture, %s is limp", robot.alarmText().c_str(), joint.c_str());
    e.text.set(msg);
    emit(e);
    if (pending_) {
      replyTo(pending_->reply, std::string("motors in a safe stop"));
      pending_.reset();
    }
    paused_ = false;
    paused_steps_.clear();
    paused_route_.reset();
    return;
  }
  if (change == SafeStopEvent::held) {
    // step() has ended the following: the stop has finished, or there was none to follow.
    if (walking()) {
      // The stop was refused or the robot fell: the controller is not run again for this walk.
      controller_started_ = false;
      emitWalking(walking_status::kFailed, plan_id, 0.0, "safe stop: every joint holds where it is");
    }
    std::snprintf(msg, sizeof msg, "held: at t = %.3f s the robot stands %s; every joint holds %s, %s is limp", time(),
                  fallen ? "fallen" : "in double support", fallen ? "its position" : "the last command (the controller's standing posture)",
                  joint.c_str());
    e.text.set(msg);
    emit(e);
    return;
  }
  if (change != SafeStopEvent::recovered) return;
  // Recovered: stand where the drives held the robot.
  hw::JointState state(command.size());
  hw::SensorReadings sensors;
  rig_->robot().read(state, sensors);
  command.q_target = state.q;
  command.q_dot_target.setZero();
  controller_started_ = false;  // the finished stop's controller no longer writes the command
  e.source.set("");
  std::snprintf(msg, sizeof msg, "recovered: every CAN node is ready again at t = %.3f s; the safe stop is released, the robot stands in the held posture",
                time());
  e.text.set(msg);
  emit(e);
}

}  // namespace walk::server
