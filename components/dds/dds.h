// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace nbv::dds {

// A failed Cyclone call: the message names the call and Cyclone's reason.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code)
      : std::runtime_error(what + ": " + dds_strretcode(code < 0 ? -code : code)) {}
};

// Throws DdsError for a negative handle or return code.
dds_entity_t Check(dds_entity_t result, const std::string& what);

// RAII owner of one Cyclone entity handle (deleting it deletes its children).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { Reset(); }
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      Reset();
      handle_ = other.handle_;
      other.handle_ = 0;
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return handle_; }

 private:
  void Reset() {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }
  dds_entity_t handle_ = 0;
};

// RAII QoS object.
class Qos {
 public:
  Qos() : qos_(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(qos_); }
  Qos(const Qos& other) : qos_(dds_create_qos()) { dds_copy_qos(qos_, other.qos_); }
  Qos& operator=(const Qos& other) {
    if (this != &other) dds_copy_qos(qos_, other.qos_);
    return *this;
  }
  dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

// One participant per process (ROS 2 convention), on `domain_id`, using the Cyclone configuration
// in CYCLONEDDS_URI (bringup/cyclonedds_loopback.xml by default in the launch scripts).
class Participant {
 public:
  explicit Participant(int domain_id);
  dds_entity_t get() const { return entity_.get(); }
  int domain_id() const { return domain_id_; }

 private:
  Entity entity_;
  int domain_id_;
};

// A typed topic: `T` is an idlc-generated struct and `descriptor` its T_desc.
class Topic {
 public:
  Topic(const Participant& participant,
        const dds_topic_descriptor_t* descriptor,
        const std::string& name,
        const Qos& qos);
  dds_entity_t get() const { return entity_.get(); }
  const std::string& name() const { return name_; }

 private:
  Entity entity_;
  std::string name_;
};

template <typename T>
class Writer {
 public:
  Writer(const Participant& participant, const Topic& topic, const Qos& qos)
      : entity_(Check(dds_create_writer(participant.get(), topic.get(), qos.get(), nullptr),
                      "create writer " + topic.name())),
        topic_name_(topic.name()) {
    Check(dds_set_status_mask(entity_.get(), DDS_PUBLICATION_MATCHED_STATUS), "set status mask");
  }
  // Writes the sample, never dropping it while `keep_trying` allows: a timeout is back-pressure
  // (the reliable history is full for max_blocking_time), so the write is retried as long as
  // `keep_trying()` (called before each retry; empty: always) returns true. Returns false when it
  // gave up, true once written.
  bool Write(const T& sample, const std::function<bool()>& keep_trying = {}) {
    dds_return_t rc;
    while ((rc = dds_write(entity_.get(), &sample)) == DDS_RETCODE_TIMEOUT) {
      if (keep_trying && !keep_trying()) return false;
    }
    Check(rc, "write " + topic_name_);
    return true;
  }
  // Disposes the instance whose key fields are set in `key_sample`.
  void Dispose(const T& key_sample) {
    Check(dds_dispose(entity_.get(), &key_sample), "dispose on " + topic_name_);
  }
  // Waits until all matched reliable readers acknowledged everything written; false on timeout.
  bool WaitForAcks(std::chrono::milliseconds timeout) {
    const dds_return_t rc = dds_wait_for_acks(entity_.get(), DDS_MSECS(timeout.count()));
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    Check(rc, "wait for acknowledgements on " + topic_name_);
    return true;
  }
  dds_entity_t get() const { return entity_.get(); }

 private:
  Entity entity_;
  std::string topic_name_;
};

template <typename T>
class Reader {
 public:
  Reader(const Participant& participant, const Topic& topic, const Qos& qos)
      : entity_(Check(dds_create_reader(participant.get(), topic.get(), qos.get(), nullptr),
                      "create reader " + topic.name())),
        topic_name_(topic.name()) {}

  // Writers of the topic this reader has discovered and matched (its own participant's included).
  int MatchedWriters() const {
    dds_subscription_matched_status_t status;
    Check(dds_get_subscription_matched_status(entity_.get(), &status), "matched status");
    return static_cast<int>(status.current_count);
  }

  // Takes everything available. `on_data` gets each valid sample (loaned: copy what you keep),
  // `on_dispose` (optional) each disposed instance's key fields. A sample whose instance was
  // disposed before it was taken goes to both, on_data first: Cyclone then sends no separate
  // dispose, and a reader that only saw the data would keep the item forever. Returns the number
  // taken.
  size_t Take(const std::function<void(const T&)>& on_data,
              const std::function<void(const T&)>& on_dispose = {}) {
    size_t total = 0;
    while (true) {
      void* samples[16] = {nullptr};
      dds_sample_info_t infos[16];
      const int n = dds_take(entity_.get(), samples, infos, 16, 16);
      Check(n, "take from " + topic_name_);
      if (n == 0) break;
      // The loan goes back even when a callback throws (a refused sample).
      struct Loan {
        dds_entity_t reader;
        void** samples;
        int count;
        ~Loan() { dds_return_loan(reader, samples, count); }
      } loan{entity_.get(), samples, n};
      for (int i = 0; i < n; ++i) {
        const T& sample = *static_cast<const T*>(samples[i]);
        if (infos[i].valid_data) {
          on_data(sample);
          if (on_dispose && infos[i].instance_state == DDS_IST_NOT_ALIVE_DISPOSED)
            on_dispose(sample);
        } else if (on_dispose && infos[i].instance_state != DDS_IST_ALIVE) {
          on_dispose(sample);
        }
      }
      total += static_cast<size_t>(n);
    }
    return total;
  }
  dds_entity_t get() const { return entity_.get(); }

 private:
  Entity entity_;
  std::string topic_name_;
};

// A condition the program triggers itself (dds_create_guardcondition), e.g. to wake every waitset
// at shutdown. Triggering is thread-safe.
class GuardCondition {
 public:
  explicit GuardCondition(const Participant& participant);
  void Trigger() const;
  dds_entity_t get() const { return entity_.get(); }

 private:
  Entity entity_;
};

// Waits for data on any attached reader or for an attached guard condition, with a timeout. Owns
// its read conditions, not the guard conditions.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  void Attach(dds_entity_t reader);
  void Attach(const GuardCondition& guard);
  // Returns after data arrived on an attached reader, a guard was triggered, or after `timeout`.
  void Wait(std::chrono::milliseconds timeout);

 private:
  Entity waitset_;
  std::vector<Entity> conditions_;
};

// A writer or reader that some participant on the domain announced (DDS's built-in
// DCPSPublication / DCPSSubscription topics): what `ros2 topic list -t` shows.
struct DiscoveredEndpoint {
  std::string topic_name;  // as on the wire, e.g. rt/nbv/snippets
  std::string type_name;   // e.g. nbv_msgs::msg::dds_::Snippet_
  bool is_writer = false;
};

// The endpoints of other participants that `participant` discovers within `duration`, each once.
std::vector<DiscoveredEndpoint> DiscoverEndpoints(const Participant& participant,
                                                  std::chrono::milliseconds duration);

}  // namespace nbv::dds
