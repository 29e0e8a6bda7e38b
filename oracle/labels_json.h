// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "geometry/camera_model.h"
#include "oracle/oracle_labeler.h"

namespace nbv::oracle {

// One line of labels.jsonl (docs/oracle.md lists every field): ids, validity, reference poses,
// candidate camera, shared CD terms, shell counts by rejection reason, and per kept candidate its
// pose T_world_cam (4x4 row-major), shell index, validity, RRI and CD terms after. Contains no
// timings, so that the same inputs and config give the same bytes.
std::string SnippetLabelsJsonLine(const SnippetLabels& labels,
                                  const aria::Snippet& snippet,
                                  const geometry::CameraModel& camera);

// The wall-clock stage times of a snippet, as one JSON line (written beside the labels).
std::string SnippetTimesJsonLine(const SnippetLabels& labels);

}  // namespace nbv::oracle
