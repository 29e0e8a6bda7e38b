// SPDX-License-Identifier: Apache-2.0
// nbv_container: several components in one process (the `container:` entry of a launch file, in
// the manner of rclcpp_components), e.g.
//   nbv_container --until store_writer --node store_writer --set store_dir=S --node mesh_oracle
#include "components/nodes/candidate_generator_node.h"
#include "components/nodes/mesh_oracle_node.h"
#include "components/nodes/sensor_replay_node.h"
#include "components/nodes/store_replay_node.h"
#include "components/nodes/store_writer_node.h"
#include "components/vin_scorer/vin_scorer_node.h"

int main(int argc, char** argv) {
  using namespace nbv::components;
  return RunContainerMain(argc,
                          argv,
                          {SensorReplayComponent(),
                           CandidateGeneratorComponent(),
                           MeshOracleComponent(),
                           StoreWriterComponent(),
                           StoreReplayComponent(),
                           VinScorerComponent()});
}
