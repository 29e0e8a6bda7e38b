// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "aria/scene.h"
#include "oracle/mesh_preparation.h"
#include "oracle/oracle_labeler.h"
#include "util/parameters.h"

namespace nbv::oracle {

// Registers every field of the oracle's options (mesh.*, candidates.*, render.*, scoring.*,
// entities.*, num_threads) with its default taken from the structs; shared by nbv_label and the
// mesh_oracle and candidate_generator components, so parameters are declared once.
void RegisterParameters(OracleOptions* oracle, MeshOptions* mesh, ParameterSet* parameters);

// Everything that decides a label: the oracle's options (above) and the snippet options
// (snippets.*). nbv_label and the components register exactly this set.
struct LabelerOptions {
  OracleOptions oracle;
  MeshOptions mesh;
  aria::SnippetOptions snippets;
  aria::SceneLoadOptions scene;  // scene.world_bound_m

  // Every part's own Check, and scene.world_bound_m finite and > 0: the one check of a labeler
  // configuration, whichever tool or component loaded it.
  bool Check(std::string* error) const;
};
void RegisterParameters(LabelerOptions* options, ParameterSet* parameters);

// SHA-256 over every registered parameter that can change a label (mesh.*, candidates.*,
// render.*, scoring.*, snippets.*, entities.*; not the thread count or the cache directory): the
// signature a store records, equal for nbv_label and the DDS pipeline when their configurations
// agree.
std::string LabelerConfigSignature(const ParameterSet& parameters);

}  // namespace nbv::oracle
