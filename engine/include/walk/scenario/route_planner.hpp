// Route planner: waypoints with headings -> a footstep plan over the current terrain (issue 5,
// used by the server of issue 6 for route requests and re-plans).
//
// The middle of the feet moves through motion primitives: per waypoint, when it is farther than
// Route::face_travel_min_m, a turn on the spot to face the direction of travel, a straight walk,
// and a turn to the waypoint's heading; a nearer waypoint is one holonomic move (sideways,
// backwards and turning at once). A primitive is cut into N equal increments, N the smallest
// that keeps every step within the step length (forward / back), side step and turn limits;
// the feet alternate, each landing at its nominal place (half the foot separation beside the
// middle) for the next increment, and a primitive ends with the trailing foot closing beside
// the other. The foot that opens a turn or a side step leads when the alternation allows.
//
// Each foothold: z and tilt from the terrain under the sole frame (the gait tilts the sole to
// the surface normal); the sole rectangle must lie on one support plane (foothold.hpp), so a
// foot never straddles a stair edge: on a translation the foothold is shifted along the
// direction of travel (nearest first, backward or forward, while it still makes progress) to
// the nearest place that fits. Every step is checked against the robot (gait_limits.hpp): step
// up/down, relative yaw, lateral separation (legs do not cross), feet not overlapping, 3D
// distance within a fraction of the reach, and, with the COG midway between the soles, both legs
// reaching their soles at the robot's minimum COG height with the knee bent (leg_reach.hpp).
// A primitive whose steps fail those checks at the nominal places is retried with twice the
// increments (up to 16x); what still fails is a RouteError naming the waypoint, the foot, the
// place and the reason.
//
// plan() writes into a caller's vector and allocates nothing once that vector has capacity.
#pragma once

#include <array>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::scenario {

struct RouteError : std::runtime_error {
  RouteError(int waypoint_index, const std::string& message);
  int waypoint = -1;  // -1: the route as a whole
  // Set when the footstep search declared the waypoint unreachable.
  std::string obstacle;        // id of the terrain object that blocked it ("" for the ground / a limit)
  double search_time_s = 0.0;  // time the search took (for reports; the search does not stop on it)
  int search_expansions = 0;   // node expansions it made
  bool search_budget_spent = false;  // stopped by RoutePlannerOptions::search_expansion_budget
  bool search_wall_guard = false;    // stopped by the wall-clock safety guard (search_wall_guard_s)
  bool search_cut_off = false;       // refused by the coarse reachability check before any expansion
  // Set when the route is outside the robot's capability envelope: the limit's name
  // (EnvelopeViolation::limit, e.g. "max_step_up_m").
  std::string envelope_limit;
};

