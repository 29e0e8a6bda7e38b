# SPDX-License-Identifier: Apache-2.0
# The oracle core: candidates, rendering, exact Chamfer / RRI, binning, mesh preparation. It draws
# nothing, so it does not link viz/ or OpenCV.
nbv_add_library(oracle
  SOURCES candidate_generator.cc candidate_rules.cc depth_renderer.cc entity_labels.cc labels_json.cc mesh_crop.cc
          mesh_decimation.cc mesh_preparation.cc oracle_labeler.cc oracle_parameters.cc point_cloud_tree.cc
          rri_binning.cc rri_scorer.cc
  DEPS nbv_aria nbv_geometry nlohmann_json::nlohmann_json Threads::Threads)
# CGAL is private: only mesh_decimation.cc includes it.
target_link_libraries(nbv_oracle PRIVATE CGAL::CGAL)
# Eigen inside CGAL's Garland-Heckbert quadrics trips GCC 12's -Wmaybe-uninitialized.
set_source_files_properties(mesh_decimation.cc PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# job/: the labeling job of nbv_label: a scene's snippets labeled in order, with its optional outputs
# (--dump for outside tools, --figures drawn with viz/: PNGs and the 3D page) and, with
# candidates.pruning = points, the point map of mapping/ (a layer above the oracle).
nbv_add_library(oracle_job SOURCES job/label_dump.cc job/label_figures.cc job/label_job.cc job/label_viewer.cc
  DEPS nbv_mapping nbv_oracle nbv_point_cloud_io nbv_viz)

nbv_add_test(nbv_oracle_test
  SOURCES candidate_generator_test.cc depth_renderer_test.cc mesh_preparation_test.cc
          entity_labels_test.cc oracle_labeler_test.cc oracle_parameters_test.cc point_cloud_tree_test.cc rri_binning_test.cc
          rri_scorer_test.cc
  DEPS nbv_oracle nbv_synthetic_scene)

# nbv_label lives with the job it runs; it also links dataset/ (same layer) for --store.
nbv_add_executable(nbv_label SOURCES job/nbv_label_main.cc DEPS nbv_oracle_job nbv_dataset CLI11::CLI11)
