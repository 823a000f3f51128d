// The walking terrain: a ground plane plus a plain list of primitive objects with ids, and the
// queries a gait needs (support height and normal under a point, overhead clearance).
//
// Every object is a vertical prism over a rectangular footprint (centre, half-extents along its
// own x/y axes, yaw about the world z axis) reaching from bottom_z_m up to a planar top
//     z_top(u) = top_z_m + top_slope * u,      u = footprint-local x of the point,
// which covers the shapes of the walking scenes of section 4.5.2:
//   box       a block or stair step (top_slope = 0) - something to stand on;
//   slope     a ramp rising along its local x (top_slope = tan of the slope angle), solid below;
//   overhead  a box whose underside is above the ground: never a support, limits the head room.
// A box whose bottom is above the ground is also an obstacle overhead for the points under it.
//
// Objects are plain data (a later issue edits them live); queries loop over them and do not
// allocate.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace walk::terrain {

enum class ObjectType { box, slope, overhead };
const char* objectTypeName(ObjectType type);  // "box", "slope", "overhead"

struct TerrainObject {
  std::string id;
  ObjectType type = ObjectType::box;
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();  // footprint centre, world
  double yaw_rad = 0.0;                                   // footprint rotation about world z
  Eigen::Vector2d half_size_m = Eigen::Vector2d(0.5, 0.5);  // footprint half-extents (local x, y)
  double bottom_z_m = 0.0;                                 // underside height
  double top_z_m = 0.0;                                    // top height at the footprint centre
  double top_slope = 0.0;                                  // dz/du of the top along local x
  // A box or slope rests on what is under it (Terrain::rested) unless it floats; an overhead
  // object always floats.
  bool floating = false;

  // Axis-aligned-in-yaw box from its centre and full size (x, y, z), like a Bullet box.
  static TerrainObject box(std::string id, const Eigen::Vector3d& center_m,
                           const Eigen::Vector3d& size_m, double yaw_rad = 0.0,
                           ObjectType type = ObjectType::box);
  // Ramp over a length x width footprint rising along local x from height_start_m (at the
  // -x end) to height_end_m (at the +x end), solid down to bottom_z_m.
  static TerrainObject ramp(std::string id, const Eigen::Vector2d& center_xy_m, double length_m,
                            double width_m, double height_start_m, double height_end_m,
                            double yaw_rad = 0.0, double bottom_z_m = 0.0);

  // Whether the footprint contains (x, y) (edges included).
  bool contains(double x_m, double y_m) const;
  // Height of the top surface at (x, y) (meaningful where contains()).
  double topAt(double x_m, double y_m) const;
  // Upward unit normal of the top surface.
  Eigen::Vector3d topNormal() const;
};

// Error in terrain data or an edit: what() names the object (id) and the problem.
struct TerrainError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Terrain {
 public:
  // The ground plane z = ground_z_m everywhere, no objects.
  explicit Terrain(double ground_z_m = 0.0);

  double groundPlaneZ() const { return ground_z_m_; }
  const std::vector<TerrainObject>& objects() const { return objects_; }

  // Edits. add() throws TerrainError for a duplicate or empty id or an ill-formed object
  // (non-finite numbers, non-positive size, top below bottom); move/remove for an unknown id.
  void add(const TerrainObject& object);
  // Translates the object by delta_W (x, y and z) and turns it by delta_yaw_rad about its centre.
  void move(std::string_view id, const Eigen::Vector3d& delta_W, double delta_yaw_rad = 0.0);
  void remove(std::string_view id);
  // nullptr when absent.
  const TerrainObject* find(std::string_view id) const;
  // Replaces the object with the same id (validated as add()).
  void replace(const TerrainObject& object);

  // Edits as a user means them (they return the edited object; apply it with replace(), or
  // remove + add in a sim::World). Every one throws TerrainError naming the object.
  //
  // The object resting on what is under its footprint: a box or slope that does not float gets
  // its bottom on the highest support under it (the ground or another object's top, below its
  // own bottom), its top where it was; an object whose top is at or below the ground plane is
  // refused (it would be hidden). The object `id` itself is not a support.
  TerrainObject rested(const TerrainObject& object) const;
  // Moved by delta_W and turned about its centre: x, y and yaw move it; dz moves its top. A
  // resting object keeps resting (at its new place: a stair raised 1 cm gets a top 1 cm higher,
  // its bottom still on the ground); a floating or overhead object moves rigidly.
  TerrainObject moved(std::string_view id, const Eigen::Vector3d& delta_W, double delta_yaw_rad = 0.0) const;
  // Its top at top_z_m (at the footprint centre), the same way.
  TerrainObject withTopAt(std::string_view id, double top_z_m) const;
  // New size (footprint x, y and height) about the centre (anchor centre: the footprint centre
  // and the middle height stay) or keeping the top's height (anchor top: a resting box grows
  // or shrinks below its top down to its support, a floating one hangs from its top).
  enum class Anchor { centre, top };
  TerrainObject resized(std::string_view id, const Eigen::Vector3d& size_m, Anchor anchor = Anchor::centre) const;

  // The support surface under (x, y) below height z_max_m: the highest top of the ground plane
  // and of every non-overhead object containing (x, y) whose top there is <= z_max_m (+1 um).
  // With the default z_max = +inf this is the terrain's top surface (a floating box counts).
  struct Support {
    double z_m = 0.0;
    Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
    int object = -1;  // index into objects(), -1 for the ground plane
  };
  Support supportUnder(double x_m, double y_m,
                       double z_max_m = std::numeric_limits<double>::infinity()) const;
  double groundHeight(double x_m, double y_m,
                      double z_max_m = std::numeric_limits<double>::infinity()) const {
    return supportUnder(x_m, y_m, z_max_m).z_m;
  }
  Eigen::Vector3d surfaceNormal(double x_m, double y_m,
                                double z_max_m = std::numeric_limits<double>::infinity()) const {
    return supportUnder(x_m, y_m, z_max_m).normal_W;
  }
  // Lowest underside above the support surface groundHeight(x, y, z_max_m) (by more than 1 mm)
  // among the objects containing (x, y); +inf when nothing is overhead.
  double overheadClearance(double x_m, double y_m,
                           double z_max_m = std::numeric_limits<double>::infinity()) const;
  // objects()[i].contains(x, y), without its trigonometry (the queries above loop over every
  // object; the footstep search makes millions).
  bool objectContains(std::size_t i, double x_m, double y_m) const { return footprints_[i].contains(x_m, y_m); }

 private:
  int indexOf(std::string_view id) const;
  // Each object's footprint with its cosine and sine (kept with objects_ by every edit).
  struct Footprint {
    double cx = 0, cy = 0, c = 1, s = 0, hx = 0, hy = 0;
    static Footprint of(const TerrainObject& o);
    bool contains(double x_m, double y_m) const;
  };
  double ground_z_m_;
  std::vector<TerrainObject> objects_;
  std::vector<Footprint> footprints_;
};

}  // namespace walk::terrain
