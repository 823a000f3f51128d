#pragma once
// Fall detection: the robot has fallen when
//   - a link other than the two feet touches the terrain (a robot-terrain contact point within the
//     world's touch distance), or
//   - the pelvis origin is lower above the support under it (walk::terrain::Terrain::groundHeight
//     below the pelvis) than pelvis_height_fraction of its standing height.
// check() runs after a physics step; the first fall is latched in report().
#include <optional>
#include <string>

#include "walk/sim/world.hpp"

namespace walk::sim {

struct FallReport {
  enum class Reason { LinkContact, PelvisLow };
  double t_s = 0.0;
  Reason reason = Reason::LinkContact;
  std::string link;             // the touching link (LinkContact) or "pelvis"
  std::string terrain_id;       // what it touched ("ground", an object id), LinkContact only
  double pelvis_height_m = 0.0; // pelvis above the support at that time
};
const char* reasonName(FallReport::Reason reason);

struct FallParams {
  double pelvis_height_fraction = 0.5;
};

class FallDetector {
 public:
  // standing_pelvis_height_m: pelvis origin above the soles when standing (StandingPlacement).
  FallDetector(const World& world, double standing_pelvis_height_m, const FallParams& params = {});
  // True once a fall has been detected (now or before).
  bool check();
  bool fallen() const { return report_.has_value(); }
  const std::optional<FallReport>& report() const { return report_; }
  void reset() { report_.reset(); }
  double pelvisHeight_m() const;

 private:
  const World& world_;
  double min_pelvis_height_m_;
  std::optional<FallReport> report_;
};

}  // namespace walk::sim
