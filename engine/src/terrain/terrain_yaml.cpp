// Terrain objects from YAML (format in terrain_yaml.hpp).
#include "walk/terrain/terrain_yaml.hpp"

#include <cmath>
#include <numbers>

#include "walk/terrain/yaml_fields.hpp"

namespace walk::terrain {

namespace yf = walk::yaml_fields;

namespace {

// Optional 'floating: true|false' (false: the object rests on what is under it).
bool floatingOf(const YAML::Node& n, const std::string& where) {
  const YAML::Node f = n["floating"];
  if (!f.IsDefined()) return false;
  const std::string v = f.IsScalar() ? f.Scalar() : std::string("?");
  if (v == "true") return true;
  if (v == "false") return false;
  throw TerrainError(where + ": field 'floating' = '" + v + "' is not true or false");
}

TerrainObject parseObject(const YAML::Node& n, const std::string& where) {
  const std::string id = yf::requireString<TerrainError>(n, "id", where);
  const std::string w = where + " ('" + id + "')";
  const std::string type = yf::requireString<TerrainError>(n, "type", w);
  if (type == "box" || type == "overhead") {
    yf::rejectUnknownKeys<TerrainError>(n, {"id", "type", "center", "size", "yaw", "floating"}, w);
    const auto c = yf::requireVector<TerrainError, Eigen::Vector3d>(n, "center", w);
    const auto s = yf::requireVector<TerrainError, Eigen::Vector3d>(n, "size", w);
    if (!(s.minCoeff() > 0.0)) throw TerrainError(w + ": every size must be > 0");
    const double yaw = yf::optionalNumber<TerrainError>(n, "yaw", 0.0, w);
    TerrainObject o = TerrainObject::box(id, c, s, yaw, type == "box" ? ObjectType::box : ObjectType::overhead);
    o.floating = floatingOf(n, w);
    return o;
  }
  if (type == "slope") {
    yf::rejectUnknownKeys<TerrainError>(n, {"id", "type", "center", "length", "width", "height_start",
                                            "height_end", "angle_deg", "yaw", "bottom", "floating"}, w);
    const auto c = yf::requireVector<TerrainError, Eigen::Vector2d>(n, "center", w);
    const double length = yf::requireNumber<TerrainError>(n, "length", w);
    const double width = yf::requireNumber<TerrainError>(n, "width", w);
    if (!(length > 0.0) || !(width > 0.0)) throw TerrainError(w + ": length and width must be > 0");
    const double h0 = yf::requireNumber<TerrainError>(n, "height_start", w);
    const bool has_end = n["height_end"].IsDefined(), has_angle = n["angle_deg"].IsDefined();
    if (has_end == has_angle) {
      throw TerrainError(w + ": give exactly one of 'height_end' and 'angle_deg'");
    }
    double h1 = 0.0;
    if (has_end) {
      h1 = yf::requireNumber<TerrainError>(n, "height_end", w);
    } else {
      const double a = yf::requireNumber<TerrainError>(n, "angle_deg", w);
      if (!(std::abs(a) < 80.0)) throw TerrainError(w + ": angle_deg must be within +-80");
      h1 = h0 + length * std::tan(a * std::numbers::pi / 180.0);
    }
    const double yaw = yf::optionalNumber<TerrainError>(n, "yaw", 0.0, w);
    const double bottom = yf::optionalNumber<TerrainError>(n, "bottom", 0.0, w);
    TerrainObject o = TerrainObject::ramp(id, c, length, width, h0, h1, yaw, bottom);
    o.floating = floatingOf(n, w);
    return o;
  }
  throw TerrainError(w + ": unknown type '" + type + "' (expected box, slope or overhead)");
}

}  // namespace

void addTerrainObjects(const YAML::Node& list, Terrain& terrain) {
  if (!list.IsSequence()) throw TerrainError("terrain: expected a list of objects");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "terrain object " + std::to_string(i);
    const TerrainObject o = parseObject(list[i], where);
    try {
      terrain.add(terrain.rested(o));  // a box rests on what is under it unless it floats
    } catch (const TerrainError& e) {
      throw TerrainError(where + ": " + e.what());
    }
  }
}

namespace {
Terrain fromDocument(const YAML::Node& doc) {
  Terrain t;
  if (doc.IsMap() && doc["terrain"].IsDefined()) addTerrainObjects(doc["terrain"], t);
  return t;
}
}  // namespace

Terrain parseTerrainYaml(const std::string& yaml_text) {
  YAML::Node doc;
  try {
    doc = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw TerrainError(std::string("terrain: YAML syntax error: ") + e.what());
  }
  return fromDocument(doc);
}

Terrain loadTerrainFile(const std::string& path) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw TerrainError(path + ": cannot open the terrain file");
  } catch (const YAML::Exception& e) {
    throw TerrainError(path + ": YAML syntax error: " + e.what());
  }
  try {
    return fromDocument(doc);
  } catch (const TerrainError& e) {
    throw TerrainError(path + ": " + e.what());
  }
}

}  // namespace walk::terrain
