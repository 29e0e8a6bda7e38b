// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "geometry/rigid3d.h"

namespace nbv::aria {

// An object of a scene as an oriented box: what entity-aware next-best-view focuses on (paper
// XIII.A). World frame of the scene's trajectory, metres.
struct Entity {
  int64_t uid = 0;
  std::string class_name;             // "" when the class map does not name it
  geometry::Rigid3d T_world_object;   // the object's frame
  Eigen::AlignedBox3d box_in_object;  // the box, axis-aligned in the object's frame
  // The box's eight corners in the world frame.
  std::vector<Eigen::Vector3d> WorldCorners() const;
};

// An entity to capture well with eq. 51's weights (nbv/focus): RRI_total = entity_weight * RRI_e +
// scene_weight * RRI.
struct EntityFocus {
  Entity entity;
  double entity_weight = 1.0;
  double scene_weight = 0.0;
};

// The scene's static objects from the ADT-format files that synthetic scenes and ATEK's ASE
// exports carry: scene_objects.csv (T_world_object, quaternion w, x, y, z), 3d_bounding_box.csv
// (the box in the object's frame: x/y/z min and max) and, optionally,
// object_instances_to_classes.json (uid -> class). Returns no entity when the scene has neither
// CSV file. Throws ParseError naming the file, line and field for: one file without the other,
// an object with a timestamp other than -1 (dynamic objects are refused: their box moves), a
// uid twice in a file, a box whose object has no pose or a pose without a box, a non-finite value,
// a quaternion that is not unit, an extent that is zero or negative, a corner beyond
// world_bound_m. Ordered by uid. An ATEK-EFM directory's objects come from its shards' EFM ground
// truth instead (AtekShards::entities).
std::vector<Entity> ReadEntities(const std::string& scene_dir, double world_bound_m);

// A user's own box, upright (turned by yaw about world z, the gravity axis of Aria's world frame):
// "cx,cy,cz,sx,sy,sz[,yaw_deg[,class]]", centre and full size in metres. User boxes take negative
// uids (-1, -2, ... in the order given) so that they never share an id with a scene's objects.
// Throws ConfigError naming `where` and the field for a bad number, a size <= 0 or a box beyond
// world_bound_m.
Entity ParseEntityBox(const std::string& text,
                      int64_t uid,
                      const std::string& where,
                      double world_bound_m);
// The same boxes from a YAML file: a list under "entities" of maps with centre: [x, y, z],
// size: [sx, sy, sz], optional yaw_deg and class. uids -1, -2, ... in file order. Throws ParseError
// naming the file, line and field.
std::vector<Entity> ReadEntityBoxesYaml(const std::string& path, double world_bound_m);

// How many entities of each class ("" for unnamed ones).
std::map<std::string, int> CountByClass(const std::vector<Entity>& entities);

}  // namespace nbv::aria
