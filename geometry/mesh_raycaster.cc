// SPDX-License-Identifier: Apache-2.0
#include "geometry/mesh_raycaster.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include "geometry/point_triangle.h"
#include "util/check.h"
#include "util/errors.h"

namespace nbv::geometry {
namespace {

// One Embree device per process, created on first use (it owns Embree's thread pool).
RTCDevice SharedDevice() {
  static RTCDevice device = [] {
    RTCDevice created =
        rtcNewDevice("threads=1");  // building is per mesh; queries use caller threads
    if (created == nullptr) throw SystemError("cannot create an Embree device");
    return created;
  }();
  return device;
}

struct PointQueryState {
  const TriangleMesh* mesh;
  const std::vector<int32_t>* face_subset;
  Eigen::Vector3d query;
  MeshRaycaster::ClosestPoint best;
  bool found = false;
};

bool ClosestPointCallback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<PointQueryState*>(args->userPtr);
  if (state->face_subset != nullptr && (*state->face_subset)[args->primID] < 0) return false;
  const TriangleMesh::Face& face = state->mesh->faces[args->primID];
  const Eigen::Vector3d point =
      ClosestPointOnTriangle(state->query,
                             state->mesh->vertices[face[0]].cast<double>(),
                             state->mesh->vertices[face[1]].cast<double>(),
                             state->mesh->vertices[face[2]].cast<double>());
  const double squared = (point - state->query).squaredNorm();
  // Ties go to the lower face id so the answer does not depend on the BVH's traversal order.
  if (!state->found || squared < state->best.squared_distance ||
      (squared == state->best.squared_distance && args->primID < state->best.face)) {
    state->found = true;
    state->best = {point, squared, args->primID};
    const float radius = static_cast<float>(std::sqrt(squared));
    // Shrink the search radius (rounded up so that equal-distance faces are still visited).
    if (radius < args->query->radius) {
      args->query->radius = std::nextafter(radius, std::numeric_limits<float>::infinity());
      return true;
    }
  }
  return false;
}

void FillRay(const Eigen::Vector3f& origin,
             const Eigen::Vector3f& direction,
             float t_near,
             float t_far,
             RTCRay* ray) {
  ray->org_x = origin.x();
  ray->org_y = origin.y();
  ray->org_z = origin.z();
  ray->dir_x = direction.x();
  ray->dir_y = direction.y();
  ray->dir_z = direction.z();
  ray->tnear = t_near;
  ray->tfar = t_far;
  ray->mask = 0xFFFFFFFFu;
  ray->flags = 0;
  ray->time = 0.0f;
}

}  // namespace

struct MeshRaycaster::Impl {
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
  }
};

