"""The Python client against a lockstep walk-server: a route walked to its goal, the state as
numpy arrays, callbacks, footsteps, terrain edits, pause / resume / abort, refusals carrying the
server's reason, timeouts."""
import math

import numpy as np
import pytest

import humanoid_walk as hw


def feet_middle(state):
    return 0.5 * (state.p_WSole[0] + state.p_WSole[1])


def spin_until(robot, condition, timeout_s):
    """poll() until condition() holds (the callbacks run meanwhile); False after timeout_s."""
    for _ in range(int(timeout_s / 0.01)):
        if condition():
            return True
        robot.spin_for(0.01)
    return condition()


def test_state_is_numpy(robot):
    s = robot.state()
    assert isinstance(s.q, np.ndarray) and s.q.ndim == 1 and s.q.size > 10
    assert s.q.shape == s.q_dot.shape == s.tau.shape == s.q_command.shape == s.q_dot_command.shape
    assert np.abs(s.q_command - s.q).max() < 0.05  # standing: the joints at their command
    assert s.p_WPelvis.shape == (3,) and s.R_WPelvis.shape == (3, 3)
    np.testing.assert_allclose(s.R_WPelvis @ s.R_WPelvis.T, np.eye(3), atol=1e-6)
    assert s.p_WSole.shape == (2, 3)
    assert s.p_WPelvis[2] > s.p_WSole[:, 2].max() + 0.1  # standing: the pelvis above the soles
    assert s.mode == hw.Mode.standing


def test_walks_a_route(robot):
    robot.reset_scenario()
    start = robot.state()
    walk_events, landed, states = [], [], []
    robot.on_walk_event(walk_events.append)
    robot.on_step_event(lambda e: landed.append(e.step_index) if e.completed else None)
    robot.on_state(lambda s: states.append(s.t_s))
    goal = (start.p_WPelvis[0] + 0.4, start.p_WPelvis[1], 0.0)
    robot.route([goal])
    result = robot.wait_for_walk(timeout_s=300.0)
    robot.on_walk_event(None)
    robot.on_step_event(None)
    robot.on_state(None)
    assert result.completed, result
    assert result.end == hw.WalkEnd.completed and result.end.name == "completed"
    assert result.event.steps_completed == result.event.steps_total > 0
    assert [e.status for e in walk_events][:1] == [hw.WalkStatus.started]
    assert walk_events[-1].status == hw.WalkStatus.completed
    assert len(landed) == result.event.steps_total
    assert len(states) > 10 and states == sorted(states)
    end = robot.state()
    assert math.hypot(*(feet_middle(end)[:2] - goal[:2])) < 0.05
    assert end.mode == hw.Mode.standing
    assert 0.0 < result.event.zmp_error_mean_m <= result.event.zmp_error_max_m  # the walk's ZMP statistics arrive


def test_plan_of_a_route(robot):
    robot.reset_scenario()
    start = robot.state()
    desired = {}
    robot.on_step_event(lambda e: desired.__setitem__((e.plan_id, e.step_index), e.p_WSoleDesired) if e.completed else None)
    robot.route([(start.p_WPelvis[0] + 0.3, start.p_WPelvis[1] + 0.05, 0.0)])
    result = robot.wait_for_walk(timeout_s=300.0)
    robot.on_step_event(None)
    assert result.completed, result
    plan = robot.plan()
    assert plan.plan_id == result.event.plan_id and plan.kind == hw.PlanKind.route and not plan.replanned
    assert len(plan.steps) == result.event.steps_total > 0
    for i, step in enumerate(plan.steps):
        np.testing.assert_allclose(desired[(plan.plan_id, i)], step.p_WSole, atol=1e-9)  # landed where planned
        assert step.lift_off_s < step.touch_down_s < step.transfer_end_s
    assert plan.start_s <= plan.steps[0].lift_off_s and plan.steps[-1].transfer_end_s <= plan.end_s


