// The Python module humanoid_walk (docs/CLIENT.md, "Python"): walk::client::Client with the same
// operations, the state as numpy arrays, refusals as humanoid_walk.RequestRejected carrying the
// server's reason, timeouts as humanoid_walk.Timeout (a TimeoutError).
//   import humanoid_walk as hw
//   robot = hw.Client(robot="walker")
//   robot.route([(0.3, 0.0, 0.0), (0.3, 0.2, 1.57)])
//   print(robot.wait_for_walk(60.0).end, robot.state().p_WPelvis)
// Blocking calls release the GIL; callbacks run in the calling thread (inside poll, spin_for,
// wait_for_walk and state) and an exception raised in one propagates out of that call.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "walk/client/walk_client.hpp"

namespace py = pybind11;
namespace wc = walk::client;

namespace {

std::vector<wc::Waypoint> waypoints(const std::vector<std::tuple<double, double, double>>& points) {
  std::vector<wc::Waypoint> out;
  for (const auto& [x, y, yaw] : points) out.push_back({x, y, yaw});
  return out;
}

// A numpy array (copy) of a joint vector.
Eigen::VectorXd vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

PYBIND11_MODULE(humanoid_walk, m) {
  m.doc() = "Client of walk-server (humanoid walking over DDS): scenarios, routes, footsteps, terrain edits, walk status";

  // Exceptions: Error (RuntimeError) > RequestRejected (.request, .reason); Timeout (TimeoutError).
  static py::handle error = py::exception<wc::Error>(m, "Error", PyExc_RuntimeError).release();
  static py::handle rejected = py::exception<wc::RequestRejected>(m, "RequestRejected", error.ptr()).release();
  static py::handle timeout = py::exception<wc::Timeout>(m, "Timeout", PyExc_TimeoutError).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const wc::RequestRejected& e) {
      py::object instance = py::reinterpret_borrow<py::object>(rejected)(e.what());
      instance.attr("request") = e.request();
      instance.attr("reason") = e.reason();
      PyErr_SetObject(rejected.ptr(), instance.ptr());
    } catch (const wc::Timeout& e) {
      PyErr_SetString(timeout.ptr(), e.what());
    } catch (const wc::Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  py::enum_<wc::Side> side(m, "Side");
  side.value("left", wc::Side::left).value("right", wc::Side::right);
  py::enum_<wc::Mode> mode(m, "Mode");
  mode.value("standing", wc::Mode::standing).value("walking", wc::Mode::walking).value("paused", wc::Mode::paused)
      .value("fallen", wc::Mode::fallen);
  py::enum_<wc::AlarmKind> alarm_kind(m, "AlarmKind");
  alarm_kind.value("fall", wc::AlarmKind::fall).value("joint_limit", wc::AlarmKind::joint_limit)
      .value("motor_fault", wc::AlarmKind::motor_fault).value("unknown", wc::AlarmKind::unknown);
  py::enum_<wc::WalkStatus> walk_status(m, "WalkStatus");
  walk_status.value("started", wc::WalkStatus::started).value("completed", wc::WalkStatus::completed)
      .value("paused", wc::WalkStatus::paused).value("resumed", wc::WalkStatus::resumed)
      .value("aborted", wc::WalkStatus::aborted).value("fell", wc::WalkStatus::fell)
      .value("replanned", wc::WalkStatus::replanned).value("failed", wc::WalkStatus::failed)
      .value("unknown", wc::WalkStatus::unknown);
  py::enum_<wc::PlanKind> plan_kind(m, "PlanKind");
  plan_kind.value("footsteps", wc::PlanKind::footsteps).value("route", wc::PlanKind::route)
      .value("stop", wc::PlanKind::stop).value("none", wc::PlanKind::none).value("unknown", wc::PlanKind::unknown);
  py::enum_<wc::WalkEnd> walk_end(m, "WalkEnd");
  walk_end.value("completed", wc::WalkEnd::completed).value("aborted", wc::WalkEnd::aborted)
      .value("fell", wc::WalkEnd::fell).value("failed", wc::WalkEnd::failed).value("timed_out", wc::WalkEnd::timed_out);

  // State: every vector and rotation is a numpy array (a copy per access of the attribute).
  py::class_<wc::State>(m, "State")
      .def_readonly("t_s", &wc::State::t_s)
      .def_readonly("cycle", &wc::State::cycle)
      .def_readonly("mode", &wc::State::mode)
      .def_readonly("single_support", &wc::State::single_support)
      .def_readonly("stance_side", &wc::State::stance_side)
      .def_readonly("step_index", &wc::State::step_index)
      .def_readonly("steps_total", &wc::State::steps_total)
      .def_property_readonly("p_WPelvis", [](const wc::State& s) -> Eigen::Vector3d { return s.p_WPelvis; })
      .def_property_readonly("R_WPelvis", [](const wc::State& s) -> Eigen::Matrix3d { return s.R_WPelvis; })
      .def_property_readonly("p_WSole", [](const wc::State& s) {  // (2, 3): left, right
        Eigen::Matrix<double, 2, 3, Eigen::RowMajor> p;
        p.row(0) = s.p_WSole[0].transpose();
        p.row(1) = s.p_WSole[1].transpose();
        return p;
      })
      .def_property_readonly("R_WSole", [](const wc::State& s) { return std::vector<Eigen::Matrix3d>{s.R_WSole[0], s.R_WSole[1]}; })
      .def_property_readonly("q", [](const wc::State& s) { return vector(s.q); })
      .def_property_readonly("q_dot", [](const wc::State& s) { return vector(s.q_dot); })
      .def_property_readonly("tau", [](const wc::State& s) { return vector(s.tau); })
      .def_property_readonly("q_command", [](const wc::State& s) { return vector(s.q_command); })
      .def_property_readonly("q_dot_command", [](const wc::State& s) { return vector(s.q_dot_command); })
      .def_property_readonly("p_WCogPlanned", [](const wc::State& s) -> Eigen::Vector3d { return s.p_WCogPlanned; })
      .def_property_readonly("p_WCogActual", [](const wc::State& s) -> Eigen::Vector3d { return s.p_WCogActual; })
      .def_property_readonly("p_WZmpRef", [](const wc::State& s) -> Eigen::Vector3d { return s.p_WZmpRef; })
      .def_property_readonly("p_WZmpModel", [](const wc::State& s) -> Eigen::Vector3d { return s.p_WZmpModel; })
      .def_property_readonly("p_WZmpMeasured", [](const wc::State& s) -> Eigen::Vector3d { return s.p_WZmpMeasured; })
      .def_readonly("zmp_measured_valid", &wc::State::zmp_measured_valid)
      .def("__repr__", [](const wc::State& s) {
        return "<State t " + std::to_string(s.t_s) + " s, " + wc::name(s.mode) + ", step " + std::to_string(s.step_index) +
               "/" + std::to_string(s.steps_total) + ">";
      });

  py::class_<wc::Alarm>(m, "Alarm")
      .def_readonly("t_s", &wc::Alarm::t_s)
      .def_readonly("kind", &wc::Alarm::kind)
      .def_readonly("source", &wc::Alarm::source)
      .def_readonly("message", &wc::Alarm::message)
      .def("__repr__", [](const wc::Alarm& a) { return std::string("<Alarm ") + wc::name(a.kind) + " " + a.source + ": " + a.message + ">"; });

  py::class_<wc::WalkEvent>(m, "WalkEvent")
      .def_readonly("t_s", &wc::WalkEvent::t_s)
      .def_readonly("plan_id", &wc::WalkEvent::plan_id)
      .def_readonly("status", &wc::WalkEvent::status)
      .def_readonly("steps_completed", &wc::WalkEvent::steps_completed)
      .def_readonly("steps_total", &wc::WalkEvent::steps_total)
      .def_readonly("replan_latency_s", &wc::WalkEvent::replan_latency_s)
      .def_readonly("detail", &wc::WalkEvent::detail)
      .def_readonly("zmp_error_mean_m", &wc::WalkEvent::zmp_error_mean_m)
      .def_readonly("zmp_error_max_m", &wc::WalkEvent::zmp_error_max_m)
      .def("__repr__", [](const wc::WalkEvent& e) {
        return "<WalkEvent plan " + std::to_string(e.plan_id) + " " + wc::name(e.status) + " " +
               std::to_string(e.steps_completed) + "/" + std::to_string(e.steps_total) + ">";
      });

  py::class_<wc::StepEvent>(m, "StepEvent")
      .def_readonly("t_s", &wc::StepEvent::t_s)
      .def_readonly("plan_id", &wc::StepEvent::plan_id)
      .def_readonly("step_index", &wc::StepEvent::step_index)
      .def_readonly("completed", &wc::StepEvent::completed)
      .def_readonly("side", &wc::StepEvent::side)
      .def_property_readonly("p_WSoleDesired", [](const wc::StepEvent& e) -> Eigen::Vector3d { return e.p_WSoleDesired; })
      .def_property_readonly("p_WSoleActual", [](const wc::StepEvent& e) -> Eigen::Vector3d { return e.p_WSoleActual; });

  py::class_<wc::WalkResult>(m, "WalkResult")
      .def_readonly("end", &wc::WalkResult::end)
      .def_readonly("event", &wc::WalkResult::event)
      .def_property_readonly("completed", &wc::WalkResult::completed)
      .def("__bool__", &wc::WalkResult::completed)
      .def("__repr__", [](const wc::WalkResult& r) {
        return std::string("<WalkResult ") + wc::name(r.end) + ", " + std::to_string(r.event.steps_completed) + "/" +
               std::to_string(r.event.steps_total) + " steps" + (r.event.detail.empty() ? "" : ": " + r.event.detail) + ">";
      });

  py::class_<wc::ScenarioInfo>(m, "ScenarioInfo")
      .def_readonly("name", &wc::ScenarioInfo::name)
      .def_readonly("model", &wc::ScenarioInfo::model)
      .def_readonly("yaml", &wc::ScenarioInfo::yaml)
      .def_readonly("revision", &wc::ScenarioInfo::revision);

  py::class_<wc::PlannedStep>(m, "PlannedStep")
      .def_readonly("side", &wc::PlannedStep::side)
      .def_property_readonly("p_WSole", [](const wc::PlannedStep& f) -> Eigen::Vector3d { return f.p_WSole; })
      .def_property_readonly("R_WSole", [](const wc::PlannedStep& f) -> Eigen::Matrix3d { return f.R_WSole; })
      .def_readonly("lift_off_s", &wc::PlannedStep::lift_off_s)
      .def_readonly("touch_down_s", &wc::PlannedStep::touch_down_s)
      .def_readonly("transfer_end_s", &wc::PlannedStep::transfer_end_s);
  py::class_<wc::Plan>(m, "Plan")
      .def_readonly("t_s", &wc::Plan::t_s)
      .def_readonly("plan_id", &wc::Plan::plan_id)
      .def_readonly("revision", &wc::Plan::revision)
      .def_readonly("kind", &wc::Plan::kind)
      .def_readonly("replanned", &wc::Plan::replanned)
      .def_readonly("start_s", &wc::Plan::start_s)
      .def_readonly("end_s", &wc::Plan::end_s)
      .def_readonly("steps", &wc::Plan::steps)
      .def("__repr__", [](const wc::Plan& p) {
        return "<Plan " + std::to_string(p.plan_id) + " " + wc::name(p.kind) + ": " + std::to_string(p.steps.size()) + " steps>";
      });

  py::class_<wc::Footstep>(m, "Footstep")
      .def(py::init([](wc::Side s, const Eigen::Vector3d& p, double yaw, double swing_height, double swing_time,
                       double transfer_time, std::optional<double> cog_height) {
             return wc::Footstep{s, p, yaw, swing_height, swing_time, transfer_time, cog_height};
           }),
           py::arg("side"), py::arg("p_WSole"), py::arg("yaw_rad") = 0.0, py::arg("swing_height_m") = 0.0,
           py::arg("swing_time_s") = 0.0, py::arg("transfer_time_s") = 0.0, py::arg("cog_height_m") = py::none())
      .def_readwrite("side", &wc::Footstep::side)
      .def_readwrite("p_WSole", &wc::Footstep::p_WSole)
      .def_readwrite("yaw_rad", &wc::Footstep::yaw_rad)
      .def_readwrite("swing_height_m", &wc::Footstep::swing_height_m)
      .def_readwrite("swing_time_s", &wc::Footstep::swing_time_s)
      .def_readwrite("transfer_time_s", &wc::Footstep::transfer_time_s)
      .def_readwrite("cog_height_m", &wc::Footstep::cog_height_m);

  using release = py::call_guard<py::gil_scoped_release>;
  py::class_<wc::Client>(m, "Client", "A client of one walk-server (robot namespace); connecting waits for the server.")
      .def(py::init([](const std::string& robot, std::uint32_t domain_id, const std::string& dds_config,
                       const std::string& client_id, double connect_timeout_s, double reply_timeout_s,
                       const std::string& security_dir) {
             wc::Options o;
             o.security_dir = security_dir;
             o.robot = robot;
             o.domain_id = domain_id;
             o.dds_config = dds_config;
             o.client_id = client_id;
             o.connect_timeout_s = connect_timeout_s;
             o.reply_timeout_s = reply_timeout_s;
             py::gil_scoped_release no_gil;
             return std::make_unique<wc::Client>(o);
           }),
           py::kw_only(), py::arg("robot") = "walker", py::arg("domain_id") = 0, py::arg("dds_config") = "",
           py::arg("client_id") = "", py::arg("connect_timeout_s") = 10.0, py::arg("reply_timeout_s") = 30.0,
           py::arg("security_dir") = "")
      .def_property_readonly("control_holder", &wc::Client::controlHolder)
      .def_property_readonly("robot", [](const wc::Client& c) { return c.options().robot; })
      .def("load_scenario", &wc::Client::loadScenario, py::arg("name"), release())
      .def("load_scenario_yaml", &wc::Client::loadScenarioYaml, py::arg("yaml"), release())
      .def("reset_scenario", &wc::Client::resetScenario, release())
      .def("scenario", &wc::Client::scenario, py::arg("timeout_s") = 2.0, release())
      .def("plan", &wc::Client::plan, py::arg("timeout_s") = 2.0, release())
      .def("run", &wc::Client::run, release())
      .def(
          "route",
          [](wc::Client& c, const std::vector<std::tuple<double, double, double>>& points, bool queue, double step_length_m) {
            const auto w = waypoints(points);
            py::gil_scoped_release no_gil;
            c.route(w, wc::RouteOptions{queue, step_length_m});
          },
          py::arg("waypoints"), py::kw_only(), py::arg("queue") = false, py::arg("step_length_m") = 0.0,
          "Walk through waypoints (x_m, y_m, yaw_rad); the server plans the footsteps.")
      .def(
          "footsteps",
          [](wc::Client& c, const std::vector<wc::Footstep>& steps, bool queue, double default_swing_time_s,
             double default_transfer_time_s, double final_transfer_time_s) {
            py::gil_scoped_release no_gil;
            c.footsteps(steps, wc::FootstepOptions{queue, default_swing_time_s, default_transfer_time_s, final_transfer_time_s});
          },
          py::arg("steps"), py::kw_only(), py::arg("queue") = false, py::arg("default_swing_time_s") = 0.0,
          py::arg("default_transfer_time_s") = 0.0, py::arg("final_transfer_time_s") = 0.0)
      .def(
          "add_box",
          [](wc::Client& c, const std::string& id, const Eigen::Vector3d& center_m, const Eigen::Vector3d& size_m,
             double yaw_rad, bool overhead) {
            py::gil_scoped_release no_gil;
            c.addBox(wc::Box{id, center_m, size_m, yaw_rad, overhead});
          },
          py::arg("id"), py::arg("center_m"), py::arg("size_m"), py::kw_only(), py::arg("yaw_rad") = 0.0,
          py::arg("overhead") = false)
      .def("move_object", &wc::Client::moveObject, py::arg("id"), py::arg("delta_m"), py::arg("delta_yaw_rad") = 0.0, release())
      .def("remove_object", &wc::Client::removeObject, py::arg("id"), release())
      .def("pause", &wc::Client::pause, release())
      .def("resume", &wc::Client::resume, release())
      .def("abort", &wc::Client::abort, release())
      .def("take_control", &wc::Client::takeControl, release())
      .def("release_control", &wc::Client::releaseControl, release())
      .def("wait_for_walk", &wc::Client::waitForWalk, py::arg("timeout_s"), release(),
           "Wait until the walk requested last ends; WalkResult.end is WalkEnd.timed_out after timeout_s.")
      .def("state", &wc::Client::state, py::arg("timeout_s") = 2.0, release())
      .def("on_state", &wc::Client::onState, py::arg("callback").none(true))
      .def("on_alarm", &wc::Client::onAlarm, py::arg("callback").none(true))
      .def("on_walk_event", &wc::Client::onWalkEvent, py::arg("callback").none(true))
      .def("on_step_event", &wc::Client::onStepEvent, py::arg("callback").none(true))
      .def("poll", &wc::Client::poll, release())
      .def("spin_for", &wc::Client::spinFor, py::arg("seconds"), release())
      .def_property_readonly("alarms", &wc::Client::alarms);
}
