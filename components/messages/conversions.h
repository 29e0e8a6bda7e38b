// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aria/entities.h"
#include "aria/snippetizer.h"
#include "components/runtime/message_storage.h"
#include "geometry/camera_model.h"
#include "geometry/triangle_mesh.h"
#include "nbv.h"  // idlc-generated C types
#include "oracle/candidate_generator.h"
#include "oracle/mesh_preparation.h"
#include "oracle/oracle_labeler.h"

namespace nbv::components {

// The one place where IDL messages and library types meet (outgoing messages in Outgoing, from
// components/runtime/message_storage.h).

// Poses on the wire: 7 doubles, quaternion w, x, y, z then translation, bit for bit.
inline constexpr int kPoseSize = 7;
void PoseTo7(const geometry::Rigid3d& pose, double* out);
geometry::Rigid3d PoseFrom7(const double* in);
// `mesh_sha256`: geometry::ContentSha256(mesh), computed once by the source ("" in a calibration:
// the scene has no mesh).
// `entities`: the scene's objects (aria::ReadEntities), none without object files.
std::unique_ptr<Outgoing<nbv_msgs_msg_dds__SceneCalibration_>> ToMessage(
    const std::string& scene_id,
    const geometry::CameraCalibration& rgb,
    const std::string& mesh_sha256,
    const std::vector<aria::Entity>& entities = {});
// The calibration's entities; throws ConfigError for lengths that disagree, a pose that is not
// finite with a unit quaternion, or a box that is not finite with a positive extent.
std::vector<aria::Entity> EntitiesFromMessage(const nbv_msgs_msg_dds__SceneCalibration_& msg);
// nbv/focus: one scene's focus.
std::unique_ptr<Outgoing<nbv_msgs_msg_dds__Focus_>> ToMessage(const std::string& scene_id,
                                                              const aria::EntityFocus& focus);
// Throws ConfigError for anything but exactly one entity as EntitiesFromMessage reads it, an
// entity weight that is not finite and > 0 or a scene weight that is not finite and >= 0.
aria::EntityFocus FocusFromMessage(const nbv_msgs_msg_dds__Focus_& msg);
std::unique_ptr<Outgoing<nbv_msgs_msg_dds__SceneMesh_>> ToMessage(
    const std::string& scene_id,
    const geometry::TriangleMesh& mesh,
    const std::string& mesh_sha256);
geometry::TriangleMesh MeshFromMessage(const nbv_msgs_msg_dds__SceneMesh_& msg);
// The scene's mesh prepared (decimated, cached) as the offline labeler prepares it.
std::unique_ptr<geometry::TriangleMesh> PreparedMeshFromMessage(
    const nbv_msgs_msg_dds__SceneMesh_& msg, const oracle::MeshOptions& options);
geometry::CameraCalibration CalibrationFromMessage(const nbv_msgs_msg_dds__Calibration_& msg);

std::unique_ptr<Outgoing<nbv_msgs_msg_dds__Snippet_>> ToMessage(const aria::Snippet& snippet);
aria::Snippet FromMessage(const nbv_msgs_msg_dds__Snippet_& msg);

std::unique_ptr<Outgoing<nbv_msgs_msg_dds__CandidateSet_>> ToMessage(
    const std::string& scene_id,
    int snippet_id,
    const oracle::CandidateSet& set,
    const std::string& config_sha256);
oracle::CandidateSet FromMessage(const nbv_msgs_msg_dds__CandidateSet_& msg);

// Labels travel without the renders and the candidate set (on its own topic).
std::unique_ptr<Outgoing<nbv_msgs_msg_dds__OracleLabels_>> ToMessage(
    const oracle::SnippetLabels& labels, const geometry::CameraModel& camera);
// Rebuilds SnippetLabels from a labels message; the candidates' shell indices and poses, and the
// candidate set itself, come from the CandidateSet they were computed for (AttachCandidates), which
// may arrive later.
oracle::SnippetLabels FromMessage(const nbv_msgs_msg_dds__OracleLabels_& msg);
// Throws ConfigError if the set does not match the labels (fewer kept candidates, a kept index
// outside the shell).
void AttachCandidates(const oracle::CandidateSet& set, oracle::SnippetLabels* labels);
geometry::CameraModel CameraFromMessage(const nbv_msgs_msg_dds__CameraModel_& msg);

}  // namespace nbv::components