def test_footsteps(robot):
    robot.reset_scenario()
    s = robot.state()
    left, right = s.p_WSole[0].copy(), s.p_WSole[1].copy()
    left[2] = right[2] = 0.0
    steps = [hw.Footstep(hw.Side.left, left + [0.08, 0.0, 0.0]), hw.Footstep(hw.Side.right, right + [0.16, 0.0, 0.0]),
             hw.Footstep(hw.Side.left, left + [0.16, 0.0, 0.0])]
    robot.footsteps(steps)
    result = robot.wait_for_walk(timeout_s=300.0)
    assert result.completed, result
    assert result.event.steps_total == 3
    end = robot.state()
    np.testing.assert_allclose(end.p_WSole[0][:2], (left + [0.16, 0, 0])[:2], atol=0.03)
    np.testing.assert_allclose(end.p_WSole[1][:2], (right + [0.16, 0, 0])[:2], atol=0.03)


def test_refusal_carries_the_servers_reason(robot):
    with pytest.raises(hw.RequestRejected) as e:
        robot.load_scenario("no_such_scenario")
    assert "no_such_scenario" in e.value.reason
    assert e.value.request == "scenario"
    assert isinstance(e.value, RuntimeError) and isinstance(e.value, hw.Error)
    with pytest.raises(hw.RequestRejected, match="nan"):
        robot.route([(float("nan"), 0.0, 0.0)])
    assert robot.state().mode == hw.Mode.standing  # the server keeps running


def test_terrain_edits(robot):
    robot.reset_scenario()
    robot.add_box("py_block", (2.0, 1.0, 0.01), (0.1, 0.1, 0.02))
    with pytest.raises(hw.RequestRejected) as e:
        robot.add_box("py_block", (2.0, 1.0, 0.01), (0.1, 0.1, 0.02))
    assert "py_block" in e.value.reason
    robot.move_object("py_block", (0.1, 0.0, 0.0))
    robot.remove_object("py_block")
    with pytest.raises(hw.RequestRejected) as e:
        robot.remove_object("py_block")
    assert "py_block" in e.value.reason


def test_pause_resume_abort(robot):
    robot.reset_scenario()
    start = robot.state()
    events, landed = [], []
    robot.on_walk_event(events.append)
    robot.on_step_event(lambda e: landed.append(e.step_index) if e.completed else None)
    robot.route([(start.p_WPelvis[0] + 1.5, start.p_WPelvis[1], 0.0)])
    robot.pause()
    assert spin_until(robot, lambda: any(e.status == hw.WalkStatus.paused for e in events), 120.0), events
    assert robot.state().mode == hw.Mode.paused
    robot.spin_for(0.2)  # step events sent before the pause may still be on their way (another topic)
    landed_while_paused = len(landed)
    robot.spin_for(0.3)
    assert len(landed) == landed_while_paused
    robot.resume()
    assert spin_until(robot, lambda: len(landed) >= landed_while_paused + 2, 120.0), landed
    robot.abort()
    result = robot.wait_for_walk(timeout_s=120.0)
    robot.on_walk_event(None)
    robot.on_step_event(None)
    assert result.end == hw.WalkEnd.aborted, result
    planned = [e.steps_total for e in events if e.status == hw.WalkStatus.started][0]
    assert 0 < len(landed) < planned, (landed, planned)
    assert robot.state().mode == hw.Mode.standing


def test_wait_for_walk_times_out(robot):
    robot.reset_scenario()
    start = robot.state()
    robot.route([(start.p_WPelvis[0] + 1.0, start.p_WPelvis[1], 0.0)])
    result = robot.wait_for_walk(timeout_s=0.0)
    assert result.end == hw.WalkEnd.timed_out and not result
    assert robot.wait_for_walk(timeout_s=300.0).completed


def test_alarms_and_scenario(robot):
    info = robot.scenario()
    assert info.model == "small" and info.revision >= 1
    assert isinstance(robot.alarms, list)


def test_no_server_is_a_timeout(server):
    with pytest.raises(hw.Timeout) as e:
        hw.Client(robot="nobody_listens", domain_id=server.domain_id, connect_timeout_s=0.5)
    assert isinstance(e.value, TimeoutError)
    assert "nobody_listens" in str(e.value)
