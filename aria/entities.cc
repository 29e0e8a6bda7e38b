// SPDX-License-Identifier: Apache-2.0
#include "aria/entities.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "aria/atek.h"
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
  if (IsAtekDirectory(scene_dir)) return ReadAtekShards(scene_dir, world_bound_m).entities;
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

namespace {

// An upright box from its parts; `fail(field, message)` throws.
template <typename Fail>
Entity UprightBox(const Eigen::Vector3d& centre,
                  const Eigen::Vector3d& size,
                  double yaw_deg,
                  const std::string& class_name,
                  int64_t uid,
                  double world_bound_m,
                  const Fail& fail) {
  if (!centre.allFinite()) fail("centre", "not finite");
  if (!size.allFinite() || !(size.array() > 0).all()) fail("size", "every size must be > 0");
  if (!std::isfinite(yaw_deg)) fail("yaw_deg", "not finite");
  Entity entity;
  entity.uid = uid;
  entity.class_name = class_name;
  entity.T_world_object = geometry::Rigid3d(
      Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ())),
      centre);
  entity.box_in_object = Eigen::AlignedBox3d(-size / 2, size / 2);
  for (const Eigen::Vector3d& corner : entity.WorldCorners()) {
    if (geometry::OutsideWorld(corner, world_bound_m))
      fail("centre", geometry::OutsideWorldMessage(corner.cwiseAbs().maxCoeff(), world_bound_m));
  }
  return entity;
}

}  // namespace

Entity ParseEntityBox(const std::string& text,
                      int64_t uid,
                      const std::string& where,
                      double world_bound_m) {
  const std::vector<std::string> parts = SplitList(text);
  auto fail = [&](const std::string& field, const std::string& message) {
    throw ConfigError(where + " '" + text + "': " + field + ": " + message);
  };
  if (parts.size() < 6 || parts.size() > 8)
    fail("box", "expected cx,cy,cz,sx,sy,sz[,yaw_deg[,class]]");
  const char* names[7] = {"cx", "cy", "cz", "sx", "sy", "sz", "yaw_deg"};
  double values[7] = {0, 0, 0, 0, 0, 0, 0};
  for (size_t i = 0; i < std::min<size_t>(parts.size(), 7); ++i) {
    const std::optional<double> value = ParseDouble(parts[i]);
    if (!value) fail(names[i], "'" + parts[i] + "' is not a number");
    values[i] = *value;
  }
  return UprightBox(Eigen::Vector3d(values[0], values[1], values[2]),
                    Eigen::Vector3d(values[3], values[4], values[5]),
                    values[6],
                    parts.size() == 8 ? parts[7] : "",
                    uid,
                    world_bound_m,
                    fail);
}

std::vector<Entity> ReadEntityBoxesYaml(const std::string& path, double world_bound_m) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ParseError(path, "cannot read the boxes file");
  } catch (const YAML::Exception& error) {
    throw ParseError(path, error.mark.line + 1, "yaml", error.msg);
  }
  const YAML::Node list = root.IsMap() ? root["entities"] : YAML::Node();
  if (!list || !list.IsSequence())
    throw ParseError(path, "expected a list of boxes under 'entities'");
  std::vector<Entity> entities;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node& box = list[i];
    const int64_t line = box.Mark().line + 1;
    const std::string field_prefix = "entities[" + std::to_string(i) + "].";
    auto fail = [&](const std::string& field, const std::string& message) {
      throw ParseError(path, line, field_prefix + field, message);
    };
    if (!box.IsMap()) fail("", "expected a map with centre and size");
    auto vector = [&](const char* name) {
      const YAML::Node node = box[name];
      if (!node || !node.IsSequence() || node.size() != 3) fail(name, "expected [x, y, z]");
      Eigen::Vector3d value;
      for (int k = 0; k < 3; ++k) {
        const std::optional<double> parsed =
            node[k].IsScalar() ? ParseDouble(node[k].Scalar()) : std::nullopt;
        if (!parsed) fail(name, "not a number");
        value[k] = *parsed;
      }
      return value;
    };
    double yaw_deg = 0;
    if (box["yaw_deg"]) {
      const std::optional<double> parsed =
          box["yaw_deg"].IsScalar() ? ParseDouble(box["yaw_deg"].Scalar()) : std::nullopt;
      if (!parsed) fail("yaw_deg", "not a number");
      yaw_deg = *parsed;
    }
    const std::string class_name =
        box["class"] && box["class"].IsScalar() ? box["class"].Scalar() : "";
    for (const auto& item : box) {
      const std::string key = item.first.Scalar();
      if (key != "centre" && key != "size" && key != "yaw_deg" && key != "class")
        fail(key, "unknown field (centre, size, yaw_deg, class)");
    }
    entities.push_back(UprightBox(vector("centre"),
                                  vector("size"),
                                  yaw_deg,
                                  class_name,
                                  -1 - static_cast<int64_t>(i),
                                  world_bound_m,
                                  fail));
  }
  return entities;
}

std::map<std::string, int> CountByClass(const std::vector<Entity>& entities) {
  std::map<std::string, int> counts;
  for (const Entity& entity : entities) ++counts[entity.class_name];
  return counts;
}

}  // namespace nbv::aria
