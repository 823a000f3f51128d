#include "walk/sim/fall_detector.hpp"

#include <stdexcept>

namespace walk::sim {

const char* reasonName(FallReport::Reason reason) {
  return reason == FallReport::Reason::LinkContact ? "link contact" : "pelvis low";
}

FallDetector::FallDetector(const World& world, double standing_pelvis_height_m, const FallParams& params)
    : world_(world), min_pelvis_height_m_(params.pelvis_height_fraction * standing_pelvis_height_m) {
  if (!(standing_pelvis_height_m > 0.0) || !(params.pelvis_height_fraction > 0.0 && params.pelvis_height_fraction < 1.0))
    throw std::invalid_argument("FallDetector: standing_pelvis_height_m = " + std::to_string(standing_pelvis_height_m) +
                                " must be > 0 and pelvis_height_fraction in (0, 1)");
}

double FallDetector::pelvisHeight_m() const {
  const Eigen::Vector3d p = world_.pelvisPose().p;
  return p.z() - world_.terrain().groundHeight(p.x(), p.y(), p.z());
}

bool FallDetector::check() {
  if (report_) return true;
  const Model& model = world_.model();
  const double h = pelvisHeight_m();
  for (int b = 0; b < static_cast<int>(model.bodies.size()); ++b) {
    if (b == model.legs[0].foot_body || b == model.legs[1].foot_body) continue;
    const BodyContact& c = world_.bodyContact(b);
    if (!c.touches_terrain) continue;
    FallReport r;
    r.t_s = world_.time();
    r.reason = FallReport::Reason::LinkContact;
    r.link = model.bodies[b].name;
    if (const std::string* id = world_.terrainIdOf(c.terrain_object)) r.terrain_id = *id;
    r.pelvis_height_m = h;
    report_ = std::move(r);
    return true;
  }
  if (h < min_pelvis_height_m_) {
    FallReport r;
    r.t_s = world_.time();
    r.reason = FallReport::Reason::PelvisLow;
    r.link = model.bodies[0].name;
    r.pelvis_height_m = h;
    report_ = std::move(r);
    return true;
  }
  return false;
}

}  // namespace walk::sim
