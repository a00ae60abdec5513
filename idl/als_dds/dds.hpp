#pragma once
// A thin RAII layer over the Cyclone DDS C API: entities that delete
// themselves, QoS built by name, typed readers and writers over caller-owned
// (preallocated) samples, a waitset with a guard condition for shutdown.
// Every negative return code becomes an Error whose message says what was
// being done and dds_strretcode's text.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include <dds/dds.h>

namespace als::dds {

class Error : public std::runtime_error {
 public:
  Error(const std::string& what, dds_return_t rc);
  dds_return_t code() const noexcept { return rc_; }

 private:
  dds_return_t rc_;
};

//! Returns rc when it is not negative; throws Error(what, rc) otherwise.
dds_return_t check(dds_return_t rc, const char* what);

//! Owns one entity handle; deleting an entity deletes its children.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) noexcept : h_(handle) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : h_(std::exchange(o.h_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const noexcept { return h_; }
  void reset() noexcept;

 private:
  dds_entity_t h_{0};
};

class Qos {
 public:
  Qos() : q_(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(q_); }
  Qos(const Qos& o) : q_(dds_create_qos()) { dds_copy_qos(q_, o.q_); }
  Qos& operator=(const Qos& o) {
    if (this != &o) dds_copy_qos(q_, o.q_);
    return *this;
  }

  Qos& reliable(std::int64_t max_blocking_ns) { dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, max_blocking_ns); return *this; }
  Qos& best_effort() { dds_qset_reliability(q_, DDS_RELIABILITY_BEST_EFFORT, 0); return *this; }
  Qos& keep_last(std::int32_t depth) { dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, depth); return *this; }
  Qos& volatile_durability() { dds_qset_durability(q_, DDS_DURABILITY_VOLATILE); return *this; }
  Qos& transient_local() { dds_qset_durability(q_, DDS_DURABILITY_TRANSIENT_LOCAL); return *this; }
  Qos& deadline(std::int64_t period_ns) { dds_qset_deadline(q_, period_ns); return *this; }
  Qos& liveliness_automatic(std::int64_t lease_ns) { dds_qset_liveliness(q_, DDS_LIVELINESS_AUTOMATIC, lease_ns); return *this; }
  Qos& ownership_shared() { dds_qset_ownership(q_, DDS_OWNERSHIP_SHARED); return *this; }
  Qos& ownership_exclusive(std::int32_t strength) {
    dds_qset_ownership(q_, DDS_OWNERSHIP_EXCLUSIVE);
    dds_qset_ownership_strength(q_, strength);
    return *this;
  }
  //! The writer keeps no instance alive after dispose: instances are retired
  //! explicitly with writedispose.
  Qos& no_autodispose() { dds_qset_writer_data_lifecycle(q_, false); return *this; }

  const dds_qos_t* get() const noexcept { return q_; }

 private:
  dds_qos_t* q_;
};

class Participant : public Entity {
 public:
  //! domain_id: DDS_DOMAIN_DEFAULT or 0..230; the configuration comes from
  //! CYCLONEDDS_URI.
  explicit Participant(dds_domainid_t domain_id);
};

class Topic : public Entity {
 public:
  Topic(const Participant& participant, const dds_topic_descriptor_t* descriptor, const std::string& name,
        const Qos& qos);
};

template <class T>
class Writer : public Entity {
 public:
  Writer(const Participant& participant, const Topic& topic, const Qos& qos)
      : Entity(check(dds_create_writer(participant.get(), topic.get(), qos.get(), nullptr), "create writer")) {}

  //! Returns the DDS code (0 or negative); the real-time path counts failures
  //! instead of throwing.
  dds_return_t write(const T& sample) noexcept { return dds_write(get(), &sample); }
  //! With the source timestamp [ns, CLOCK_REALTIME] of when the data was made.
  dds_return_t write(const T& sample, dds_time_t source_timestamp) noexcept {
    return dds_write_ts(get(), &sample, source_timestamp);
  }
  //! Retires the instance of sample's key (write + dispose in one message).
  dds_return_t writedispose(const T& sample) noexcept { return dds_writedispose(get(), &sample); }
  //! Matched readers, for waiting on discovery.
  std::uint32_t matched_readers() const {
    dds_publication_matched_status_t st{};
    check(dds_get_publication_matched_status(get(), &st), "get publication matched status");
    return st.current_count;
  }
};

template <class T>
class Reader : public Entity {
 public:
  Reader(const Participant& participant, const Topic& topic, const Qos& qos)
      : Entity(check(dds_create_reader(participant.get(), topic.get(), qos.get(), nullptr), "create reader")) {}

  //! Takes up to samples.size() samples into caller-owned storage (fixed-size
  //! types: no allocation). Returns the count; infos[i].valid_data tells
  //! data from instance-state changes. Negative DDS codes are returned as 0
  //! with *rc set.
  std::size_t take(std::span<T> samples, std::span<dds_sample_info_t> infos, dds_return_t* rc = nullptr) noexcept {
    void* ptrs[kMaxTake];
    const std::size_t n = std::min({samples.size(), infos.size(), kMaxTake});
    for (std::size_t i = 0; i < n; ++i) ptrs[i] = &samples[i];
    const dds_return_t r = dds_take(get(), ptrs, infos.data(), n, static_cast<std::uint32_t>(n));
    if (rc) *rc = r < 0 ? r : 0;
    return r < 0 ? 0 : static_cast<std::size_t>(r);
  }
  std::uint32_t matched_writers() const {
    dds_subscription_matched_status_t st{};
    check(dds_get_subscription_matched_status(get(), &st), "get subscription matched status");
    return st.current_count;
  }

  static constexpr std::size_t kMaxTake = 64;
};

class GuardCondition : public Entity {
 public:
  explicit GuardCondition(const Participant& participant);
  //! Safe from any thread and from a signal handler's thread.
  void trigger() noexcept { dds_set_guardcondition(get(), true); }
  void clear() noexcept { dds_set_guardcondition(get(), false); }
  bool triggered() const noexcept {
    bool t = false;
    dds_read_guardcondition(get(), &t);
    return t;
  }
};

class ReadCondition : public Entity {
 public:
  //! Triggers while the reader holds any sample.
  template <class T>
  explicit ReadCondition(const Reader<T>& reader)
      : Entity(check(dds_create_readcondition(reader.get(), DDS_ANY_STATE), "create read condition")) {}
};

class WaitSet : public Entity {
 public:
  explicit WaitSet(const Participant& participant);
  void attach(const Entity& entity, dds_attach_t token);
  //! Waits until an attached condition triggers or timeout_ns passes (relative);
  //! returns the number triggered (0 on timeout). Throws on a DDS error.
  std::size_t wait(std::int64_t timeout_ns, std::span<dds_attach_t> triggered);
};

}  // namespace als::dds
