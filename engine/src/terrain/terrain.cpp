// Terrain objects and the support / clearance queries (no allocation in the queries).
#include "walk/terrain/terrain.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace walk::terrain {

namespace {
constexpr double kHeightTolerance_m = 1e-6;
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}
// An underside less than this above the support is the same surface (stacked objects).
constexpr double kOverheadTolerance_m = 1e-3;
}  // namespace

const char* objectTypeName(ObjectType type) {
  switch (type) {
    case ObjectType::box: return "box";
    case ObjectType::slope: return "slope";
    case ObjectType::overhead: return "overhead";
  }
  return "?";
}

TerrainObject TerrainObject::box(std::string id, const Eigen::Vector3d& center_m,
                                 const Eigen::Vector3d& size_m, double yaw_rad, ObjectType type) {
  TerrainObject o;
  o.id = std::move(id);
  o.type = type;
  o.center_xy_m = center_m.head<2>();
  o.yaw_rad = yaw_rad;
  o.half_size_m = 0.5 * size_m.head<2>();
  o.bottom_z_m = center_m.z() - 0.5 * size_m.z();
  o.top_z_m = center_m.z() + 0.5 * size_m.z();
  o.top_slope = 0.0;
  return o;
}

TerrainObject TerrainObject::ramp(std::string id, const Eigen::Vector2d& center_xy_m,
                                  double length_m, double width_m, double height_start_m,
                                  double height_end_m, double yaw_rad, double bottom_z_m) {
  TerrainObject o;
  o.id = std::move(id);
  o.type = ObjectType::slope;
  o.center_xy_m = center_xy_m;
  o.yaw_rad = yaw_rad;
  o.half_size_m = Eigen::Vector2d(0.5 * length_m, 0.5 * width_m);
  o.bottom_z_m = bottom_z_m;
  o.top_z_m = 0.5 * (height_start_m + height_end_m);
  o.top_slope = (height_end_m - height_start_m) / length_m;
  return o;
}

bool TerrainObject::contains(double x_m, double y_m) const {
  const double dx = x_m - center_xy_m.x(), dy = y_m - center_xy_m.y();
  // Outside the square that holds the footprint at any yaw: no trigonometry (the queries loop over
  // every object).
  const double reach = half_size_m.x() + half_size_m.y() + 1e-9;
  if (std::abs(dx) > reach || std::abs(dy) > reach) return false;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double u = c * dx + s * dy, v = -s * dx + c * dy;
  constexpr double eps = 1e-12;
  return std::abs(u) <= half_size_m.x() + eps && std::abs(v) <= half_size_m.y() + eps;
}

double TerrainObject::topAt(double x_m, double y_m) const {
  if (top_slope == 0.0) return top_z_m;
  const double u = std::cos(yaw_rad) * (x_m - center_xy_m.x()) +
                   std::sin(yaw_rad) * (y_m - center_xy_m.y());
  return top_z_m + top_slope * u;
}

Eigen::Vector3d TerrainObject::topNormal() const {
  if (top_slope == 0.0) return Eigen::Vector3d::UnitZ();  // the value of the formula below, no trigonometry
  // z = top + k u, u = c x + s y  ->  grad z = k (c, s); n ~ (-k c, -k s, 1)
  const Eigen::Vector3d n(-top_slope * std::cos(yaw_rad), -top_slope * std::sin(yaw_rad), 1.0);
  return n.normalized();
}

Terrain::Footprint Terrain::Footprint::of(const TerrainObject& o) {
  Footprint f;
  f.cx = o.center_xy_m.x();
  f.cy = o.center_xy_m.y();
  f.c = std::cos(o.yaw_rad);
  f.s = std::sin(o.yaw_rad);
  f.hx = o.half_size_m.x();
  f.hy = o.half_size_m.y();
  return f;
}

bool Terrain::Footprint::contains(double x_m, double y_m) const {
  // As TerrainObject::contains, with the object's cosine and sine kept.
  const double dx = x_m - cx, dy = y_m - cy;
  const double reach = hx + hy + 1e-9;
  if (std::abs(dx) > reach || std::abs(dy) > reach) return false;
  const double u = c * dx + s * dy, v = -s * dx + c * dy;
  constexpr double eps = 1e-12;
  return std::abs(u) <= hx + eps && std::abs(v) <= hy + eps;
}

Terrain::Terrain(double ground_z_m) : ground_z_m_(ground_z_m) {
  if (!std::isfinite(ground_z_m)) throw TerrainError("terrain: ground plane height is not finite");
}

