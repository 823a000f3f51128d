#include <gtest/gtest.h>

#include <algorithm>

#include "test_models.hpp"
#include "walk/dynamics/rerooted_tree.hpp"

namespace walk {
namespace {

// Structural invariants of any re-rooted traversal.
void expectValidTraversal(const Model& model, const ReRootedTree& t) {
  const int n = static_cast<int>(model.bodies.size());
  ASSERT_EQ(t.size(), n);
  std::vector<int> seen_body(n, 0), seen_joint(n, 0);
  for (int k = 0; k < n; ++k) {
    ++seen_body[t.body[k]];
    EXPECT_EQ(t.slot_of_body[t.body[k]], k);
    if (k == 0) {
      EXPECT_EQ(t.parent_slot[0], -1);
      continue;
    }
    const int pk = t.parent_slot[k];
    ASSERT_GE(pk, 0);
    EXPECT_LT(pk, k) << "slot " << k << ": parent must precede it";
    ++seen_joint[t.joint_body[k]];
    const int b = t.body[k], p = t.body[pk];
    if (t.sign[k] > 0) {
      EXPECT_EQ(t.joint_body[k], b);
      EXPECT_EQ(model.bodies[b].parent, p);
    } else {
      EXPECT_EQ(t.joint_body[k], p);
      EXPECT_EQ(model.bodies[p].parent, b);
    }
  }
  for (int b = 0; b < n; ++b) EXPECT_EQ(seen_body[b], 1) << "body " << b;
  for (int b = 1; b < n; ++b) EXPECT_EQ(seen_joint[b], 1) << "joint of body " << b;
}

TEST(ReRootedTree, RootTraversalIsTheModelOrderWithForwardJoints) {
  const Model m = test::makeRandomTree(7, 15);
  const ReRootedTree t = reRootTree(m, 0);
  expectValidTraversal(m, t);
  for (int k = 0; k < t.size(); ++k) EXPECT_EQ(t.body[k], k);
  for (int k = 1; k < t.size(); ++k) EXPECT_EQ(t.sign[k], 1.0);
}

TEST(ReRootedTree, StanceLegIsReversedFromTheAnkleToThePelvis) {
  const Model m = test::makeTestBiped();
  for (Side s : {Side::Left, Side::Right}) {
    const Leg& leg = m.legs[index(s)];
    const ReRootedTree t = reRootTree(m, leg.foot_body);
    expectValidTraversal(m, t);
    EXPECT_EQ(t.body[0], leg.foot_body);
    // The first joint is the stance ankle (2.4.2), then up the leg to the pelvis.
    for (int j = 5; j >= 1; --j) {
      const int upper = leg.body[j - 1];  // the model parent of joint j's body
      const int slot = t.slot_of_body[upper];
      EXPECT_EQ(t.joint_body[slot], leg.body[j]) << sideName(s) << " leg joint " << j;
      EXPECT_TRUE(t.reversed(slot));
    }
    const int pelvis_slot = t.slot_of_body[0];
    EXPECT_EQ(t.joint_body[pelvis_slot], leg.body[0]);
    EXPECT_TRUE(t.reversed(pelvis_slot));
    // Everything off the stance leg is traversed forward.
    int n_reversed = 0;
    for (int k = 1; k < t.size(); ++k) n_reversed += t.reversed(k) ? 1 : 0;
    EXPECT_EQ(n_reversed, 6);
  }
}

TEST(ReRootedTree, RejectsABodyOutsideTheModel) {
  const Model m = test::makeTestBiped();
  EXPECT_THROW(reRootTree(m, static_cast<int>(m.bodies.size())), std::invalid_argument);
  EXPECT_THROW(reRootTree(m, -1), std::invalid_argument);
}

}  // namespace
}  // namespace walk
