// Tracking under height change (Fig. 4-25, point mass) and the triangular hold (Fig. 8-1).
#include <gtest/gtest.h>

#include "walk/lqsi/height_sweep.hpp"

using namespace walk::lqsi;

TEST(HeightSweep, LqsiErrorIsAtMostATenthOfPreviewAt6mps2) {
  HeightSweepCase c;
  c.max_cog_z_accel_mps2 = 6.0;
  const HeightSweepResult r = runHeightSweepCase(c);
  RecordProperty("lqsi_mean_error_m", std::to_string(r.lqsi_mean_error_m));
  RecordProperty("preview_mean_error_m", std::to_string(r.preview_mean_error_m));
  EXPECT_LT(r.lqsi_mean_error_m, 0.1 * r.preview_mean_error_m)
      << "LQSI " << r.lqsi_mean_error_m << " m, preview " << r.preview_mean_error_m << " m";
}

TEST(HeightSweep, BothTrackWithoutHeightChange) {
  HeightSweepCase c;
  c.max_cog_z_accel_mps2 = 0.0;
  const HeightSweepResult r = runHeightSweepCase(c);
  EXPECT_LT(r.lqsi_mean_error_m, 1e-3);
  EXPECT_LT(r.preview_mean_error_m, 1e-3);
}

TEST(TriangularHold, ReducesTheTrueZmpErrorAt20ms) {
  for (double acc : {3.0, 6.0}) {
    HeightSweepCase c;
    c.max_cog_z_accel_mps2 = acc;
    c.dt_s = 0.02;
    c.hold = Hold::zero_order;
    const ReferenceSamples ref = heightSweepReference(c);
    PlanOptions o;
    o.lqsi.hold = Hold::zero_order;
    const double zoh = meanTrueZmpError(planOffline(ref, o), ref);
    o.lqsi.hold = Hold::triangular;
    const double tri = meanTrueZmpError(planOffline(ref, o), ref);
    RecordProperty("zoh_mean_error_m_" + std::to_string(int(acc)), std::to_string(zoh));
    RecordProperty("triangular_mean_error_m_" + std::to_string(int(acc)), std::to_string(tri));
    EXPECT_LT(tri, zoh) << "max c_z acceleration " << acc << ": triangular " << tri << " m, ZOH "
                        << zoh << " m";
  }
}
