// SPDX-License-Identifier: Apache-2.0
#include "components/vin_scorer/next_view_message.h"

#include <cmath>
#include <string>
#include <vector>

#include "components/messages/conversions.h"
#include "util/errors.h"

namespace nbv::components {

namespace {

nbv_msgs_msg_dds__ViewOption_ OptionToMessage(const guidance::ViewOption& o) {
  nbv_msgs_msg_dds__ViewOption_ m{};
  m.shell_index = o.shell_index;
  m.kept_index = o.kept_index;
  PoseTo7(o.T_world_cam, m.t_world_cam);
  m.expected_score = o.expected_score;
  m.expected_rri = o.expected_rri;
  m.yaw_left_deg = o.turn.yaw_left_deg;
  m.pitch_up_deg = o.turn.pitch_up_deg;
  m.forward_m = o.turn.forward_m;
  m.left_m = o.turn.left_m;
  m.up_m = o.turn.up_m;
  return m;
}

guidance::ViewOption OptionFromMessage(const nbv_msgs_msg_dds__ViewOption_& m,
                                       const std::string& where) {
  const double values[] = {m.expected_score,
                           m.expected_rri,
                           m.yaw_left_deg,
                           m.pitch_up_deg,
                           m.forward_m,
                           m.left_m,
                           m.up_m};
  for (const double v : values) {
    if (!std::isfinite(v)) throw ConfigError(where + ": a score or turn is not finite");
  }
  if (!geometry::Rigid3d::IsValidQt(m.t_world_cam))
    throw ConfigError(where + ": t_world_cam is not finite with a unit quaternion");
  guidance::ViewOption o;
  o.shell_index = m.shell_index;
  o.kept_index = m.kept_index;
  o.T_world_cam = PoseFrom7(m.t_world_cam);
  o.expected_score = m.expected_score;
  o.expected_rri = m.expected_rri;
  o.turn = {m.yaw_left_deg, m.pitch_up_deg, m.forward_m, m.left_m, m.up_m};
  return o;
}

}  // namespace

std::unique_ptr<Outgoing<nbv_msgs_msg_dds__NextView_>> ToMessage(
    const guidance::Recommendation& r) {
  auto out = std::make_unique<Outgoing<nbv_msgs_msg_dds__NextView_>>();
  nbv_msgs_msg_dds__NextView_& m = out->msg;
  m.scene_id = out->storage.String(r.scene_id);
  m.snippet_id = r.snippet_id;
  m.timestamp_us = r.timestamp_us;
  m.valid = r.valid;
  m.reason = out->storage.String(r.reason);
  m.best = OptionToMessage(r.best);
  std::vector<nbv_msgs_msg_dds__ViewOption_> alternatives;
  for (const guidance::ViewOption& o : r.alternatives) alternatives.push_back(OptionToMessage(o));
  out->storage.Set(&m.alternatives, alternatives);
  m.candidates_drawn = r.candidates_drawn;
  m.candidates_kept = r.candidates_kept;
  std::vector<std::string> reasons;
  std::vector<int32_t> counts;
  for (const auto& [reason, count] : r.rejections) {
    reasons.push_back(reason);
    counts.push_back(count);
  }
  out->storage.Strings(&m.rejection_reasons, reasons);
  out->storage.Set(&m.rejection_counts, counts);
  m.model_id = out->storage.String(r.model_id);
  m.latency_ms = r.latency_ms;
  return out;
}

guidance::Recommendation RecommendationFromMessage(const nbv_msgs_msg_dds__NextView_& m) {
  const std::string where =
      "next_view " + std::string(m.scene_id) + "/" + std::to_string(m.snippet_id);
  guidance::Recommendation r;
  r.scene_id = m.scene_id;
  r.snippet_id = m.snippet_id;
  r.timestamp_us = m.timestamp_us;
  r.valid = m.valid;
  r.reason = m.reason;
  if (r.valid) {
    r.best = OptionFromMessage(m.best, where + " best");
    for (uint32_t i = 0; i < m.alternatives._length; ++i) {
      r.alternatives.push_back(OptionFromMessage(m.alternatives._buffer[i],
                                                 where + " alternative " + std::to_string(i)));
    }
  }
  r.candidates_drawn = m.candidates_drawn;
  r.candidates_kept = m.candidates_kept;
  if (m.rejection_reasons._length != m.rejection_counts._length)
    throw ConfigError(where + ": rejection_reasons and rejection_counts differ in length");
  for (uint32_t i = 0; i < m.rejection_reasons._length; ++i)
    r.rejections.emplace_back(m.rejection_reasons._buffer[i], m.rejection_counts._buffer[i]);
  r.model_id = m.model_id;
  if (!std::isfinite(m.latency_ms)) throw ConfigError(where + ": latency_ms is not finite");
  r.latency_ms = m.latency_ms;
  return r;
}

}  // namespace nbv::components
