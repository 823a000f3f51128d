// SSP/DSP schedule timing and stance sides.
#include <gtest/gtest.h>

#include "gait_test_helpers.hpp"
#include "walk/gait/support_schedule.hpp"

using namespace walk;
using namespace walk::gait;
using namespace walk::gait::test;

TEST(SupportSchedule, PhasesFollowThePlanTiming) {
  const FootstepPlan p = parseFootstepPlan(smallPlanHeader() + straightSteps(3, 0.05) +
                                           "  - {side: left, x: 0.15, y: 0.04, z: 0, yaw: 0, step_time_s: 0.8, dsp_time_s: 0.2}\n");
  const SupportSchedule s(p);
  const auto& iv = s.intervals();
  ASSERT_EQ(iv.size(), 1u + 2u * 4u + 1u);
  EXPECT_EQ(iv[0].phase, SupportPhase::dsp);
  EXPECT_DOUBLE_EQ(iv[0].duration(), 1.0);  // initial DSP default
  EXPECT_EQ(iv[0].step, -1);
  for (int i = 0; i < 4; ++i) {
    const SupportInterval& ssp = iv[static_cast<std::size_t>(1 + 2 * i)];
    const SupportInterval& dsp = iv[static_cast<std::size_t>(2 + 2 * i)];
    EXPECT_EQ(s.sspOfStep(i), 1 + 2 * i);
    EXPECT_EQ(ssp.phase, SupportPhase::ssp);
    EXPECT_EQ(dsp.phase, SupportPhase::dsp);
    EXPECT_EQ(ssp.step, i);
    EXPECT_EQ(dsp.step, i);
    EXPECT_NEAR(ssp.duration(), i == 3 ? 0.6 : 0.4, 1e-12);  // step time - DSP time
    EXPECT_NEAR(dsp.duration(), i == 3 ? 0.2 : 0.1, 1e-12);
    EXPECT_EQ(ssp.stance, otherSide(p.steps[static_cast<std::size_t>(i)].side));
    EXPECT_DOUBLE_EQ(ssp.t0_s, iv[static_cast<std::size_t>(2 * i)].t1_s);  // contiguous
  }
  EXPECT_EQ(iv.back().step, 4);
  EXPECT_DOUBLE_EQ(iv.back().duration(), 1.0);
  EXPECT_NEAR(s.duration(), 1.0 + 3 * 0.5 + 0.8 + 1.0, 1e-12);
}

TEST(SupportSchedule, StanceInDspIsTheFootTheWeightMovesTo) {
  const FootstepPlan p = parseFootstepPlan(smallPlanHeader() + straightSteps(4, 0.05));
  const SupportSchedule s(p);
  const auto& iv = s.intervals();
  // Initial DSP: the first SSP's stance (step 0 moves the right foot: left stance).
  EXPECT_EQ(iv[0].stance, Side::Left);
  for (std::size_t j = 1; j + 1 < iv.size(); ++j) {
    if (iv[j].phase == SupportPhase::dsp && iv[j + 1].phase == SupportPhase::ssp) {
      EXPECT_EQ(iv[j].stance, iv[j + 1].stance) << "DSP " << j;
      EXPECT_NE(iv[j].stance, iv[j - 1].stance) << "DSP " << j << ": switched at touch-down";
    }
  }
  // After the last step the stance stays that of the last SSP.
  EXPECT_EQ(iv[iv.size() - 2].stance, iv[iv.size() - 3].stance);
  EXPECT_EQ(iv.back().stance, iv[iv.size() - 3].stance);
}

TEST(SupportSchedule, StateAtTimeGivesPhaseAndProgress) {
  const FootstepPlan p = parseFootstepPlan(smallPlanHeader() + straightSteps(2, 0.05));
  const SupportSchedule s(p);
  SupportState st = s.at(0.5);
  EXPECT_EQ(st.phase, SupportPhase::dsp);
  EXPECT_NEAR(st.progress, 0.5, 1e-12);
  st = s.at(1.1);  // 0.1 s into the first SSP (0.4 s long)
  EXPECT_EQ(st.phase, SupportPhase::ssp);
  EXPECT_EQ(st.step, 0);
  EXPECT_EQ(st.stance, Side::Left);
  EXPECT_NEAR(st.progress, 0.25, 1e-12);
  st = s.at(1.45);
  EXPECT_EQ(st.phase, SupportPhase::dsp);
  EXPECT_EQ(st.stance, Side::Right);
  EXPECT_NEAR(st.progress, 0.5, 1e-9);
  st = s.at(1e3);
  EXPECT_EQ(st.interval, static_cast<int>(s.intervals().size()) - 1);
  EXPECT_DOUBLE_EQ(st.progress, 1.0);
  EXPECT_EQ(s.at(-1.0).interval, 0);
}
