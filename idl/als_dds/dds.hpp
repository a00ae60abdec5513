#pragma once
// A thin RAII layer over the Cyclone DDS C API: entities that delete
// themselves, QoS built by name, typed topics, readers and writers over
// caller-owned (preallocated) samples, a waitset with a guard condition for
// shutdown, and the status a program asks of its endpoints (matches, acks,
// liveliness, deadlines, incompatible QoS). Every negative return code
// becomes an Error whose message says what was being done and
// dds_strretcode's text. The programs make no raw DDS calls of their own.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <dds/dds.h>

namespace als::dds {

class Error : public std::runtime_error {
 public:
  Error(const std::string& what, dds_return_t rc);
  dds_return_t code() const noexcept { return rc_; }

 private:
  dds_return_t rc_;
};

//! A secured participant that cannot be made: the message names the file
//! or the document and the security plugins' reason.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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
  //! A reader or writer that Cyclone serves over its shared-memory transport
  //! (iceoryx): SharedMemory enabled in the XML config, iox-roudi running,
  //! a fixed-size type and the QoS it supports (no deadline among them).
  bool shared_memory() const noexcept;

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
  //! At most max_samples in the history, over every instance (-1: unbounded).
  Qos& max_samples(std::int32_t max_samples) {
    dds_qset_resource_limits(q_, max_samples, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    return *this;
  }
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

  //! Neither matches the endpoints of its own participant (a tool that
  //! writes and reads one topic counts only its peers).
  Qos& ignore_own_participant() { dds_qset_ignorelocal(q_, DDS_IGNORELOCAL_PARTICIPANT); return *this; }

  //! The endpoint's partitions (patterns for a reader: "als.shard.*"); "" is
  //! the default partition. An empty list leaves the default partition.
  Qos& partitions(const std::vector<std::string>& names) {
    std::vector<const char*> p;
    for (const auto& n : names) p.push_back(n.c_str());
    if (!p.empty()) dds_qset_partition(q_, static_cast<std::uint32_t>(p.size()), p.data());
    return *this;
  }

  const dds_qos_t* get() const noexcept { return q_; }

 private:
  dds_qos_t* q_;
};

//! The name of a QoS policy id (DDS_..._QOS_POLICY_ID), as the
//! specification spells it: "OWNERSHIP", "RELIABILITY", ...
const char* policy_name(dds_qos_policy_id_t id) noexcept;

//! Told when one of the participant's endpoints cannot match a peer's: the
//! message names the topic, our side (offered: a writer; requested: a
//! reader) and the policy. Called on a Cyclone thread.
using IncompatibleQosHandler = std::function<void(const std::string& message)>;

//! The files of one DDS Security identity (OMG DDS Security 1.1, the
//! builtin PKI-DH, Permissions and AES-GCM-GMAC plugins, which Cyclone
//! loads as dds_security_auth, dds_security_ac and dds_security_crypto).
//! Paths on the local file system; PEM certificates and key, S/MIME-signed
//! governance and permissions documents.
struct SecurityFiles {
  std::string identity_ca;           //!< the CA that signs every participant's identity
  std::string identity_certificate;  //!< this participant's certificate
  std::string private_key;           //!< its key
  std::string permissions_ca;        //!< the CA that signs governance and permissions
  std::string governance;            //!< the domain's rules
  std::string permissions;           //!< this participant's grants
  bool operator==(const SecurityFiles&) const = default;
  //! Each file as (name, path), in the order above.
  std::array<std::pair<const char*, const std::string*>, 6> named() const noexcept {
    return {{{"identity_ca", &identity_ca},
             {"identity_certificate", &identity_certificate},
             {"private_key", &private_key},
             {"permissions_ca", &permissions_ca},
             {"governance", &governance},
             {"permissions", &permissions}}};
  }
};

//! Samples DDS received on a topic and could not decode (a peer's type of
//! the same name that is not this one, an enum value outside its enum):
//! Cyclone drops them before any reader, with a warning. Counted per topic
//! from the first participant this process makes; the last warning kept.
struct Undecodable {
  std::uint64_t count{0};
  std::string last;  //!< Cyclone's warning of the last one, on one line
};
Undecodable undecodable(std::string_view topic);

class Participant : public Entity {
 public:
  //! domain_id: DDS_DOMAIN_DEFAULT or 0..230; the configuration comes from
  //! CYCLONEDDS_URI. on_incompatible, when given, hears every
  //! offered/requested-incompatible-QoS event of every endpoint made on it.
  //! security, when given, makes the participant secured with that identity
  //! (as QoS properties): a file that cannot be read, or an identity or a
  //! document the plugins refuse, throws SecurityError naming it, with Cyclone's
  //! reason; it never falls back to an open participant.
  //! write_batch: the process's writers on this domain collect their writes
  //! until flushed (Cyclone's Internal/WriteBatch): Writer flushes after
  //! every write but write_deferred(), so only the callers that batch on
  //! purpose hold samples back. It must be the process's first participant
  //! on the domain (the setting is the domain's).
  explicit Participant(dds_domainid_t domain_id, IncompatibleQosHandler on_incompatible = {},
                       const SecurityFiles* security = nullptr, bool write_batch = false);
  bool secured() const noexcept { return secured_; }
  bool write_batch() const noexcept { return write_batch_; }

