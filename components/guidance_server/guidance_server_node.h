// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <condition_variable>
#include <mutex>
#include <string>

#include "components/guidance_server/guidance_state.h"
#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"

namespace nbv::components {

struct GuidanceServerOptions {
  std::string address = "127.0.0.1";  // loopback by default: a page for this machine's user
  int port = 8765;                    // 0: any free port (logged)
  double stale_after_s = 1.0;
  bool Check(std::string* error) const;
};

// guidance_server: serves the live guidance page on http://address:port/ (docs/guidance.md): the
// newest snippet's points, rig path and camera, its kept candidates coloured by VIN score, the
// recommended view and the instruction in large text, pushed to the page by Server-Sent Events
// (/events) as recommendations arrive; /state is the same JSON once. Reads nbv/snippets,
// nbv/candidates, nbv/vin_scores and nbv/next_view; writes nothing. The HTTP server is
// cpp-httplib's (Debian's libcpp-httplib-dev), only in guidance_server_node.cc.
class GuidanceServerNode {
 public:
  GuidanceServerNode(Runtime* runtime, const GuidanceServerOptions& options);
  int Run();

 private:
  Runtime* runtime_;
  GuidanceServerOptions options_;
  PipelineTopics topics_;
  std::mutex mutex_;
  std::condition_variable changed_;
  GuidanceState state_;  // guarded by mutex_
  std::string json_;     // state_.Json() of state_.version(), guarded by mutex_
  uint64_t json_version_ = 0;
};

ComponentInfo GuidanceServerComponent();

}  // namespace nbv::components
