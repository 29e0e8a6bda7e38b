// SPDX-License-Identifier: Apache-2.0
#include "components/dds/dds.h"

#include <cstring>
#include <map>

namespace nbv::dds {

dds_entity_t Check(dds_entity_t result, const std::string& what) {
  if (result < 0) throw DdsError(what, result);
  return result;
}

Participant::Participant(int domain_id)
    : entity_(
          Check(dds_create_participant(static_cast<dds_domainid_t>(domain_id), nullptr, nullptr),
                "create participant on domain " + std::to_string(domain_id))),
      domain_id_(domain_id) {}

Topic::Topic(const Participant& participant,
             const dds_topic_descriptor_t* descriptor,
             const std::string& name,
             const Qos& qos)
    : entity_(
          Check(dds_create_topic(participant.get(), descriptor, name.c_str(), qos.get(), nullptr),
                "create topic " + name)),
      name_(name) {}

GuardCondition::GuardCondition(const Participant& participant)
    : entity_(Check(dds_create_guardcondition(participant.get()), "create guard condition")) {}

void GuardCondition::Trigger() const {
  Check(dds_set_guardcondition(entity_.get(), true), "trigger guard condition");
}

WaitSet::WaitSet(const Participant& participant)
    : waitset_(Check(dds_create_waitset(participant.get()), "create waitset")) {}

void WaitSet::Attach(dds_entity_t reader) {
  Entity condition(Check(dds_create_readcondition(reader, DDS_ANY_STATE), "create read condition"));
  Check(dds_waitset_attach(waitset_.get(), condition.get(), static_cast<dds_attach_t>(reader)),
        "attach to waitset");
  conditions_.push_back(std::move(condition));
}

void WaitSet::Attach(const GuardCondition& guard) {
  Check(dds_waitset_attach(waitset_.get(), guard.get(), static_cast<dds_attach_t>(guard.get())),
        "attach guard to waitset");
}

void WaitSet::Wait(std::chrono::milliseconds timeout) {
  dds_attach_t triggered[16];
  Check(dds_waitset_wait(waitset_.get(), triggered, 16, DDS_MSECS(timeout.count())), "wait");
}

std::vector<DiscoveredEndpoint> DiscoverEndpoints(const Participant& participant,
                                                  std::chrono::milliseconds duration) {
  dds_guid_t own;
  Check(dds_get_guid(participant.get(), &own), "get participant guid");
  struct Builtin {
    Entity reader;
    bool is_writer;
  };
  Builtin builtins[] = {
      {Entity(Check(dds_create_reader(
                        participant.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                    "create DCPSPublication reader")),
       true},
      {Entity(Check(dds_create_reader(
                        participant.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
                    "create DCPSSubscription reader")),
       false}};
  WaitSet waitset(participant);
  for (const Builtin& builtin : builtins) waitset.Attach(builtin.reader.get());

  // Keyed by endpoint GUID: an endpoint is reported once however often its QoS changes.
  std::map<std::string, DiscoveredEndpoint> endpoints;
  const auto deadline = std::chrono::steady_clock::now() + duration;
  while (true) {
    for (const Builtin& builtin : builtins) {
      void* samples[16] = {nullptr};
      dds_sample_info_t infos[16];
      const int n = Check(dds_take(builtin.reader.get(), samples, infos, 16, 16), "take endpoints");
      for (int i = 0; i < n; ++i) {
        const auto* endpoint = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        if (!infos[i].valid_data ||
            std::memcmp(endpoint->participant_key.v, own.v, sizeof(own.v)) == 0)
          continue;
        endpoints[std::string(reinterpret_cast<const char*>(endpoint->key.v),
                              sizeof(endpoint->key.v))] = {
            endpoint->topic_name, endpoint->type_name, builtin.is_writer};
      }
      if (n > 0) dds_return_loan(builtin.reader.get(), samples, n);
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) break;
    waitset.Wait(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now));
  }
  std::vector<DiscoveredEndpoint> result;
  for (auto& [guid, endpoint] : endpoints) result.push_back(std::move(endpoint));
  return result;
}

}  // namespace nbv::dds