// Default step limits as fractions of the robot's geometry (GaitLimits), used where the route's
// RouteLimits leaves a value unset.
struct RoutePlannerOptions {
  double step_length_fraction = 0.25;   // x leg length: small 0.051 m, adult 0.18 m
  double back_step_fraction = 0.12;     // x leg length
  double side_step_fraction = 0.12;     // x leg length
  double turn_step_rad = 0.3927;        // 22.5 degrees, capped by GaitLimits::max_relative_yaw_rad
  double foot_separation_fraction = 1.0;  // x hip width
  // Terrain-adjusted steps may be longer than the nominal step, up to this x the reach.
  double max_reach_fraction = 0.75;
  double shift_resolution_m = 0.005;    // foothold search along the direction of travel
  double max_shift_foot_lengths = 1.2;  // how far the search goes
  double min_progress_fraction = 0.2;   // a shifted step advances >= this x one increment
  double height_tolerance_m = 1e-3;     // sole plane vs support height
  // RouteLimits::edge_margin_m where the route leaves it unset: 5 mm, the margin of the hand-made
  // small_stairs plan (heel 5 mm after a riser); at 0 the route over those stairs put the heel on
  // the riser's edge at the first step down and the small robot fell (walk-sim).
  double edge_margin_m = 0.005;
  int max_steps = 4000;                 // a route needing more is rejected
  // Refuse a route with a step outside GaitLimits::envelope (envelope.hpp), naming the limit.
  bool check_envelope = true;
  // Stairs gait: a step onto a support lower than the stance foot by more than step_down_min_m
  // gets a double support longer by step_down_dsp_extension_s (its step time too), so that the
  // weight moves onto the lower foot while the trailing heel rises (the hand-made small_stairs
  // plan: DSP 0.15 -> 0.40 s at each leading step down). Only when RouteRequest::timing is given.
  double step_down_min_m = 0.01;
  // A step up by more than step_up_from_beside_fraction x the step-height limit lifts off no
  // farther than step_up_max_behind_foot_lengths x the foot length behind the stance foot (along
  // its heading): the feet first meet below the riser. Rising 0.19 m from 0.18 m behind the stance
  // foot, the adult's swing leg could not follow its target over the first 15 cm tread (IK stop).
  double step_up_from_beside_fraction = 0.6;
  double step_up_max_behind_foot_lengths = 0.5;
  // High risers (more than step_up_from_beside_fraction x the step-height limit, both ways):
  //  - a step down lands with this x the foot length more edge margin (the position-servoed swing
  //    foot lags its target, the stance foot lands short: with the 5 mm margin the adult's trailing
  //    heel caught the last tread's edge; the hand-made adult_stairs plan keeps its heels 2.4 cm
  //    from the treads' edges: 0.08 x 0.24 m + 5 mm);
  //  - the step-down double support grows by the larger of step_down_dsp_extension_s and
  //    step_down_pendulum_times x sqrt(leg length / g) (adult: 0.47 s; small: 0.25 s), and the
  //    trailing foot's step down onto the same tread gets half of that.
  double step_down_edge_margin_foot_lengths = 0.08;
  double step_down_pendulum_times = 1.75;
  double step_down_dsp_extension_s = 0.25;
  // > 0: a high step up (more than step_up_from_beside_fraction x the step-height limit) gets a
  // double support longer by max(step_down_dsp_extension_s, this x sqrt(leg length / g)), so that
  // the COG's rise onto the upper tread (its blend starts at touch-down, gait::buildCogHeight) is
  // done before the trailing foot rolls over its toe. Off by default: at 1.75 the adult's 15 cm
  // route still walked (goal 3.1 mm, mean ZMP 21.9 mm) but the small robot's 4 cm step up at
  // x 0.20 m missed its mean-ZMP bound (22.7 > 20 mm), and on 18 cm stairs the COG stayed low all
  // the same (the trailing leg's reach caps it, docs/SCENARIOS.md "18 cm stairs").
  double step_up_pendulum_times = 0.0;
  // A foot keeps its shank clear of the terrain ahead of it (a riser higher than its ankle) with
  // the shank leaning forward by stance_shank_lean_rad about the ankle of the flat foot, by
  // (1 + stance_shank_margin_fraction) x the shank's reach in front of its axis
  // (GaitLimits::shank_front_m; adult 5 cm): the trailing leg while the other foot steps up and then as it
  // rolls over its toe. Measured (adult, 18 cm stairs, Bullet): the trailing shank leaned 47
  // degrees with the heel up 21 degrees (the ankle 4 cm forward, 5 cm up), as close to the riser's
  // edge as a 45-degree lean about the flat ankle; with 5 mm to spare it touched the edge (Bullet's
  // contact margin), with the toe 8 mm and 25 mm before the riser. 0: no check.
  double stance_shank_lean_rad = 0.7854;
  double stance_shank_margin_fraction = 0.3;
  // A trailing foot leaving a support higher than the stance foot's by more than this x the leg
  // length (small 2 cm, adult 7 cm: the step down over an edge just made), and by no more than a
  // high riser (step_up_from_beside_fraction x the step-height limit: small 3.7 cm, adult 13 cm;
  // high risers have the rules below), lands beside the stance foot instead of passing it: the
  // feet meet on the lower support (step-to) before the walk goes on; only where a place beside
  // or up to the shift range ahead of it is on the stance foot's level (not beside a block under
  // one foot), else the step goes on as usual. Passing it, the small
  // robot's trailing foot swung 0.175 m and 3-4 cm down while the COG was still behind the landed
  // foot (3 cm stairs from a route fell going down; with it they walk). Over the adult's 15 cm
  // stairs the rule made its stance shank touch the lower tread. <= 0: off.
  double meet_after_step_down_fraction = 0.1;
  // Room for the body (step_check.hpp): the robot passes under an overhead underside at least
  // min COG height + top above COG + head_margin_m above the feet; nothing taller than a step
  // within half the foot separation + half the foot width + body_margin_m of the feet's middle.
  bool check_body_room = true;
  double head_margin_m = 0.01;  // as gait::CogHeightOptions::head_margin_m
  double body_margin_m = 0.02;
  // Overhead objects within the body's half width (GaitLimits::body_half_width_m, from the
  // collision geometry: the arms' span) + this of the soles are checked for head room.
  double head_room_reach_margin_m = 0.02;
  // Footstep search (footstep_search.hpp), used for a waypoint the motion primitives cannot reach.
  // It stops on counts of node expansions, not on the clock: the same request gives the same plan
  // (or the same refusal) on any machine and under any load.
  bool search = true;
  int search_expansion_budget = 6000;  // node expansions over all passes; then "within the expansion budget"
  double search_improve_fraction = 0.5;  // later (lower-weight) passes: at most this x the first pass's expansions
  double search_wall_guard_s = 5.0;    // safety net only (never reached by the budget on this machine's
                                       // slowest runs); reported as the wall-clock guard, not as the budget
  double search_margin_m = 1.0;        // the searched region: start and goal box grown by this
  double search_cell_fraction = 0.2;   // lattice cell x step length (at least 5 mm); the node's key only
  double search_step_cost = 0.5;       // cost of a step x step length, on top of the distance
  double search_yaw_weight = 0.5;      // cost of a turn: x step length per turn step
  double search_height_weight = 10.0;  // cost x step length x (swing dz / step-height limit)^2: one tread a step
  // Step shape (as IHMC's ideal-step cost): the gait and the controller walk straight steps of the
  // nominal width along the feet's heading, turn on the spot and side-step in place.
  double search_long_step_weight = 3.0;   // cost x the forward length beyond the step length
  double search_splay_weight = 2.0;       // x the turn cost, per rad between the feet's headings
  // cost x |across the stance foot - foot separation|: 3 (was 1) since the second open list: at 1
  // its plan past a mat at 90 degrees ended in a run of 20 side steps, on which the small robot fell.
  double search_lateral_weight = 3.0;
  double search_edge_angle_weight = 4.0;  // step up or down: cost x step length per rad off the support's axes
  double search_long_step_max_dz_fraction = 0.9;  // a long step changes height by <= this x the step-height limit
  double search_initial_weight = 3.0;  // weighted A*: heuristic weight of the first pass
  double search_weight_decrease = 0.5; // x per later pass, down to 1
  int search_max_passes = 3;
  int search_wiggle_steps = 4;         // a candidate over an edge moved up to this x half a cell
  // Leg reach with the COG this x its height range above the minimum: the gait's COG profile is
  // smoothed between the capped instants and dipped under the minimum (0.127 m < 0.128 m) on a
  // 90-degree stairs route at 0.
  double search_cog_margin_fraction = 0.1;
  // Searched steps: the trailing leg reaches its lift-off sole with the COG this fraction of the way
  // from it to the stance foot, as high as the landing needs (the minimum above the higher foot +
  // the margin above): the gait caps the support phase by the trailing leg at lift-off and the COG's
  // rise starts at touch-down (step_check.hpp). < 0: not checked.
  double search_lift_off_cog_fraction = 0.5;
  double search_max_distance_fraction = 1.0;   // searched steps within this x the 3D step distance limit
  double search_obstacle_penalty = 30.0;  // body-path map: x cost of crossing a cliff or a low roof
  // A second open list (docs/FOOTSTEP_PLAN.md "Two open lists"): its heuristic's body path costs
  // x (1 + this) across cells where the height changes within a sole's reach, and the footsteps'
  // height cost; the two lists are expanded in turn over one set of nodes. 0: one list only.
  double search_rough_penalty = 1.0;
};

