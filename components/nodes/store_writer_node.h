// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <string>

#include "aria/snippetizer.h"
#include "components/runtime/dataset_progress.h"
#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"
#include "components/runtime/snippet_join.h"
#include "geometry/camera_model.h"
#include "oracle/oracle_labeler.h"
#include "store/store_writer.h"
#include "vin/features/vin_features.h"

namespace nbv::components {

// store_writer: joins each snippet with its candidates and labels, writes the sample through
// store::StoreWriter with dataset::MakeSample (the call nbv_label --store makes, optional blocks
// included), and acknowledges it only once it is durable. Finalises the store when the replay
// reports the dataset complete (every snippet acknowledged), and then reports that to the sources,
// which stay until then. Restarting resumes the store (or reopens the finalised one and reports
// again).
// Candidate sets of another labeler configuration are refused (logged, counted as errors, neither
// stored nor acknowledged, so a correctly configured pipeline redoes them).
class StoreWriterNode {
 public:
  StoreWriterNode(Runtime* runtime,
                  const std::string& store_dir,
                  const store::StoreOptions& options,
                  const vin::FeatureOptions& features);
  int Run();

 private:
  // How long a writer that finds its store finalised listens for sources still waiting for it
  // (their announcements are transient-local: discovery on one host takes well under a second).
  static constexpr std::chrono::seconds kReopenedWait{5};

  struct Labels {
    oracle::SnippetLabels labels;  // without candidates until both have arrived
    geometry::CameraModel camera;
  };

  // A refused message: logged, counted in the heartbeat, nothing stored.
  void Fail(const std::string& error);
  // Tells every dataset source that the store is finalised (StoreAck_::finalized).
  void ReportFinalized();
  void Store(const SnippetKey& key,
             const aria::Snippet& snippet,
             const oracle::CandidateSet& candidates,
             Labels& labels);

  Runtime* runtime_;
  std::string store_dir_;
  store::StoreOptions options_;
  vin::FeatureOptions features_;
  store::StoreWriter writer_;
  PipelineTopics topics_;
  DatasetProgress datasets_;  // finalise once every dataset on nbv/dataset is complete
  dds::Reader<nbv_msgs_msg_dds__Snippet_> snippet_reader_;
  dds::Reader<nbv_msgs_msg_dds__CandidateSet_> candidates_reader_;
  dds::Reader<nbv_msgs_msg_dds__OracleLabels_> labels_reader_;
  Publisher<nbv_msgs_msg_dds__StoreAck_> ack_writer_;
  dds::WaitSet waitset_;
  SnippetJoin<aria::Snippet, oracle::CandidateSet, Labels> work_;
  uint64_t errors_ = 0;
  std::string last_error_;
};

ComponentInfo StoreWriterComponent();

}  // namespace nbv::components
