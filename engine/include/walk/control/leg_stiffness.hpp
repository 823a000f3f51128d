#pragma once
// Vertical stiffness of a leg under its position servos: with the sole held on the ground (all six
// sole coordinates constrained), a vertical displacement dz of the sole relative to the pelvis
// needs the force  f_z = K_zz dz,  K = J^-T diag(kp) J^-1  (6 x 6 sole stiffness, J the 6 x 6
// Jacobian of the sole frame (linear; angular, world axes) over the six leg joints, pelvis held).
// This is the plant gain of the foot force difference control (stabiliser.hpp): moving the left
// sole by -dz/2 and the right by +dz/2 changes f_L - f_R by about K_zz dz.
#include <Eigen/Core>

#include "walk/model/model.hpp"

namespace walk::control {

// Throws std::invalid_argument for a model without legs, q / kp of the wrong size, a non-positive
// leg gain or a singular leg Jacobian (straight knee) at q.
double legVerticalStiffness(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& kp, Side side);

}  // namespace walk::control