int Terrain::indexOf(std::string_view id) const {
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

const TerrainObject* Terrain::find(std::string_view id) const {
  const int i = indexOf(id);
  return i < 0 ? nullptr : &objects_[static_cast<std::size_t>(i)];
}

void Terrain::add(const TerrainObject& o) {
  const std::string who = "terrain object '" + o.id + "'";
  if (o.id.empty()) throw TerrainError("terrain object: empty id");
  if (indexOf(o.id) >= 0) throw TerrainError(who + ": duplicate id");
  if (!o.center_xy_m.allFinite() || !o.half_size_m.allFinite() || !std::isfinite(o.yaw_rad) ||
      !std::isfinite(o.bottom_z_m) || !std::isfinite(o.top_z_m) || !std::isfinite(o.top_slope)) {
    throw TerrainError(who + ": a number is not finite");
  }
  if (!(o.half_size_m.x() > 0.0) || !(o.half_size_m.y() > 0.0)) {
    throw TerrainError(who + ": footprint size must be positive");
  }
  // A ramp may start at its bottom (a wedge); no part of the top may be below the bottom.
  const double lowest_top = o.top_z_m - std::abs(o.top_slope) * o.half_size_m.x();
  const double highest_top = o.top_z_m + std::abs(o.top_slope) * o.half_size_m.x();
  if (lowest_top < o.bottom_z_m - kHeightTolerance_m || !(highest_top > o.bottom_z_m)) {
    throw TerrainError(who + ": its top (" + std::to_string(lowest_top) + " to " + std::to_string(highest_top) +
                       " m) must be above its bottom (" + std::to_string(o.bottom_z_m) + " m)");
  }
  if (highest_top <= ground_z_m_ + kHeightTolerance_m) {
    throw TerrainError(who + ": its top (" + num(highest_top) + " m) is at or below the ground (" + num(ground_z_m_) +
                       " m): the " + objectTypeName(o.type) + " would be hidden below the ground");
  }
  objects_.push_back(o);
  footprints_.push_back(Footprint::of(o));
}

void Terrain::replace(const TerrainObject& o) {
  const int i = indexOf(o.id);
  if (i < 0) throw TerrainError("terrain: no object with id '" + o.id + "' to replace");
  Terrain check(ground_z_m_);
  check.add(o);  // the same validation as add()
  objects_[static_cast<std::size_t>(i)] = o;
  footprints_[static_cast<std::size_t>(i)] = Footprint::of(o);
}

namespace {
// The highest support top under the footprint of o at or below z_max_m, o itself excluded: the
// ground plane, or an object's top sampled on a 5 x 5 grid over the footprint and at its corners.
double supportBelow(const Terrain& t, const TerrainObject& o, double z_max_m) {
  double best = t.groundPlaneZ();
  const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
  for (const TerrainObject& other : t.objects()) {
    if (other.id == o.id || other.type == ObjectType::overhead) continue;
    for (int i = 0; i <= 4; ++i) {
      for (int j = 0; j <= 4; ++j) {
        const double u = (i / 2.0 - 1.0) * o.half_size_m.x(), v = (j / 2.0 - 1.0) * o.half_size_m.y();
        const double x = o.center_xy_m.x() + c * u - s * v, y = o.center_xy_m.y() + s * u + c * v;
        if (!other.contains(x, y)) continue;
        const double top = other.topAt(x, y);
        if (top <= z_max_m + kHeightTolerance_m && top > best) best = top;
      }
    }
  }
  return best;
}

bool rests(const TerrainObject& o) { return o.type != ObjectType::overhead && !o.floating; }
}  // namespace

TerrainObject Terrain::rested(const TerrainObject& object) const {
  TerrainObject o = object;
  const std::string who = "terrain object '" + o.id + "'";
  const double highest_top = o.top_z_m + std::abs(o.top_slope) * o.half_size_m.x();
  if (highest_top <= ground_z_m_ + kHeightTolerance_m) {
    throw TerrainError(who + ": its top (" + num(highest_top) + " m) is at or below the ground (" + num(ground_z_m_) +
                       " m): the " + objectTypeName(o.type) + " would be hidden below the ground");
  }
  if (!rests(o)) return o;
  const double lowest_top = o.top_z_m - std::abs(o.top_slope) * o.half_size_m.x();
  const double support = supportBelow(*this, o, std::min(o.bottom_z_m, lowest_top));
  if (support < o.bottom_z_m - kHeightTolerance_m) o.bottom_z_m = support;  // down onto its support
  return o;
}

TerrainObject Terrain::moved(std::string_view id, const Eigen::Vector3d& delta_W, double delta_yaw_rad) const {
  const TerrainObject* found = find(id);
  if (found == nullptr) throw TerrainError("terrain: no object with id '" + std::string(id) + "' to move");
  if (!delta_W.allFinite() || !std::isfinite(delta_yaw_rad)) {
    throw TerrainError("terrain object '" + std::string(id) + "': move by a non-finite amount");
  }
  TerrainObject o = *found;
  o.center_xy_m += delta_W.head<2>();
  o.yaw_rad += delta_yaw_rad;
  o.top_z_m += delta_W.z();
  if (!rests(o)) {
    o.bottom_z_m += delta_W.z();
    return rested(o);
  }
  // Resting: the bottom on the support under the new place (below the new top).
  const double lowest_top = o.top_z_m - std::abs(o.top_slope) * o.half_size_m.x();
  const double support = supportBelow(*this, o, lowest_top);
  if (!(lowest_top > support + kHeightTolerance_m)) {
    throw TerrainError("terrain object '" + o.id + "': its top would be at " + num(lowest_top) +
                       " m, not above what it rests on there (" + num(support) +
                       " m); remove it, or move it less far down");
  }
  o.bottom_z_m = std::min(support, found->bottom_z_m);  // on its support (or still sunk into it)
  return rested(o);
}

TerrainObject Terrain::withTopAt(std::string_view id, double top_z_m) const {
  const TerrainObject* found = find(id);
  if (found == nullptr) throw TerrainError("terrain: no object with id '" + std::string(id) + "' to move");
  if (!std::isfinite(top_z_m)) throw TerrainError("terrain object '" + std::string(id) + "': top height is not finite");
  return moved(id, Eigen::Vector3d(0.0, 0.0, top_z_m - found->top_z_m), 0.0);
}

TerrainObject Terrain::resized(std::string_view id, const Eigen::Vector3d& size_m, Anchor anchor) const {
  const TerrainObject* found = find(id);
  if (found == nullptr) throw TerrainError("terrain: no object with id '" + std::string(id) + "' to resize");
  const std::string who = "terrain object '" + std::string(id) + "'";
  if (!size_m.allFinite() || !(size_m.x() > 0.0) || !(size_m.y() > 0.0)) {
    throw TerrainError(who + ": resize to a non-finite or non-positive footprint");
  }
  TerrainObject o = *found;
  o.half_size_m = 0.5 * size_m.head<2>();
  if (o.type != ObjectType::slope) {
    if (!(size_m.z() > 0.0)) throw TerrainError(who + ": resize to a non-positive height");
    if (anchor == Anchor::centre) {
      const double mid = 0.5 * (found->top_z_m + found->bottom_z_m);
      o.top_z_m = mid + 0.5 * size_m.z();
      o.bottom_z_m = mid - 0.5 * size_m.z();
    } else {
      o.bottom_z_m = o.top_z_m - size_m.z();
    }
  }
  Terrain others(ground_z_m_);
  for (const TerrainObject& other : objects_) {
    if (other.id != o.id) {
      others.objects_.push_back(other);
      others.footprints_.push_back(Footprint::of(other));
    }
  }
  return others.rested(o);
}

void Terrain::move(std::string_view id, const Eigen::Vector3d& delta_W, double delta_yaw_rad) {
  const int i = indexOf(id);
  if (i < 0) throw TerrainError("terrain: no object with id '" + std::string(id) + "' to move");
  if (!delta_W.allFinite() || !std::isfinite(delta_yaw_rad)) {
    throw TerrainError("terrain object '" + std::string(id) + "': move by a non-finite amount");
  }
  TerrainObject& o = objects_[static_cast<std::size_t>(i)];
  o.center_xy_m += delta_W.head<2>();
  o.bottom_z_m += delta_W.z();
  o.top_z_m += delta_W.z();
  o.yaw_rad += delta_yaw_rad;
  footprints_[static_cast<std::size_t>(i)] = Footprint::of(o);
}

void Terrain::remove(std::string_view id) {
  const int i = indexOf(id);
  if (i < 0) throw TerrainError("terrain: no object with id '" + std::string(id) + "' to remove");
  objects_.erase(objects_.begin() + i);
  footprints_.erase(footprints_.begin() + i);
}

Terrain::Support Terrain::supportUnder(double x_m, double y_m, double z_max_m) const {
  Support best;
  best.z_m = ground_z_m_;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const TerrainObject& o = objects_[i];
    if (o.type == ObjectType::overhead || !footprints_[i].contains(x_m, y_m)) continue;
    const double top = o.topAt(x_m, y_m);
    if (top > z_max_m + kHeightTolerance_m || top <= best.z_m) continue;
    best.z_m = top;
    best.object = static_cast<int>(i);
  }
  best.normal_W = best.object < 0 ? Eigen::Vector3d::UnitZ()
                                  : objects_[static_cast<std::size_t>(best.object)].topNormal();
  return best;
}

double Terrain::overheadClearance(double x_m, double y_m, double z_max_m) const {
  const double ground = groundHeight(x_m, y_m, z_max_m);
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const TerrainObject& o = objects_[i];
    if (!footprints_[i].contains(x_m, y_m)) continue;
    if (o.bottom_z_m > ground + kOverheadTolerance_m && o.bottom_z_m < lowest) lowest = o.bottom_z_m;
  }
  return lowest;
}

}  // namespace walk::terrain