 private:
  std::unique_ptr<IncompatibleQosHandler> handler_;  // the listener's argument: a stable address
  bool secured_{false};
  bool write_batch_{false};
  // write_batch: the domain made for it. Deleted first (members go before
  // the base), it takes the participant and Cyclone's threads with it, so
  // none of them outlives the process's static destructors.
  Entity domain_;
};

//! What a wire type's topic is: its name and its descriptor from idlc.
//! Specialised once per type in topics.hpp.
template <class T>
struct TopicTraits;

dds_entity_t create_topic(const Participant& p, const dds_topic_descriptor_t* d, const char* name, const Qos& qos);

//! A topic of one wire type: a writer or reader of another type cannot be
//! made on it.
template <class T>
class Topic : public Entity {
 public:
  Topic(const Participant& participant, const Qos& qos)
      : Entity(create_topic(participant, TopicTraits<T>::descriptor(), TopicTraits<T>::kName, qos)) {}
  //! A second topic of the same type under another name (als_lateral_status: a TrackerStatus).
  Topic(const Participant& participant, const char* topic_name, const Qos& qos)
      : Entity(create_topic(participant, TopicTraits<T>::descriptor(), topic_name, qos)) {}
  static constexpr const char* name() noexcept { return TopicTraits<T>::kName; }
};

template <class T>
class Writer : public Entity {
 public:
  Writer(const Participant& participant, const Topic<T>& topic, const Qos& qos)
      : Entity(check(dds_create_writer(participant.get(), topic.get(), qos.get(), nullptr),
                     (std::string("create writer on ") + Topic<T>::name()).c_str())),
        batch_(participant.write_batch()) {}

  //! Returns the DDS code (0 or negative); the real-time path counts failures
  //! instead of throwing.
  dds_return_t write(const T& sample) noexcept { return flushed(dds_write(get(), &sample)); }
  //! With the source timestamp [ns, CLOCK_REALTIME] of when the data was made.
  dds_return_t write(const T& sample, dds_time_t source_timestamp) noexcept {
    return flushed(dds_write_ts(get(), &sample, source_timestamp));
  }
  //! On a write_batch participant: queued until flush() (or until the
  //! message is full); otherwise write().
  dds_return_t write_deferred(const T& sample) noexcept { return dds_write(get(), &sample); }
  dds_return_t write_deferred(const T& sample, dds_time_t source_timestamp) noexcept {
    return dds_write_ts(get(), &sample, source_timestamp);
  }
  //! Sends what write_deferred() queued, in as few messages as fit.
  void flush() noexcept {
    if (batch_) dds_write_flush(get());
  }
  //! Retires the instance of sample's key (write + dispose in one message:
  //! a reader of another vendor may see only the dispose).
  dds_return_t writedispose(const T& sample) noexcept { return flushed(dds_writedispose(get(), &sample)); }
  //! Writes the sample, then retires its instance with the same sample:
  //! every reader sees the last state as data before the instance goes.
  //! (Fast DDS 2.9 drops the data of a writedispose, and the key-only
  //! message of a plain dispose: the two messages reach both.)
  dds_return_t write_then_dispose(const T& sample) noexcept {
    const dds_return_t rc = dds_write(get(), &sample);
    if (rc < 0) return flushed(rc);
    return flushed(dds_writedispose(get(), &sample));
  }
  //! Matched readers, for waiting on discovery.
  std::uint32_t matched_readers() const {
    dds_publication_matched_status_t st{};
    check(dds_get_publication_matched_status(get(), &st), "get publication matched status");
    return st.current_count;
  }
  //! Waits until every matched reliable reader has acknowledged what was
  //! written, or timeout_ns passes; throws Error on timeout naming what.
  void wait_for_acks(std::int64_t timeout_ns, const char* what) const {
    check(dds_wait_for_acks(get(), timeout_ns), what);
  }
  //! The same, returning the DDS code instead of throwing.
  dds_return_t try_wait_for_acks(std::int64_t timeout_ns) const noexcept { return dds_wait_for_acks(get(), timeout_ns); }

