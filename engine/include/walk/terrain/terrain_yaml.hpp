// Terrain from YAML: a `terrain:` list of objects (shared by footstep plans and scenarios).
//
//   terrain:
//     - {id: step1, type: box, center: [0.20, 0.0, 0.015], size: [0.10, 0.40, 0.03], yaw: 0.0}
//     - {id: ramp, type: slope, center: [0.5, 0.0], length: 0.4, width: 0.4,
//        height_start: 0.0, angle_deg: 10}          # or height_end: 0.0705; bottom: 0.0
//     - {id: beam, type: overhead, center: [1.0, 0.0, 0.45], size: [0.1, 1.0, 0.1]}
//
// box / overhead: center [x, y, z] and size [x, y, z] of the box, yaw (rad, optional, 0).
// slope: footprint center [x, y], length (along its x), width, height_start, and either
// height_end or angle_deg (rise along +x), optional yaw (rad) and bottom (m, default 0).
// Errors name the object: "terrain object 2 ('ramp'): missing field 'length'".
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "walk/terrain/terrain.hpp"

namespace walk::terrain {

// Adds every object of a YAML sequence to `terrain`. Throws TerrainError.
void addTerrainObjects(const YAML::Node& list, Terrain& terrain);

// A terrain from a YAML document with a top-level `terrain:` list (ground plane z = 0);
// an absent list gives the flat ground. Throws TerrainError (naming the file for loadTerrainFile).
Terrain parseTerrainYaml(const std::string& yaml_text);
Terrain loadTerrainFile(const std::string& path);

}  // namespace walk::terrain
