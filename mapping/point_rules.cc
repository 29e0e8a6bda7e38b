// SPDX-License-Identifier: Apache-2.0
#include "mapping/point_rules.h"

#include <cmath>
#include <memory>

namespace nbv::mapping {

namespace {

using oracle::RejectionReason;

class FloorCeilingRule : public oracle::CandidateRule {
 public:
  FloorCeilingRule(const PointMap& map, double margin) : map_(map), margin_(margin) {}
  RejectionReason reason() const override { return RejectionReason::kOutsideFloorCeiling; }
  bool Accept(const geometry::Rigid3d& T_world_cam, const Eigen::Vector3d&) const override {
    const auto floor_ceiling = map_.FloorAndCeiling();
    if (!floor_ceiling) return false;
    const double height = T_world_cam.translation.dot(map_.up());
    return height >= floor_ceiling->first + margin_ && height <= floor_ceiling->second - margin_;
  }

 private:
  const PointMap& map_;
  double margin_;
};

class ObservedFreeRule : public oracle::CandidateRule {
 public:
  ObservedFreeRule(const PointMap& map, double path_margin)
      : map_(map), path_margin_(path_margin) {}
  RejectionReason reason() const override { return RejectionReason::kUnobservedSpace; }
  bool Accept(const geometry::Rigid3d& T_world_cam, const Eigen::Vector3d&) const override {
    const Eigen::Vector3d& centre = T_world_cam.translation;
    return map_.At(centre) == Occupancy::kFree ||
           map_.SquaredDistanceToPath(centre) <= path_margin_ * path_margin_;
  }

 private:
  const PointMap& map_;
  double path_margin_;
};

class PointClearanceRule : public oracle::CandidateRule {
 public:
  PointClearanceRule(const PointMap& map, double clearance) : map_(map), clearance_(clearance) {}
  RejectionReason reason() const override { return RejectionReason::kTooCloseToPoints; }
  bool Accept(const geometry::Rigid3d& T_world_cam, const Eigen::Vector3d&) const override {
    const Eigen::Vector3d& centre = T_world_cam.translation;
    const double squared = clearance_ * clearance_;
    return map_.SquaredDistanceToPoints(centre, centre, squared) >= squared &&
           !map_.OccupiedNear(centre, clearance_);
  }

 private:
  const PointMap& map_;
  double clearance_;
};

class PointPathRule : public oracle::CandidateRule {
 public:
  PointPathRule(const PointMap& map, double clearance) : map_(map), clearance_(clearance) {}
  RejectionReason reason() const override { return RejectionReason::kPathCollision; }
  bool Accept(const geometry::Rigid3d& T_world_cam,
              const Eigen::Vector3d& reference) const override {
    const Eigen::Vector3d& centre = T_world_cam.translation;
    const double squared = clearance_ * clearance_;
    return map_.SquaredDistanceToPoints(reference, centre, squared) >= squared &&
           !map_.SegmentCrossesOccupied(reference, centre);
  }

 private:
  const PointMap& map_;
  double clearance_;
};

class FacingSurfaceRule : public oracle::CandidateRule {
 public:
  FacingSurfaceRule(const PointMap& map, double min_distance, double half_angle_deg)
      : map_(map), min_distance_(min_distance), half_angle_rad_(half_angle_deg * M_PI / 180.0) {}
  RejectionReason reason() const override { return RejectionReason::kFacingSurface; }
  bool Accept(const geometry::Rigid3d& T_world_cam, const Eigen::Vector3d&) const override {
    const Eigen::Vector3d forward = T_world_cam.RotationMatrix().col(2);  // RDF: +z looks ahead
    return !map_.PointInCone(T_world_cam.translation, forward, half_angle_rad_, min_distance_);
  }

 private:
  const PointMap& map_;
  double min_distance_, half_angle_rad_;
};

}  // namespace

oracle::CandidateRules PointRules(const PointMap& map,
                                  const Eigen::AlignedBox3d& occupancy_bounds,
                                  const oracle::CandidateOptions& candidates) {
  const oracle::PointPruningOptions& options = candidates.points;
  oracle::CandidateRules rules;
  // The extent of the map's points too: a snippet that sees one wall of a doorway (or, revisiting
  // a room, few new points) has bounds too thin for any shell, while the room it stands in is
  // mapped.
  if (candidates.ensure_free_space)
    rules.push_back(
        std::make_unique<oracle::FreeSpaceRule>(occupancy_bounds.merged(map.PointBounds())));
  rules.push_back(std::make_unique<FloorCeilingRule>(map, options.floor_margin_m));
  rules.push_back(std::make_unique<ObservedFreeRule>(map, options.path_margin_m));
  rules.push_back(std::make_unique<PointClearanceRule>(map, options.min_clearance_m));
  rules.push_back(std::make_unique<PointPathRule>(map, options.path_clearance_m));
  rules.push_back(std::make_unique<FacingSurfaceRule>(
      map, options.min_view_distance_m, options.view_cone_half_angle_deg));
  return rules;
}

oracle::CandidateSet GeneratePointPrunedCandidates(PointMap* map,
                                                   const aria::Snippet& snippet,
                                                   const oracle::CandidateOptions& options) {
  map->Insert(snippet);
  return oracle::GenerateSnippetCandidates(
      snippet, PointRules(*map, snippet.occupancy_bounds, options), options);
}

RecordingPointPruning::RecordingPointPruning(const oracle::CandidateOptions& options,
                                             bool keep_walk_maps)
    : options_(options), keep_walk_maps_(keep_walk_maps), recording_(options.points) {}

oracle::CandidateSet RecordingPointPruning::Candidates(const aria::Snippet& snippet) {
  if (snippet.episode_step == 0) {
    if (keep_walk_maps_) {
      before_.erase(snippet.index);
      before_.emplace(snippet.index, recording_);
    }
    return GeneratePointPrunedCandidates(&recording_, snippet, options_);
  }
  const auto walk = keep_walk_maps_ ? before_.find(snippet.episode_start) : before_.end();
  PointMap map = walk != before_.end() ? walk->second : PointMap(options_.points);
  return GeneratePointPrunedCandidates(&map, snippet, options_);
}

}  // namespace nbv::mapping
