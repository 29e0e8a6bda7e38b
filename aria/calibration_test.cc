// SPDX-License-Identifier: Apache-2.0
#include "aria/calibration.h"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>

#include "tests/support/temp_dir.h"
#include "util/errors.h"

namespace nbv::aria {
namespace {

using testing::TempDir;
using testing::WriteText;

// Fisheye624 written out from its formula (FisheyeRadTanThinPrism: KB3 radial, tangential, thin
// prism; ../shared/reference/aria_formats.md 4.3), apart from geometry::CameraModel's code.
Eigen::Vector2d PlainFisheye624(
    const std::array<double, geometry::CameraModel::kFisheye624NumParams>& p,
    const Eigen::Vector3d& point) {
  const double f = p[0], cu = p[1], cv = p[2];
  const double a = point.x() / point.z(), b = point.y() / point.z();
  const double r = std::sqrt(a * a + b * b), theta = std::atan(r);
  double theta_d = theta, power = theta;
  for (int i = 0; i < 6; ++i) {
    power *= theta * theta;
    theta_d += p[3 + i] * power;
  }
  const double scale = r < 1e-12 ? 1.0 : theta_d / r;
  const double xr = scale * a, yr = scale * b, rd2 = xr * xr + yr * yr;
  const double p0 = p[9], p1 = p[10], s0 = p[11], s1 = p[12], s2 = p[13], s3 = p[14];
  const double ud = xr + (2 * xr * xr + rd2) * p0 + 2 * xr * yr * p1 + s0 * rd2 + s1 * rd2 * rd2;
  const double vd = yr + (2 * yr * yr + rd2) * p1 + 2 * xr * yr * p0 + s2 * rd2 + s3 * rd2 * rd2;
  return {f * ud + cu, f * vd + cv};
}

// The vectors are those of ../shared/reference/aria_formats.md 4.3, where projectaria_tools' own
// C++ Fisheye624 gives the same values to every printed digit; the plain formula above checks
// them independently of the model's implementation.
TEST_CASE("ASE RGB calibration: published Fisheye624 test vectors", "[aria]") {
  const geometry::CameraModel camera = AseRgbCalibration().model;
  REQUIRE(camera.num_params() == 15);
  for (const Eigen::Vector3d& point : {Eigen::Vector3d(0.1, -0.2, 1.0),
                                       Eigen::Vector3d(0.5, 0.3, 0.8),
                                       Eigen::Vector3d(-0.7, 0.4, 0.6)}) {
    const Eigen::Vector2d plain = PlainFisheye624(camera.params(), point);
    const Eigen::Vector2d model = camera.ProjectUnchecked(point);
    CHECK(model.x() == Approx(plain.x()).margin(1e-9));
    CHECK(model.y() == Approx(plain.y()).margin(1e-9));
  }
  CHECK(PlainFisheye624(camera.params(), {0.1, -0.2, 1.0}).x() == Approx(387.465509).margin(1e-6));
  const Eigen::Vector2d a = camera.ProjectUnchecked(Eigen::Vector3d(0.1, -0.2, 1.0));
  CHECK(a.x() == Approx(387.465509).margin(1e-6));
  CHECK(a.y() == Approx(289.600546).margin(1e-6));
  const Eigen::Vector2d b = camera.ProjectUnchecked(Eigen::Vector3d(0.5, 0.3, 0.8));
  CHECK(b.x() == Approx(536.153582).margin(1e-6));
  CHECK(b.y() == Approx(456.176005).margin(1e-6));
  const Eigen::Vector2d c = camera.ProjectUnchecked(Eigen::Vector3d(0.0, 0.0, 1.0));
  CHECK(c.x() == camera.cx());
  CHECK(c.y() == camera.cy());
  const Eigen::Vector3d ray = camera.Unproject(Eigen::Vector2d(100, 200));
  CHECK(ray.x() == Approx(-0.99671047).margin(1e-8));
  CHECK(ray.y() == Approx(-0.57624795).margin(1e-8));
  CHECK(ray.z() == 1.0);
  CHECK(camera.valid_radius_px() == 353.75);
  // 1408 px variant: f x 2, c' = 2 (c + 0.5) - 0.5.
  const geometry::CameraModel large = camera.Rescale(2.0);
  CHECK(large.width() == 1408);
  CHECK(large.fx() == Approx(2 * 297.6375381033778));
  CHECK(large.cx() == Approx(2 * (357.6599197217746 + 0.5) - 0.5));
}

TEST_CASE("calibration.json: write/read round trip", "[aria]") {
  TempDir dir;
  geometry::CameraCalibration pinhole;
  pinhole.label = "camera-test";
  pinhole.serial_number = "42";
  pinhole.model = geometry::CameraModel::Pinhole(50, 51, 60, 59, 120, 118);
  pinhole.T_device_camera =
      geometry::Rigid3d(Eigen::Quaterniond(0.9, 0.1, 0.2, 0.3), Eigen::Vector3d(1, 2, 3));
  const std::vector<geometry::CameraCalibration> cameras = {AseRgbCalibration(), pinhole};
  WriteText(dir.File("calibration.json"), CalibrationJson(cameras));
  const std::vector<geometry::CameraCalibration> read =
      ReadCalibrationJson(dir.File("calibration.json"));
  REQUIRE(read.size() == 2);
  for (size_t i = 0; i < 2; ++i) {
    CHECK(read[i].label == cameras[i].label);
    CHECK(read[i].serial_number == cameras[i].serial_number);
    CHECK(read[i].model.type() == cameras[i].model.type());
    CHECK(read[i].model.params() == cameras[i].model.params());
    CHECK(read[i].model.width() == cameras[i].model.width());
    CHECK(read[i].model.valid_radius_px() == cameras[i].model.valid_radius_px());
    CHECK((read[i].T_device_camera.ToMatrix() - cameras[i].T_device_camera.ToMatrix()).norm() <
          1e-12);
  }
}

TEST_CASE("online_calibration.jsonl: Python-style JSON, Gen1 defaults, [w,[x,y,z]]", "[aria]") {
  TempDir dir;
  WriteText(
      dir.File("online_calibration.jsonl"),
      "\n{'ImageSizes': [[640, 480], [1408, 1408]], 'CameraCalibrations': ["
      "{'Label': 'camera-slam-left', 'SerialNumber': 'abc', 'Calibrated': True, 'Projection': "
      "{'Name': "
      "'FisheyeRadTanThinPrism', 'Params': [241.0, 319.5, 239.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, "
      "0]}, "
      "'T_Device_Camera': {'Translation': [0, 0, 0], 'UnitQuaternion': [0.0, [0.0, 0.0, 1.0]]}},"
      "{'Label': 'camera-rgb', 'Projection': {'Name': 'FisheyeRadTanThinPrism', 'Params': [610, "
      "703.5, "
      "703.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}, 'T_Device_Camera': {'Translation': [0, 0, 0], "
      "'UnitQuaternion': [1, [0, 0, 0]]}}]}\n");
  const auto cameras = ReadOnlineCalibrationJsonl(dir.File("online_calibration.jsonl"));
  REQUIRE(cameras.size() == 2);
  CHECK(cameras[0].serial_number == "abc");
  CHECK(cameras[0].model.width() == 640);
  CHECK(cameras[0].model.max_solid_angle_rad() == 1.4);
  CHECK(cameras[0].model.valid_radius_px() == 330.0);
  // w = 0, z = 1: 180 deg about z.
  CHECK((cameras[0].T_device_camera * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitX()).norm() <
        1e-12);
  CHECK(cameras[1].model.width() == 1408);
  CHECK(cameras[1].model.valid_radius_px() == Approx(1415.0 * 1408 / 2880));
}

TEST_CASE("calibration readers: errors name the file and field", "[aria]") {
  TempDir dir;
  WriteText(dir.File("bad.json"),
            "{\"CameraCalibrations\": [{\"Label\": \"x\", \"Projection\": {\"Name\": "
            "\"FisheyeRadTanThinPrism\", \"Params\": [1, 2]}, \"ImageSize\": [10, 10]}]}");
  CHECK_THROWS_WITH(
      ReadCalibrationJson(dir.File("bad.json")),
      Catch::Contains("bad.json") && Catch::Contains("CameraCalibrations[0].Projection.Params"));
  WriteText(dir.File("broken.jsonl"), "{not json\n");
  CHECK_THROWS_WITH(ReadOnlineCalibrationJsonl(dir.File("broken.jsonl")),
                    Catch::Contains("broken.jsonl:1") && Catch::Contains("invalid JSON"));
  WriteText(dir.File("nosize.json"),
            "{\"CameraCalibrations\": [{\"Label\": \"x\", \"Projection\": {\"Name\": "
            "\"Pinhole\", \"Params\": [1, 1, 0, 0]}}]}");
  CHECK_THROWS_WITH(ReadCalibrationJson(dir.File("nosize.json")), Catch::Contains("ImageSize"));
  // A zero quaternion and a camera the model refuses name the file and field, not our sources.
  const std::string pose =
      "\"T_Device_Camera\": {\"Translation\": [0, 0, 0], \"UnitQuaternion\": [0, [0, 0, 0]]}";
  WriteText(dir.File("zero_q.json"),
            "{\"CameraCalibrations\": [{\"Label\": \"x\", \"Projection\": {\"Name\": "
            "\"Pinhole\", \"Params\": [1, 1, 0, 0]}, \"ImageSize\": [10, 10], " +
                pose + "}]}");
  CHECK_THROWS_WITH(ReadCalibrationJson(dir.File("zero_q.json")),
                    Catch::Contains("zero_q.json") &&
                        Catch::Contains("T_Device_Camera.UnitQuaternion") &&
                        Catch::Contains("zero quaternion"));
  WriteText(dir.File("focal.json"),
            "{\"CameraCalibrations\": [{\"Label\": \"x\", \"Projection\": {\"Name\": "
            "\"Pinhole\", \"Params\": [-1, 1, 0, 0]}, \"ImageSize\": [10, 10]}]}");
  CHECK_THROWS_WITH(ReadCalibrationJson(dir.File("focal.json")),
                    Catch::Contains("focal.json") && Catch::Contains("Projection") &&
                        !Catch::Contains("camera_model.cc"));
}

}  // namespace
}  // namespace nbv::aria
