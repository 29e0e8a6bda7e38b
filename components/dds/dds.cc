// SPDX-License-Identifier: Apache-2.0
#include "components/dds/dds.h"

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

}  // namespace nbv::dds