 private:
  dds_return_t flushed(dds_return_t rc) noexcept {
    flush();
    return rc;
  }
  bool batch_{false};
};

//! The liveliness of a reader's matched writers, since the last call.
struct LivelinessChange {
  std::uint32_t alive{0};          //!< writers alive now
  std::int32_t alive_change{0};    //!< change of alive since the last call
  std::int32_t not_alive_change{0};  //!< writers whose lease expired since the last call
  //! Writers lost since the last call: expired, or removed outright.
  std::uint32_t lost() const noexcept {
    const std::int32_t expired = not_alive_change > 0 ? not_alive_change : 0;
    const std::int32_t removed = -alive_change - expired > 0 ? -alive_change - expired : 0;
    return static_cast<std::uint32_t>(expired + removed);
  }
};

template <class T>
class Reader : public Entity {
 public:
  Reader(const Participant& participant, const Topic<T>& topic, const Qos& qos)
      : Entity(check(dds_create_reader(participant.get(), topic.get(), qos.get(), nullptr),
                     (std::string("create reader on ") + Topic<T>::name()).c_str())) {}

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
  //! Takes up to kMaxLoan samples on loan from Cyclone (for types with
  //! sequences, whose storage Cyclone owns), calls f(sample, info) for each,
  //! and returns the loan. Returns the count taken.
  template <class F>
  std::size_t take_loaned(F&& f) {
    void* ptrs[kMaxLoan] = {};
    dds_sample_info_t infos[kMaxLoan];
    const dds_return_t n = check(dds_take(get(), ptrs, infos, kMaxLoan, kMaxLoan), "take on loan");
    for (dds_return_t i = 0; i < n; ++i) f(*static_cast<const T*>(ptrs[i]), infos[i]);
    if (n > 0) dds_return_loan(get(), ptrs, n);
    return static_cast<std::size_t>(n);
  }
  static constexpr std::size_t kMaxLoan = 8;

  //! The matched writers' liveliness (meaningful when the reader requests a
  //! lease); nullopt when DDS does not answer.
  std::optional<LivelinessChange> liveliness() const noexcept {
    dds_liveliness_changed_status_t st{};
    if (dds_get_liveliness_changed_status(get(), &st) != DDS_RETCODE_OK) return std::nullopt;
    return LivelinessChange{st.alive_count, st.alive_count_change, st.not_alive_count_change};
  }
  //! Instances silent past the requested deadline, in total; 0 when DDS does not answer.
  std::uint32_t deadline_misses() const noexcept {
    dds_requested_deadline_missed_status_t st{};
    if (dds_get_requested_deadline_missed_status(get(), &st) != DDS_RETCODE_OK) return 0;
    return st.total_count;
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

//! Whether e is the permissions' refusal of a topic: an identity whose
//! grants predate a topic of als.idl (als-pki issues them anew). A program
//! that can do without the topic goes on without it and says so.
inline bool not_permitted(const Error& e) noexcept { return e.code() == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY; }

//! A topic and one writer of it, made together.
template <class T>
struct TopicWriter {
  Topic<T> topic;
  Writer<T> writer;
  TopicWriter(const Participant& p, const Qos& qos) : topic(p, qos), writer(p, topic, qos) {}
};

//! A topic, one reader of it and the reader's condition, made together.
template <class T>
struct TopicReader {
  Topic<T> topic;
  Reader<T> reader;
  ReadCondition ready;
  TopicReader(const Participant& p, const Qos& qos) : topic(p, qos), reader(p, topic, qos), ready(reader) {}
  //! The topic with its own QoS, the reader with another (a best-effort monitor, its partitions).
  TopicReader(const Participant& p, const Qos& topic_qos, const Qos& reader_qos)
      : topic(p, topic_qos), reader(p, topic, reader_qos), ready(reader) {}
};

}  // namespace als::dds
