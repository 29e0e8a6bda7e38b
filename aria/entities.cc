// SPDX-License-Identifier: Apache-2.0
#include "aria/entities.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "geometry/rig_frames.h"
#include "util/csv_reader.h"
#include "util/errors.h"

namespace nbv::aria {
namespace {

namespace fs = std::filesystem;

constexpr char kPoses[] = "scene_objects.csv";
constexpr char kBoxes[] = "3d_bounding_box.csv";
constexpr char kClasses[] = "object_instances_to_classes.json";

// A uid and its static timestamp; refuses a dynamic object.
int64_t StaticUid(const CsvReader& csv, int uid_column, int timestamp_column) {
  const int64_t uid = csv.Int64(uid_column);
  if (csv.Int64(timestamp_column) != -1)
    csv.Fail(timestamp_column,
             "object " + std::to_string(uid) +
                 " is dynamic (timestamp is not -1); only static objects are read");
  return uid;
}

double Finite(const CsvReader& csv, int column) {
  const double value = csv.Double(column);
  if (!std::isfinite(value)) csv.Fail(column, "not a finite number");
  return value;
}

struct Box {
  Eigen::AlignedBox3d box;
  int64_t line = 0;
};

std::map<int64_t, Box> ReadBoxes(const std::string& path) {
  CsvReader csv(path);
  const int uid = csv.RequireColumn("object_uid"), timestamp = csv.RequireColumn("timestamp[ns]");
  const char* axes[3] = {"x", "y", "z"};
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = csv.RequireColumn(std::string("p_local_obj_") + axes[a] + "min[m]");
    hi[a] = csv.RequireColumn(std::string("p_local_obj_") + axes[a] + "max[m]");
  }
  std::map<int64_t, Box> boxes;
  while (csv.Next()) {
    const int64_t id = StaticUid(csv, uid, timestamp);
    Eigen::Vector3d min, max;
    for (int a = 0; a < 3; ++a) {
      min[a] = Finite(csv, lo[a]);
      max[a] = Finite(csv, hi[a]);
      if (!(max[a] > min[a])) csv.Fail(hi[a], "the box's extent is zero or negative");
    }
    if (!boxes.emplace(id, Box{Eigen::AlignedBox3d(min, max), csv.line_number()}).second)
      csv.Fail(uid, "object " + std::to_string(id) + " has a second box");
  }
  return boxes;
}

}  // namespace

std::vector<Eigen::Vector3d> Entity::WorldCorners() const {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d local(i & 1 ? box_in_object.max().x() : box_in_object.min().x(),
                                i & 2 ? box_in_object.max().y() : box_in_object.min().y(),
                                i & 4 ? box_in_object.max().z() : box_in_object.min().z());
    corners.push_back(T_world_object * local);
  }
  return corners;
}

std::vector<Entity> ReadEntities(const std::string& scene_dir, double world_bound_m) {
  const std::string poses_path = scene_dir + "/" + kPoses, boxes_path = scene_dir + "/" + kBoxes;
  const bool has_poses = fs::exists(poses_path), has_boxes = fs::exists(boxes_path);
  if (!has_poses && !has_boxes) return {};
  if (!has_poses) throw ParseError(poses_path, std::string("missing: ") + kBoxes + " needs it");
  if (!has_boxes) throw ParseError(boxes_path, std::string("missing: ") + kPoses + " needs it");

  std::map<int64_t, Box> boxes = ReadBoxes(boxes_path);
  std::map<std::string, std::string> classes;
  const std::string classes_path = scene_dir + "/" + kClasses;
  if (fs::exists(classes_path)) {
    std::ifstream in(classes_path);
    nlohmann::json json;
    try {
      in >> json;
    } catch (const nlohmann::json::exception& error) {
      throw ParseError(classes_path, std::string("not JSON: ") + error.what());
    }
    if (!json.is_object()) throw ParseError(classes_path, "not an object of uid -> class name");
    for (const auto& [uid, name] : json.items()) {
      if (!name.is_string()) throw ParseError(classes_path, 0, uid, "class name is not a string");
      classes[uid] = name.get<std::string>();
    }
  }

  CsvReader csv(poses_path);
  const int uid = csv.RequireColumn("object_uid"), timestamp = csv.RequireColumn("timestamp[ns]");
  int t[3], q[4];
  const char* t_names[3] = {"t_wo_x[m]", "t_wo_y[m]", "t_wo_z[m]"};
  const char* q_names[4] = {"q_wo_w", "q_wo_x", "q_wo_y", "q_wo_z"};
  for (int i = 0; i < 3; ++i) t[i] = csv.RequireColumn(t_names[i]);
  for (int i = 0; i < 4; ++i) q[i] = csv.RequireColumn(q_names[i]);
  std::map<int64_t, Entity> entities;
  while (csv.Next()) {
    const int64_t id = StaticUid(csv, uid, timestamp);
    if (entities.count(id) > 0)
      csv.Fail(uid, "object " + std::to_string(id) + " has a second pose");
    const auto box = boxes.find(id);
    if (box == boxes.end())
      csv.Fail(uid, "object " + std::to_string(id) + " has no box in " + kBoxes);
    Eigen::Vector3d translation;
    for (int i = 0; i < 3; ++i) translation[i] = Finite(csv, t[i]);
    const Eigen::Quaterniond rotation(
        Finite(csv, q[0]), Finite(csv, q[1]), Finite(csv, q[2]), Finite(csv, q[3]));
    if (std::abs(rotation.norm() - 1.0) > 1e-3) csv.Fail(q[0], "the quaternion is not unit");
    Entity entity;
    entity.uid = id;
    entity.T_world_object = geometry::Rigid3d(rotation.normalized(), translation);
    entity.box_in_object = box->second.box;
    const auto name = classes.find(std::to_string(id));
    if (name != classes.end()) entity.class_name = name->second;
    for (const Eigen::Vector3d& corner : entity.WorldCorners()) {
      if (geometry::OutsideWorld(corner, world_bound_m))
        csv.Fail(t[0],
                 "object " + std::to_string(id) + "'s box: " +
                     geometry::OutsideWorldMessage(corner.cwiseAbs().maxCoeff(), world_bound_m));
    }
    entities.emplace(id, entity);
    boxes.erase(box);
  }
  if (!boxes.empty()) {
    throw ParseError(
        boxes_path,
        boxes.begin()->second.line,
        "object_uid",
        "object " + std::to_string(boxes.begin()->first) + " has no pose in " + kPoses);
  }
  std::vector<Entity> out;
  for (auto& [id, entity] : entities) out.push_back(std::move(entity));
  return out;
}

std::map<std::string, int> CountByClass(const std::vector<Entity>& entities) {
  std::map<std::string, int> counts;
  for (const Entity& entity : entities) ++counts[entity.class_name];
  return counts;
}

}  // namespace nbv::aria
