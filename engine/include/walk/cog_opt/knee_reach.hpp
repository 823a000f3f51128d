#pragma once
// The leg-reach bound of the COG-height optimisation from the real leg geometry: a supporting
// knee keeps at least `knee_margin_rad` above its lower limit (a straight knee is on its limit
// and singular for the leg IK). As a hip-to-sole distance - what the gait generator's reach check
// compares (gait_generator.cpp, GaitLimitFactors::reject_leg_extension_fraction) - the margin is
// the distance from the hip-pitch axis to the sole with the knee bent by that much, the hip and
// ankle pitch at minus half of it (feet flat under an upright pelvis), by forward kinematics of
// the model. kneeMarginLimitFactors() turns it into the gait's factors, so the optimiser
// (CzPipelineOptions::knee_margin_rad) and a gait that walks its profile (the Table 7-3
// scenarios' gait_limits) apply one bound.
#include "walk/gait/gait_limits.hpp"
#include "walk/model/model.hpp"

namespace walk::cog_opt {

// |hip-pitch axis - sole| of `leg` with the knee at knee_rad, hip and ankle pitch at -knee_rad/2,
// every other joint at 0 (m). Throws std::invalid_argument when the model has no legs or
// knee_rad is outside the knee's limits.
double hipToSoleAtKnee(const Model& model, Side leg, double knee_rad);

// `base` with reject_leg_extension_fraction = the shorter of the two legs' hipToSoleAtKnee at
// q_min + knee_margin_rad over the zero-posture leg length (gait_limits.hpp). Throws
// std::invalid_argument naming the margin when it is negative or leaves the knee's range.
gait::GaitLimitFactors kneeMarginLimitFactors(const Model& model, double knee_margin_rad, gait::GaitLimitFactors base = {});

}  // namespace walk::cog_opt
