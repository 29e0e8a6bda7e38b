// SPDX-License-Identifier: Apache-2.0
#include "tests/support/aria_fixtures.h"

#include <filesystem>
#include <sstream>

#include "geometry/ply_io.h"
#include "tests/support/temp_dir.h"

namespace nbv::testing {
namespace {

// Raw Aria device looking along +Y: x = -Z (down), y = -X (left), z = +Y. As a quaternion
// (x, y, z, w) this is the rotation matrix [[0,-1,0],[0,0,1],[-1,0,0]].
constexpr char kDeviceQuaternionXyzw[] = "-0.5,0.5,0.5,0.5";

std::string Position(int frame) {
  std::ostringstream out;
  out << 0.5 + 0.1 * frame << ",1.0,1.6";
  return out.str();
}

std::string PointRow(int i, int num_points, bool with_count) {
  const int source = i == num_points - 1 ? 0 : i;  // the last point duplicates the first
  std::ostringstream out;
  out << 1000 + i << ",graph0," << 0.25 * (source % 20) << ",3.0," << 0.5 + 0.1 * (source / 20)
      << "," << 0.001 * (1 + i % 5) << "," << 0.01 * (1 + i % 3);
  if (with_count) out << "," << 2;
  return out.str() + "\n";
}

std::string ObservationRows(int i, int num_frames, int64_t frame_period_us) {
  std::ostringstream out;
  for (int k = 0; k < 2; ++k) {
    const int frame = (i + k) % num_frames;
    out << 1000 + i << "," << frame * frame_period_us << ","
        << (k == 0 ? "slam-left-0001" : "slam-right-0002") << ",320.5,240.25\n";
  }
  return out.str();
}

void WriteBoxMesh(const std::string& path) {
  geometry::TriangleMesh mesh;
  for (int corner = 0; corner < 8; ++corner) {
    mesh.vertices.emplace_back(
        corner & 1 ? 8.0f : -1.0f, corner & 2 ? 3.0f : -3.0f, corner & 4 ? 3.0f : 0.0f);
  }
  const uint32_t quads[6][4] = {
      {0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads) {
    mesh.faces.push_back({q[0], q[1], q[2]});
    mesh.faces.push_back({q[0], q[2], q[3]});
  }
  geometry::WritePly(path, mesh);
}

}  // namespace

void WriteAseFixture(const std::string& dir, const FixtureOptions& options) {
  std::filesystem::create_directories(dir);
  std::string trajectory =
      "graph_uid,tracking_timestamp_us,utc_timestamp_ns,tx_world_device,ty_world_device,tz_world_"
      "device,"
      "qx_world_device,qy_world_device,qz_world_device,qw_world_device\n";
  for (int f = 0; f < options.num_frames; ++f) {
    trajectory += "simulated," + std::to_string(f * 100000) + ",-1," + Position(f) + "," +
                  kDeviceQuaternionXyzw + "\n";
  }
  WriteText(dir + "/trajectory.csv", trajectory);
  std::string points = "uid,graph_uid,px_world,py_world,pz_world,inv_dist_std,dist_std\n";
  for (int i = 0; i < options.num_points; ++i) points += PointRow(i, options.num_points, false);
  WriteText(dir + "/semidense_points.csv.gz", points);
  if (options.with_observations) {
    std::string observations = "uid,frame_tracking_timestamp_us,camera_serial,u,v\n";
    for (int i = 0; i < options.num_points; ++i)
      observations += ObservationRows(i, options.num_frames, 100000);
    WriteText(dir + "/semidense_observations.csv.gz", observations);
  }
  if (options.with_mesh) {
    WriteBoxMesh(dir + "/scene_ply_" + std::filesystem::path(dir).filename().string() + ".ply");
  }
}

void WriteMpsFixture(const std::string& dir, const FixtureOptions& options) {
  const std::string slam = dir + "/slam";
  std::filesystem::create_directories(slam);
  std::string trajectory =
      "graph_uid,tracking_timestamp_us,utc_timestamp_ns,tx_world_device,ty_world_device,tz_world_"
      "device,"
      "qx_world_device,qy_world_device,qz_world_device,qw_world_device,device_linear_velocity_x_"
      "device,"
      "device_linear_velocity_y_device,device_linear_velocity_z_device,angular_velocity_x_device,"
      "angular_velocity_y_device,angular_velocity_z_device,gravity_x_world,gravity_y_world,gravity_"
      "z_world,"
      "quality_score,geo_available,tx_ecef_device\n";
  const int rows = (options.num_frames - 1) * 100 + 1;  // 1 kHz over the same duration
  for (int r = 0; r < rows; ++r) {
    std::ostringstream position;
    position << 0.5 + 0.001 * r << ",1.0,1.6";
    trajectory += "graph0," + std::to_string(r * 1000) + ",-1," + position.str() + "," +
                  kDeviceQuaternionXyzw + ",,,,,,,0.0,0.0,-9.81,1.0,0,0\n";
  }
  WriteText(slam + "/closed_loop_trajectory.csv", trajectory);
  std::string points =
      "uid,graph_uid,px_world,py_world,pz_world,inv_dist_std,dist_std,num_observations\n";
  for (int i = 0; i < options.num_points; ++i) points += PointRow(i, options.num_points, true);
  WriteText(slam + "/global_points.csv.gz", points);
  if (options.with_observations) {
    std::string observations = "uid,frame_tracking_timestamp_us,camera_serial,u,v\n";
    for (int i = 0; i < options.num_points; ++i)
      observations += ObservationRows(i, options.num_frames, 100000);
    WriteText(slam + "/semidense_observations.csv.gz", observations);
  }
  const std::string camera_template =
      "{'Label': '%s', 'SerialNumber': '%s', 'Calibrated': True, 'Projection': {'Name': "
      "'FisheyeRadTanThinPrism', 'Description': 'see FisheyeRadTanThinPrism.h', 'Params': [241.0, "
      "319.5, "
      "239.5, 0.39, -0.31, -0.25, 1.3, -1.6, 0.62, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}, "
      "'T_Device_Camera': "
      "{'Translation': [0.0, %s, 0.0], 'UnitQuaternion': [1.0, [0.0, 0.0, 0.0]]}}";
  auto camera = [&](const char* label, const char* serial, const char* y) {
    char buffer[1024];
    std::snprintf(buffer, sizeof(buffer), camera_template.c_str(), label, serial, y);
    return std::string(buffer);
  };
  WriteText(slam + "/online_calibration.jsonl",
            "{'tracking_timestamp_us': 0, 'utc_timestamp_ns': -1, 'ImuCalibrations': [], "
            "'CameraCalibrations': [" +
                camera("camera-slam-left", "slam-left-0001", "0.0") + ", " +
                camera("camera-slam-right", "slam-right-0002", "-0.1") + ", " +
                camera("camera-rgb", "rgb-0003", "0.0") + "]}\n");
}

}  // namespace nbv::testing
