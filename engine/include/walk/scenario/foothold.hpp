// Whether a foot placed at (x, y, yaw) stands wholly on one support surface of the terrain: the
// sole rectangle (GaitLimits) sampled at its corners, edge midpoints and centre, every sample on
// the support plane found under the sole frame (within a tolerance). A foot
// that straddles an edge (part on a tread, part on the riser below) or that would sink into a
// taller object fails, and the result names the object and the corner. No allocation.
#pragma once

#include <string>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::scenario {

struct FootholdFit {
  bool ok = false;
  double z_m = 0.0;                        // support height under the sole frame (x, y)
  int object = -1;                         // terrain object of the support (-1: ground plane)
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
  int bad_sample = -1;                     // first sample not on that support (0..3 corners)
  int bad_object = -1;                     // the support under that sample (-1: ground plane)
  double height_mismatch_m = 0.0;          // that sample's support height - the plane's height there
};

// Samples: 0 rear-right, 1 front-right, 2 front-left, 3 rear-left, 4..7 edge midpoints, 8 centre,
// 9..16 samples 0..7 of the rectangle grown by the edge margin.
const char* footSampleName(int sample);

// tolerance_m: allowed height difference between a sample's support and the foot's plane.
// edge_margin_m > 0: the same 8 outer samples of the rectangle grown by this on every side must be
// on the plane too (the foot keeps that distance from an edge; bad_sample then is 9 + k).
// toe_overhang_m > 0: a front sample (a toe corner, the front edge's middle, and their margin
// samples) over a drop deeper than overhang_min_drop_m (its support that much lower than the
// plane) passes when the same sample moved toe_overhang_m back is on the plane: the toe may reach
// that far beyond an edge ahead, never into anything higher (GaitLimits::max_toe_overhang_m,
// toe_overhang_min_drop_m).
FootholdFit fitFoothold(const terrain::Terrain& terrain, const gait::GaitLimits& limits, Side side, double x_m,
                        double y_m, double yaw_rad, double tolerance_m = 1e-3, double edge_margin_m = 0.0,
                        double toe_overhang_m = 0.0, double overhang_min_drop_m = 0.0);

}  // namespace walk::scenario
