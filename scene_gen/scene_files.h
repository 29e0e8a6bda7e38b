// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "aria/semidense.h"
#include "scene_gen/floor_plan.h"
#include "scene_gen/furniture.h"
#include "scene_gen/slam_simulator.h"

namespace nbv::scene_gen {

// Writers for the ASE / ADT files of a generated scene (formats in docs/file_formats.md). Each
// writes atomically and formats numbers with fixed precision, so output bytes are deterministic.
void WriteTrajectoryCsv(const std::string& path, const std::vector<DeviceFrame>& frames);
void WriteSemidensePointsCsv(const std::string& path,
                             const std::vector<aria::SemidensePoint>& points);
void WriteObservationsCsv(const std::string& path, const aria::Observations& observations);
// scene_objects.csv, 3d_bounding_box.csv and object_instances_to_classes.json into directory.
void WriteObjectFiles(const std::string& directory, const std::vector<SceneObject>& objects);
// ase_scene_language.txt: make_wall / make_door / make_window commands.
void WriteSceneLanguage(const std::string& path, const FloorPlan& plan);

}  // namespace nbv::scene_gen
