#pragma once
// The model's kinematic tree re-rooted at a chosen base body (section 2.4.2: "the first joint is
// always the ankle of the stance leg"). The base is fixed in world; every other body gets a new
// parent: bodies on the path from the base up to the pelvis hang from their former child through
// that child's joint, traversed backwards; all other bodies keep their parent and joint.
//
// Slots: the bodies in an order where each new parent precedes its children (slot 0 = base).
// The joint that connects slot k (k >= 1) to its parent slot is the joint of body joint_body[k]
// (configuration index joint_body[k] - 1); its pivot is the origin of joint_body[k], which lies on
// the axis. sign[k] = +1 for a joint traversed as in the model (the joint's child is the slot's
// body), -1 for a reversed joint (the slot's body is the joint's parent): the relative angular
// velocity of slot k w.r.t. its parent slot is sign[k] * z * q_dot.
#include <vector>

#include "walk/model/model.hpp"

namespace walk {

struct ReRootedTree {
  int base_body = 0;
  std::vector<int> body;         // body of each slot; body[0] == base_body
  std::vector<int> parent_slot;  // parent slot of each slot; -1 for slot 0
  std::vector<int> joint_body;   // body whose joint connects the slot to its parent; -1 for slot 0
  std::vector<double> sign;      // +1 forward joint, -1 reversed joint; 0 for slot 0
  std::vector<int> slot_of_body; // inverse of `body`

  int size() const { return static_cast<int>(body.size()); }
  bool reversed(int slot) const { return sign[slot] < 0.0; }
};

// Builds the traversal of `model` re-rooted at `base_body` (0 = the model's own root, which gives
// the model's order with every joint forward). Throws std::invalid_argument for a bad body index.
ReRootedTree reRootTree(const Model& model, int base_body);

}  // namespace walk
