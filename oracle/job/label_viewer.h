// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "aria/entities.h"
#include "aria/snippetizer.h"
#include "geometry/camera_model.h"
#include "geometry/triangle_mesh.h"
#include "oracle/oracle_labeler.h"
#include "viz/viewer_page.h"

namespace nbv::oracle {

// The mesh as the viewer draws it: the mesh itself up to max_faces, else decimated to about that.
geometry::TriangleMesh DisplayMesh(const geometry::TriangleMesh& mesh, size_t max_faces = 60000);

// An entity's box as the viewer draws it; `status` its label's, "" when unlabeled.
viz::ViewerEntity ViewerEntityOf(const aria::Entity& entity, const std::string& status = "");

// The viewer's data of a snippet (docs/viewer.md): `display_mesh`, P_t with inv_dist_std, the rig
// poses, the candidate camera and, with labels, the whole shell (kept candidates with their labels
// and, when the labels kept their renders, depth maps; rejected ones with the generator's reason)
// and the labeled entities with every kept candidate's RRI_e.
viz::ViewerData SnippetViewerData(const aria::Snippet& snippet,
                                  const SnippetLabels* labels,
                                  const geometry::TriangleMesh& display_mesh,
                                  const geometry::CameraModel& camera);

}  // namespace nbv::oracle
