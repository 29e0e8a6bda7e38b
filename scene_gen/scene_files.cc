// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/scene_files.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "util/atomic_file.h"

namespace nbv::scene_gen {
namespace {

// printf into a std::string.
template <typename... Args>
void Append(std::string* out, const char* format, Args... args) {
  char buffer[512];
  const int n = std::snprintf(buffer, sizeof(buffer), format, args...);
  out->append(buffer, static_cast<size_t>(n));
}

// Quaternion with w >= 0, so that the stored sign does not depend on how it was computed.
Eigen::Quaterniond Canonical(const Eigen::Quaterniond& q) {
  return q.w() < 0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

}  // namespace

void WriteTrajectoryCsv(const std::string& path, const std::vector<DeviceFrame>& frames) {
  std::string out =
      "graph_uid,tracking_timestamp_us,utc_timestamp_ns,tx_world_device,ty_world_device,tz_world_"
      "device,"
      "qx_world_device,qy_world_device,qz_world_device,qw_world_device\n";
  for (const DeviceFrame& frame : frames) {
    const Eigen::Vector3d& t = frame.T_world_device.translation;
    const Eigen::Quaterniond q = Canonical(frame.T_world_device.rotation);
    Append(&out,
           "simulated,%" PRId64 ",-1,%.9f,%.9f,%.9f,%.11f,%.11f,%.11f,%.11f\n",
           frame.timestamp_us,
           t.x(),
           t.y(),
           t.z(),
           q.x(),
           q.y(),
           q.z(),
           q.w());
  }
  WriteFileAtomically(path, out);
}

void WriteSemidensePointsCsv(const std::string& path,
                             const std::vector<aria::SemidensePoint>& points) {
  std::string out = "uid,graph_uid,px_world,py_world,pz_world,inv_dist_std,dist_std\n";
  for (const aria::SemidensePoint& p : points) {
    Append(&out,
           "%" PRIu64 ",simulated,%.6f,%.6f,%.6f,%.7f,%.7f\n",
           p.uid,
           p.p_world.x(),
           p.p_world.y(),
           p.p_world.z(),
           p.inv_dist_std,
           p.dist_std);
  }
  WriteFileAtomically(path, out, /*gzip=*/true);
}

void WriteObservationsCsv(const std::string& path, const aria::Observations& observations) {
  std::string out = "uid,frame_tracking_timestamp_us,camera_serial,u,v\n";
  for (const aria::Observations::Row& row : observations.rows) {
    Append(&out,
           "%" PRIu64 ",%" PRId64 ",%s,%.3f,%.3f\n",
           row.uid,
           row.timestamp_us,
           observations.camera_serials[row.camera].c_str(),
           row.u,
           row.v);
  }
  WriteFileAtomically(path, out, /*gzip=*/true);
}

void WriteObjectFiles(const std::string& directory, const std::vector<SceneObject>& objects) {
  std::string poses =
      "object_uid,timestamp[ns],t_wo_x[m],t_wo_y[m],t_wo_z[m],q_wo_w,q_wo_x,q_wo_y,q_wo_z\n";
  std::string boxes =
      "object_uid,timestamp[ns],p_local_obj_xmin[m],p_local_obj_xmax[m],p_local_obj_ymin[m],p_"
      "local_obj_ymax[m],"
      "p_local_obj_zmin[m],p_local_obj_zmax[m]\n";
  nlohmann::json classes = nlohmann::json::object();
  for (const SceneObject& object : objects) {
    const Eigen::Vector3d& t = object.T_world_object.translation;
    const Eigen::Quaterniond q = Canonical(object.T_world_object.rotation);
    Append(&poses,
           "%d,-1,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f,%.9f\n",
           object.uid,
           t.x(),
           t.y(),
           t.z(),
           q.w(),
           q.x(),
           q.y(),
           q.z());
    const Eigen::AlignedBox3d& b = object.box_in_object;
    Append(&boxes,
           "%d,-1,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
           object.uid,
           b.min().x(),
           b.max().x(),
           b.min().y(),
           b.max().y(),
           b.min().z(),
           b.max().z());
    classes[std::to_string(object.uid)] = object.class_name;
  }
  WriteFileAtomically(directory + "/scene_objects.csv", poses);
  WriteFileAtomically(directory + "/3d_bounding_box.csv", boxes);
  WriteFileAtomically(directory + "/object_instances_to_classes.json", classes.dump(1) + "\n");
}

void WriteSceneLanguage(const std::string& path, const FloorPlan& plan) {
  std::string out;
  for (const Wall& wall : plan.walls) {
    Append(&out,
           "make_wall, id=%d, a_x=%.3f, a_y=%.3f, a_z=0.0, b_x=%.3f, b_y=%.3f, b_z=0.0, "
           "height=%.3f, thickness=%.3f\n",
           wall.id,
           wall.a.x(),
           wall.a.y(),
           wall.b.x(),
           wall.b.y(),
           plan.wall_height_m,
           plan.wall_thickness_m);
  }
  for (const Wall& wall : plan.walls) {
    for (const Opening& opening : wall.openings) {
      const Eigen::Vector2d centre =
          wall.a + wall.direction() * (0.5 * (opening.s_min + opening.s_max));
      Append(&out,
             "%s, id=%d, wall0_id=%d, wall1_id=-1, position_x=%.3f, position_y=%.3f, "
             "position_z=%.3f, width=%.3f, height=%.3f\n",
             opening.kind == Opening::Kind::kDoor ? "make_door" : "make_window",
             opening.id,
             wall.id,
             centre.x(),
             centre.y(),
             0.5 * (opening.z_min + opening.z_max),
             opening.s_max - opening.s_min,
             opening.z_max - opening.z_min);
    }
  }
  WriteFileAtomically(path, out);
}

}  // namespace nbv::scene_gen