MeshRaycaster::MeshRaycaster(const TriangleMesh& mesh)
    : mesh_(mesh), impl_(std::make_unique<Impl>()) {
  mesh.CheckIndices();
  RTCDevice device = SharedDevice();
  impl_->scene = rtcNewScene(device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  if (mesh.num_faces() > 0) {
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree reads vertices with 16-byte loads: a copy with one float of padding is safe, sharing
    // the 12-byte-stride array of the mesh would read past its end.
    float* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry,
                                                                  RTC_BUFFER_TYPE_VERTEX,
                                                                  0,
                                                                  RTC_FORMAT_FLOAT3,
                                                                  4 * sizeof(float),
                                                                  mesh.num_vertices()));
    for (size_t i = 0; i < mesh.num_vertices(); ++i) {
      vertices[4 * i + 0] = mesh.vertices[i].x();
      vertices[4 * i + 1] = mesh.vertices[i].y();
      vertices[4 * i + 2] = mesh.vertices[i].z();
      vertices[4 * i + 3] = 0.0f;
    }
    rtcSetSharedGeometryBuffer(geometry,
                               RTC_BUFFER_TYPE_INDEX,
                               0,
                               RTC_FORMAT_UINT3,
                               mesh.faces.data(),
                               0,
                               3 * sizeof(uint32_t),
                               mesh.num_faces());
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(impl_->scene, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(impl_->scene);
  const RTCError error = rtcGetDeviceError(device);
  NBV_CHECK(error == RTC_ERROR_NONE)
      << "Embree error " << static_cast<int>(error) << " while building the scene";
}

MeshRaycaster::~MeshRaycaster() = default;

// By the right-hand rule on the face's winding (Embree's Ng uses the opposite one).
Eigen::Vector3f MeshRaycaster::FaceNormal(uint32_t face) const {
  const TriangleMesh::Face& f = mesh_.faces[face];
  const Eigen::Vector3f& a = mesh_.vertices[f[0]];
  return (mesh_.vertices[f[1]] - a).cross(mesh_.vertices[f[2]] - a).normalized();
}

std::optional<MeshRaycaster::Hit> MeshRaycaster::Intersect(const Eigen::Vector3f& origin,
                                                           const Eigen::Vector3f& direction,
                                                           float t_near,
                                                           float t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit;
  FillRay(origin, direction, t_near, t_far, &rayhit.ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rayhit);
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  Hit hit;
  hit.distance = rayhit.ray.tfar;
  hit.face = rayhit.hit.primID;
  return hit;
}

void MeshRaycaster::IntersectFromOrigin(const Eigen::Vector3f& origin,
                                        const Eigen::Vector3f* directions,
                                        size_t count,
                                        float t_near,
                                        float t_far,
                                        Hit* hits) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (size_t start = 0; start < count; start += kPacketSize) {
    const size_t n = std::min<size_t>(kPacketSize, count - start);
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[kPacketSize];
    for (size_t k = 0; k < kPacketSize; ++k) {
      const bool active = k < n;
      valid[k] = active ? -1 : 0;
      const Eigen::Vector3f& d = directions[start + (active ? k : 0)];
      packet.ray.org_x[k] = origin.x();
      packet.ray.org_y[k] = origin.y();
      packet.ray.org_z[k] = origin.z();
      packet.ray.dir_x[k] = d.x();
      packet.ray.dir_y[k] = d.y();
      packet.ray.dir_z[k] = d.z();
      packet.ray.tnear[k] = t_near;
      packet.ray.tfar[k] = t_far;
      packet.ray.mask[k] = 0xFFFFFFFFu;
      packet.ray.flags[k] = 0;
      packet.ray.time[k] = 0.0f;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &context, &packet);
    for (size_t k = 0; k < n; ++k) {
      Hit& hit = hits[start + k];
      if (packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
        hit = Hit{std::numeric_limits<float>::infinity(), 0};
        continue;
      }
      hit.distance = packet.ray.tfar[k];
      hit.face = packet.hit.primID[k];
    }
  }
}

bool MeshRaycaster::Occluded(const Eigen::Vector3f& origin,
                             const Eigen::Vector3f& direction,
                             float t_near,
                             float t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  FillRay(origin, direction, t_near, t_far, &ray);
  rtcOccluded1(impl_->scene, &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

std::optional<MeshRaycaster::ClosestPoint> MeshRaycaster::Closest(
    const Eigen::Vector3d& p, double max_distance, const std::vector<int32_t>* face_subset) const {
  if (mesh_.num_faces() == 0) return std::nullopt;
  NBV_CHECK(face_subset == nullptr || face_subset->size() == mesh_.num_faces())
      << "face_subset must have one entry per face";
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0.0f;
  // Embree prunes boxes in float: pad the radius so that no triangle within max_distance is lost.
  query.radius = std::isfinite(max_distance)
                     ? static_cast<float>(max_distance * (1.0 + 1e-6) + 1e-6)
                     : std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  PointQueryState state{&mesh_, face_subset, p, {}, false};
  rtcPointQuery(impl_->scene, &query, &context, ClosestPointCallback, &state);
  if (!state.found || state.best.squared_distance > max_distance * max_distance)
    return std::nullopt;
  return state.best;
}

double MeshRaycaster::Distance(const Eigen::Vector3d& p) const {
  const std::optional<ClosestPoint> closest = Closest(p);
  return closest ? std::sqrt(closest->squared_distance) : std::numeric_limits<double>::infinity();
}

}  // namespace nbv::geometry
