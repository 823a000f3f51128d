#pragma once
// Gait presets for walks over terrain (docs/IK.md "Per walk", docs/FOOTSTEP_PLAN.md "Small stairs:
// geometry"). Each option only acts where its terrain is: on flat ground both presets give the
// same gait as GaitOptions{} (no far-trailing lift-off, no ramp, no step down).
// Also the planner and multibody-ZMP-filter presets the stairs are planned with (docs/IK.md
// "Adult stairs: where the true ZMP left").
#include <string>

#include "walk/gait/gait_generator.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/gait/zmp_dynamics_filter.hpp"
#include "walk/model/model.hpp"

namespace walk::gait {

// Slopes: the trailing foot's heel lift (toe-off) and, on ramps, the slope-following swing. The
// adult's slope steps (0.2-0.25 m, under 0.9 foot lengths) lift the heel from half a foot length
// behind: the robot profile's heel_lift.min_behind_fraction (robot = a shipped robot's name or a
// URDF path, whose profile is read; any other robot keeps the gait's default).
GaitOptions terrainGaitOptions(const std::string& robot_name);

// Stairs and blocks (and what the closed loop walks everywhere): terrainGaitOptions with the
// toe-off held longer into the swing (peak at 35 %, flat again at 85 %), the COG height over the
// HIGHER foot at a step down, descending within the leading step's SSP, capped at 0.96 x leg length.
GaitOptions stairsGaitOptions(const std::string& robot_name);

// Stairs whose trailing foot rolls over its toe line before it lifts off (the adult's 15 cm
// stairs, scenarios/plans/adult_stairs.yaml; docs/IK.md "Adult stairs: where the true ZMP left"):
// stairsGaitOptions with
//  - the swing rising over 45 % of the SSP instead of 35 % (a foot raised 0.19 m flat under the
//    hip needs ~-1.0 rad of ankle; rising slower, it is further forward when high);
//  - the toe-line crossing (ZmpShiftOptions::toe_cross_*): in the DSP before a far-trailing swing
//    (lift-off more than half a foot length behind the stance foot: every stair DSP) the reference
//    ZMP first moves to 10 mm ahead of the trailing toe line over the first 10 % of the DSP;
//  - the trailing heel lift tied to it (HeelLiftOptions::after_zmp_passes_toe): it starts once
//    the reference is 5 mm past that toe line and rises over the rest of the DSP (at least 0.1 s),
//    to 0.4 rad at lift-off and 0.5 rad at its peak in the swing (0.5 / 0.65 by default: the
//    waist swung at 160 rad/s^2 as it rose). A heel-lifted foot supports on its toe line only:
//    lifting it from the DSP start while the reference was still on that foot's centre left the
//    reference 120 mm and the true ZMP 147 mm outside the support in every stair DSP.
// The crossing only where the trailing sole is at least 5 mm above or below the next stance sole
// (ZmpShiftOptions::toe_cross_min_height_change_m): without it, it fired on the adult's flat 0.2 m
// steps too (more than half a foot length) and adult_second_sim fell in the closed loop.
GaitOptions toeRollStairsGaitOptions(const std::string& robot_name);

// The whole-body IK without the z angular-momentum row (3-39), as stairs are planned: `base`
// with angular_momentum_task off, the finger joints locked (fingerJoints: no task needs them and,
// without the L_z row, nothing else holds them, so the COG rows swing them at tens of thousands
// of rad/s^2) and the IK's null-space posture objective (IkOptions::posture_gain 0.08, reference:
// the first sample's posture) on every joint: weight 0.5 on waist_pitch (without it the waist
// drifts to its lower limit on the way down), 0.4 on l/r_ankle_pitch (the upper ankle of a
// step-down DSP: 0.0214 rad from its limit instead of 0.0201), 0.05 elsewhere (without it the free
// arms, moved by the COG rows only, drift to shoulder pitch -2.6 rad and whip at 200-1400 rad/s^2,
// throwing the adult's true ZMP 0.3-1.5 m off in the SSPs). Joints the model does not have
// (a robot without a waist) keep the 0.05.
WalkPlannerOptions noMomentumRowPlannerOptions(const Model& model, WalkPlannerOptions base = {});

// The multibody ZMP filter with a damped update (gain 0.6) for walks whose first pass has spikes:
// the adult stairs' first-pass error is 0.1-0.4 m in each step-down DSP where the waist pitch
// swings back as the trailing heel lifts (torso 100-250 rad/s^2); removing all of it at once
// (gain 1) moves the COG so far that the IK's waist and arm motion changes with it and the next
// pass overshoots (-73 mm, 172 samples outside), a share of it per pass converges. The target
// 10 mm inside the support polygon (5 mm by default) and the filter going on until the true ZMP is
// 20 mm inside (or a pass gains < 0.5 mm), at most 8 passes, leave it ~10 mm inside everywhere
// instead of the default's stop at 2 mm (adult stairs, pass 5: 9.6 mm).
ZmpDynamicsFilterOptions dampedZmpFilterOptions();

// What the closed loop (ScenarioRun, the server's session) walks with, for every robot, unless
// the scenario names another preset (`controller: {gait: toe_roll_stairs}`): stairsGaitOptions
// with HeelLiftOptions::flat_lift_off_on_level_ground (a foot lifting off level ground at the
// stance foot's height lifts off flat: the adult's heel lift, from half a foot length behind,
// fired on its flat 0.2 m steps and raised adult_flat_10's measured-ZMP error in Bullet to 39.2 mm
// of its 40 mm bound; without any heel lift, on the 8-degree ramp of adult_second_sim its flat
// trailing foot left the COG out of reach) and SwingOptions::edge_lag_s (a step down descends
// once the position-servoed foot, ~40 ms behind its target, is past the tread's edge).
GaitOptions closedLoopGaitOptions(const std::string& robot_name);

// The closed loop's toe-roll stairs gait (`controller: {gait: toe_roll_stairs}`, the adult's 15 cm
// stairs): toeRollStairsGaitOptions with closedLoopGaitOptions' swing rise (35 % of the SSP: with
// 45 % the adult stairs' mean measured-ZMP error in Bullet was 40.1 mm, with 35 % 35.0 mm), level
// ground lift-off and edge lag. With closedLoopGaitOptions the adult stairs drifted 6.5 cm sideways
// on the way down and fell (docs/IK.md, "Adult stairs in the closed loop"); the small robot's
// stairs route over DDS falls with this one (7 of 12 steps), so it is a per-scenario choice.
GaitOptions closedLoopToeRollStairsGaitOptions(const std::string& robot_name);

// What the closed loop walks with by default (ScenarioRun, the server's session): the robot
// profile's terrain gait (RobotProfile::toe_roll, docs/ROBOTS.md): closedLoopToeRollStairsGaitOptions
// for a robot whose profile asks for the toe roll, closedLoopGaitOptions otherwise. Both change
// nothing on level ground; the toe roll acts only where the ground steps under a far-trailing foot.
GaitOptions closedLoopTerrainGaitOptions(const std::string& robot_name);

}  // namespace walk::gait