struct RouteRequest {
  std::array<gait::FootPlacement, 2> feet;  // where the feet are now (index(Side))
  std::span<const Waypoint> waypoints;
  RouteLimits limits;                        // overrides of the defaults (negative: default)
  double face_travel_min_m = 0.15;
  // The plan's default step timing: step-down steps get their own (step_down_dsp_extension_s).
  // Null: every step keeps the defaults.
  const gait::StepTiming* timing = nullptr;
};

// Resolved limits of one request (for tests and reports).
struct StepLimits {
  double step_length_m = 0, back_step_m = 0, side_step_m = 0, turn_step_rad = 0, foot_separation_m = 0;
  double max_distance_m = 0;  // 3D sole-to-sole, terrain-adjusted steps included
  double edge_margin_m = 0;   // footholds this far from a terrain edge (fitFoothold)
};

class RoutePlanner {
 public:
  explicit RoutePlanner(gait::GaitLimits limits, RoutePlannerOptions options = {});

  StepLimits resolveLimits(const RouteLimits& overrides) const;

  // Clears `steps` and fills it with the footsteps of the route over `terrain`. Throws RouteError.
  void plan(const RouteRequest& request, const terrain::Terrain& terrain,
            std::vector<gait::FootstepPlanStep>& steps) const;

  // A whole footstep plan: the route's steps from `feet`, the given timing and COG height, the
  // terrain copied in.
  gait::FootstepPlan planFootsteps(const Route& route, const std::array<gait::FootPlacement, 2>& feet,
                                   const terrain::Terrain& terrain, const gait::PlanDefaults& timing,
                                   const gait::CogHeightSpec& cog_height) const;

  const gait::GaitLimits& limits() const { return limits_; }
  const RoutePlannerOptions& options() const { return options_; }

 private:
  // The longer step and double support of a step down (RoutePlannerOptions::step_down_*): `st`
  // lands from `from` with the other foot at `stance`.
  void stepDownTiming(const RouteRequest& req, const gait::FootPlacement& stance, const gait::FootPlacement& from,
                      gait::FootstepPlanStep& st) const;

  gait::GaitLimits limits_;
  RoutePlannerOptions options_;
};

}  // namespace walk::scenario
