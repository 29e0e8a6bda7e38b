// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>

#include "components/runtime/message_storage.h"
#include "guidance/recommendation.h"
#include "nbv.h"  // idlc-generated C types

namespace nbv::components {

// nbv/next_view <-> guidance::Recommendation, exactly: a recommendation received and written as
// guidance::RecommendationJson gives nbv_guide's bytes for the same snippet.
std::unique_ptr<Outgoing<nbv_msgs_msg_dds__NextView_>> ToMessage(const guidance::Recommendation& r);
// Throws ConfigError naming the scene, snippet and field for a pose that is not finite with a unit
// quaternion, a non-finite value or rejection lists of different lengths.
guidance::Recommendation RecommendationFromMessage(const nbv_msgs_msg_dds__NextView_& msg);

}  // namespace nbv::components
