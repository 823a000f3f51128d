// Session: one control cycle through the robot (hw::RobotInterface) and the state sample.
#include "walk/server/session.hpp"

#include "session_internal.hpp"

#include <algorithm>
#include <cstdio>

namespace walk::server {

// One control cycle: robot read (joints, sensors) -> controller update -> robot write (one
// period of physics, or of the CAN nodes driving it) -> the safe stop -> events.
void Session::step() {
  Rig& rig = *rig_;
  hw::RobotInterface& robot = rig.robot();
  robot.read(rig.state, rig.sensors);
  const bool fallen = rig.sim.fallen();
  if (controller_started_ && !fallen) {
    control::WalkingController& c = *controllers_[active_];
    const bool ran = c.running();
    c.update(rig.state, rig.sensors, rig.command);
    if (ran && walk_) reportWalk(c);
  } else if (fallen) {
    rig.command.q_dot_target.setZero();
  }
  robot.write(rig.command);
  if (robot.lastChange() == hw::SafeStopChange::raised) onSafeStop(SafeStopEvent::raised);
  if (robot.lastChange() == hw::SafeStopChange::recovered) onSafeStop(SafeStopEvent::recovered);
  // A following safe stop (session_safe_stop.cpp) holds once the stop into double support has
  // finished, at once when there is no stop under way.
  if (robot.safeStopFollowing() && !(walking() && !rig.sim.fallen() && (walk_->kind == PlanKind::stop || planning()))) {
    robot.holdSafeStop(rig.sim.fallen() ? hw::SafeStopHold::measured : hw::SafeStopHold::last_command);
    onSafeStop(SafeStopEvent::held);
  }
  ++cycle_;
  reportAlarms();
}

// The walk's progress after the controller's cycle: footstep started / completed, the walk
// failed, paused, aborted or completed.
void Session::reportWalk(const control::WalkingController& c) {
  Walk& w = *walk_;
  const control::CycleRecord& rec = c.lastRecord();
  if (rec.zmp_measured_valid && !c.failed()) zmp_error_.add(rec.p_WZmpRef, rec.p_WZmpMeasured);
  const int n = w.stepCount();
  if (!c.failed() && rec.step >= 0 && rec.step < n) {
    const bool start = rec.phase == gait::SupportPhase::ssp && rec.step > w.last_started;
    const bool done = rec.phase == gait::SupportPhase::dsp && rec.step == w.last_started && rec.step > w.last_completed;
    if (start || done) {
      if (start) w.last_started = rec.step;
      if (done) {
        w.last_completed = rec.step;
        ++steps_completed_total_;
      }
      Event e;
      e.type = Event::Type::footstep;
      e.t_s = time();
      e.plan_id = w.id;
      e.step_index = rec.step;
      e.status = start ? footstep_status::kStarted : footstep_status::kCompleted;
      const Side side = w.steps[static_cast<std::size_t>(rec.step)].side;
      e.side = static_cast<std::uint8_t>(index(side));
      e.desired = w.gait->footholds[static_cast<std::size_t>(rec.step + 1)][index(side)];
      e.actual = solePose(side);
      emit(e);
    }
  }
  if (c.failed() && !w.failure_reported) {
    w.failure_reported = true;
    char where[400];
    walkContextNow(0.0, where, sizeof where);
    char msg[512];
    std::snprintf(msg, sizeof msg, "controller stopped: %s%s%s", c.error().c_str(), where[0] ? " during " : "", where);
    emitWalking(walking_status::kFailed, w.id, 0.0, msg);
  } else if (w.kind == PlanKind::stop && !w.end_reported && rec.phase == gait::SupportPhase::dsp && rec.step >= n) {
    w.end_reported = true;
    if (w.abort) {
      emitWalking(walking_status::kAborted, w.id, 0.0, "aborted in double support; queue cleared");
    } else {
      paused_ = true;
      emitWalking(walking_status::kPaused, w.origin_id != 0 ? w.origin_id : w.id, 0.0, "paused in double support");
    }
  } else if (c.finished() && w.kind != PlanKind::stop && !w.end_reported) {
    w.end_reported = true;
    if (c.ikFailures() > 0) {
      // Cycles whose IK missed a task (the best posture was held), reported with the walk.
      char msg[300];
      std::snprintf(msg, sizeof msg, "plan completed; the IK missed a task by > 10 mm in %d cycles, first: %s",
                    c.ikFailures(), c.ikFailureText());
      emitWalking(walking_status::kCompleted, w.id, 0.0, msg);
    } else {
      emitWalking(walking_status::kCompleted, w.id, 0.0, "plan completed");
    }
  }
}

// The running walk's step lookback_s before the controller's current sample, in the user's terms
// (scenario::StepContexts::describe: no allocation); "" when no walk is running.
void Session::walkContextNow(double lookback_s, char* out, std::size_t size) const {
  if (size == 0) return;
  out[0] = '\0';
  if (!controller_started_ || !walk_ || !walk_->contexts || !walk_->gait) return;
  const double t_s = controllers_[active_]->lastRecord().t_s - lookback_s;
  walk_->contexts->describe(*walk_->gait, std::max(0.0, t_s), out, size);
}

// Alarms (section 6.3's highest class): a fall, a joint at its limit, a motor fault.
void Session::reportAlarms() {
  Rig& rig = *rig_;
  if (rig.sim.fallen() && !rig.fall_reported) {
    rig.fall_reported = true;
    const auto& f = *rig.sim.fallDetector().report();
    Event e;
    e.type = Event::Type::alarm;
    e.t_s = time();
    e.alarm_kind = alarm_kind::kFall;
    e.source.set(f.link);
    // Where in the walk, in the user's terms, and what to change: the step of 0.3 s before the
    // fall was detected (as ScenarioRun), from the contexts made with the gait.
    char where[400];
    walkContextNow(0.3, where, sizeof where);
    char msg[512];
    std::snprintf(msg, sizeof msg, "fall: %s (%s%s%s), pelvis %.3f m above the support%s%s", sim::reasonName(f.reason),
                  f.link.c_str(), f.terrain_id.empty() ? "" : " touched ", f.terrain_id.c_str(), f.pelvis_height_m,
                  where[0] ? " during " : "", where);
    e.text.set(msg);
    emit(e);
    emitWalking(walking_status::kFell, walk_ ? walk_->id : 0, 0.0, msg);
    paused_ = false;
  }
  for (int j = 0; j < rig.state.size(); ++j) {
    const std::uint32_t f = rig.state.fault[j];
    const std::uint32_t rising = f & ~rig.prev_fault[j];
    rig.prev_fault[j] = f;
    if (!rising || time() - rig.last_alarm_t[j] < 1.0) continue;
    const bool limit = rising & hw::kFaultAtPositionLimit;
    const bool fault = rising & (hw::kFaultCommunication | hw::kFaultOverTemperature | hw::kFaultEncoder);
    if (!limit && !fault) continue;
    rig.last_alarm_t[j] = time();
    Event e;
    e.type = Event::Type::alarm;
    e.t_s = time();
    e.alarm_kind = limit ? alarm_kind::kJointLimit : alarm_kind::kMotorFault;
    e.source.set(model_.bodies[Model::bodyOfQ(j)].joint_name);
    char msg[160];
    std::snprintf(msg, sizeof msg, "%s: q = %.4f rad, fault bits 0x%x", limit ? "joint at its position limit" : "motor fault",
                  rig.state.q[j], f);
    e.text.set(msg);
    emit(e);
  }
}

void Session::fillState(StateSample& out) const {
  const Rig& rig = *rig_;
  out.t_s = time();
  out.cycle = cycle_;
  out.mode = mode();
  out.X_WPelvis = rig.sim.world().pelvisPose();
  out.X_WSole[0] = solePose(Side::Left);
  out.X_WSole[1] = solePose(Side::Right);
  out.q = rig.state.q;
  out.q_dot = rig.state.q_dot;
  out.tau = rig.state.tau;
  out.q_command = rig.command.q_target;  // sized once for the robot: no allocation
  out.q_dot_command = rig.command.q_dot_target;
  out.p_WCogActual = rig.sim.world().cog_W();
  const auto& r = rig.sim.sensors().readings();  // the world now (after the cycle's physics)
  out.p_WZmpMeasured = r.zmp.p_W;
  out.zmp_measured_valid = r.zmp.valid;
  for (int s = 0; s < 2; ++s) {
    out.foot_wrench[s].head<3>() = r.ft_A[s].force;
    out.foot_wrench[s].tail<3>() = r.ft_A[s].torque;
  }
  if (walking()) {
    const control::CycleRecord& rec = controllers_[active_]->lastRecord();
    out.support_phase = rec.phase == gait::SupportPhase::ssp ? 1 : 0;
    out.stance_side = static_cast<std::uint8_t>(index(rec.stance));
    out.step_index = rec.step;
    out.steps_total = walk_->stepCount();
    out.p_WCogPlanned = rec.p_WCogPlanned;
    out.p_WZmpRef = rec.p_WZmpRef;
    out.p_WZmpModel = rec.p_WZmpModel;
  } else {
    // Standing: the reference is the midpoint of the soles at the measured COG height.
    out.support_phase = 0;
    out.step_index = -1;
    out.steps_total = 0;
    const Eigen::Vector3d mid = 0.5 * (out.X_WSole[0].p + out.X_WSole[1].p);
    out.p_WCogPlanned = Eigen::Vector3d(mid.x(), mid.y(), out.p_WCogActual.z());
    out.p_WZmpRef = mid;
    out.p_WZmpModel = mid;
  }
}

}  // namespace walk::server
