// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "aria/snippetizer.h"
#include "geometry/camera_model.h"
#include "geometry/triangle_mesh.h"
#include "oracle/oracle_labeler.h"

namespace nbv::oracle {

// "<s>" of the per-snippet file names of --figures and --dump: the snippet index, zero-padded.
std::string SnippetFileId(int snippet_index);

// The diagnostic pictures the paper uses to check conventions (Figs. 4, 8, 9, 11), per snippet
// <s> (zero-padded) in `directory`:
//  - topview_<s>.png: mesh plan, P_t, the reference rig, candidate centres and view directions
//    (kept candidates coloured from low RRI, blue, to high, red; rejected ones grey);
//  - depth_grid_<s>.png: depth renders of the first 12 candidates;
//  - depth_hist_<s>.png: depth histograms of the first 9 candidates;
//  - rri_<s>.png: per-candidate RRI bars, the best highlighted.
// (The 3D page view_<s>.html is the label job's: docs/viewer.md.)
void WriteLabelFigures(const std::string& directory,
                       const aria::Snippet& snippet,
                       const SnippetLabels& labels,
                       const geometry::TriangleMesh& mesh,
                       const geometry::CameraModel& camera);

}  // namespace nbv::oracle
