#include "als_dds/dds.hpp"


#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <string_view>

#include <dds/ddsc/dds_loan_api.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

namespace als::dds {

Error::Error(const std::string& what, dds_return_t rc)
    : std::runtime_error(what + ": " + dds_strretcode(rc < 0 ? -rc : rc)), rc_(rc) {}

dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw Error(what, rc);
  return rc;
}

void Entity::reset() noexcept {
  if (h_ > 0) dds_delete(h_);
  h_ = 0;
}

bool Entity::shared_memory() const noexcept { return h_ > 0 && dds_is_shared_memory_available(h_); }

const char* policy_name(dds_qos_policy_id_t id) noexcept {
  switch (id) {
    case DDS_USERDATA_QOS_POLICY_ID: return "USER_DATA";
    case DDS_DURABILITY_QOS_POLICY_ID: return "DURABILITY";
    case DDS_PRESENTATION_QOS_POLICY_ID: return "PRESENTATION";
    case DDS_DEADLINE_QOS_POLICY_ID: return "DEADLINE";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID: return "LATENCY_BUDGET";
    case DDS_OWNERSHIP_QOS_POLICY_ID: return "OWNERSHIP";
    case DDS_OWNERSHIPSTRENGTH_QOS_POLICY_ID: return "OWNERSHIP_STRENGTH";
    case DDS_LIVELINESS_QOS_POLICY_ID: return "LIVELINESS";
    case DDS_TIMEBASEDFILTER_QOS_POLICY_ID: return "TIME_BASED_FILTER";
    case DDS_PARTITION_QOS_POLICY_ID: return "PARTITION";
    case DDS_RELIABILITY_QOS_POLICY_ID: return "RELIABILITY";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID: return "DESTINATION_ORDER";
    case DDS_HISTORY_QOS_POLICY_ID: return "HISTORY";
    case DDS_RESOURCELIMITS_QOS_POLICY_ID: return "RESOURCE_LIMITS";
    case DDS_ENTITYFACTORY_QOS_POLICY_ID: return "ENTITY_FACTORY";
    case DDS_WRITERDATALIFECYCLE_QOS_POLICY_ID: return "WRITER_DATA_LIFECYCLE";
    case DDS_READERDATALIFECYCLE_QOS_POLICY_ID: return "READER_DATA_LIFECYCLE";
    case DDS_TOPICDATA_QOS_POLICY_ID: return "TOPIC_DATA";
    case DDS_GROUPDATA_QOS_POLICY_ID: return "GROUP_DATA";
    case DDS_TRANSPORTPRIORITY_QOS_POLICY_ID: return "TRANSPORT_PRIORITY";
    case DDS_LIFESPAN_QOS_POLICY_ID: return "LIFESPAN";
    case DDS_DURABILITYSERVICE_QOS_POLICY_ID: return "DURABILITY_SERVICE";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID: return "DATA_REPRESENTATION";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID: return "TYPE_CONSISTENCY_ENFORCEMENT";
    default: return "an unnamed policy";
  }
}

namespace {

std::string topic_of(dds_entity_t endpoint) {
  char name[256] = "?";
  const dds_entity_t topic = dds_get_topic(endpoint);
  if (topic > 0) dds_get_name(topic, name, sizeof name);
  return name;
}

void on_offered_incompatible(dds_entity_t writer, const dds_offered_incompatible_qos_status_t st, void* arg) {
  const auto& handler = *static_cast<const IncompatibleQosHandler*>(arg);
  handler("our writer on " + topic_of(writer) + " cannot match a reader that requests an incompatible " +
          policy_name(static_cast<dds_qos_policy_id_t>(st.last_policy_id)) + " QoS (" + std::to_string(st.total_count) + " time(s) so far)");
}

void on_requested_incompatible(dds_entity_t reader, const dds_requested_incompatible_qos_status_t st, void* arg) {
  const auto& handler = *static_cast<const IncompatibleQosHandler*>(arg);
  handler("our reader on " + topic_of(reader) + " cannot match a writer that offers an incompatible " +
          policy_name(static_cast<dds_qos_policy_id_t>(st.last_policy_id)) + " QoS (" + std::to_string(st.total_count) + " time(s) so far)");
}

// The process's sink of Cyclone's log lines (every domain's), from the first
// participant on. A sample DDS could not decode is dropped before any reader
// with one warning, "deserialization TOPIC/TYPE failed (...)": counted here
// per topic, for the programs to log and export, not printed per sample.
// While a secured participant is made, the error lines are collected: the
// plugins say there why an identity or a document was refused. Every other
// line goes to standard error, as Cyclone's own sink writes it.
struct LogSink {
  std::mutex mutex;
  std::map<std::string, Undecodable, std::less<>> undecodable;
  std::string* collecting{nullptr};
};

LogSink& log_sink() {
  static LogSink sink;
  return sink;
}

std::string one_line(const dds_log_data_t* data) {
  std::string line(data->message, data->size);
  std::replace(line.begin(), line.end(), '\n', ' ');
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

void on_cyclone_log(void* arg, const dds_log_data_t* data) {
  auto& sink = *static_cast<LogSink*>(arg);
  const std::string_view message(data->message, data->size);
  const std::lock_guard lock(sink.mutex);
  if (sink.collecting != nullptr) {
    if ((data->priority & (DDS_LC_ERROR | DDS_LC_FATAL | DDS_LC_WARNING)) == 0) return;
    if (const std::string line = one_line(data); !line.empty())
      *sink.collecting += (sink.collecting->empty() ? "" : "; ") + line;
    return;
  }
  constexpr std::string_view kFailed = "deserialization ";
  if (const auto at = message.find(kFailed); at != std::string_view::npos && message.find(" failed", at) != std::string_view::npos) {
    const auto from = at + kFailed.size();
    const auto slash = message.find('/', from);
    if (slash != std::string_view::npos) {
      auto& u = sink.undecodable[std::string(message.substr(from, slash - from))];
      ++u.count;
      u.last = one_line(data);
      return;
    }
  }
  std::fwrite(data->message - data->hdrsize, 1, data->hdrsize + data->size, stderr);
}

void install_log_sink() {
  static const bool installed = [] {
    dds_set_log_sink(on_cyclone_log, &log_sink());
    return true;
  }();
  (void)installed;
}

// Collects the error lines while it lives (one at a time: participants are
// made one after the other).
class CollectedLog {
 public:
  explicit CollectedLog(std::string& into) {
    const std::lock_guard lock(log_sink().mutex);
    log_sink().collecting = &into;
  }
  ~CollectedLog() {
    const std::lock_guard lock(log_sink().mutex);
    log_sink().collecting = nullptr;
  }
  CollectedLog(const CollectedLog&) = delete;
  CollectedLog& operator=(const CollectedLog&) = delete;
};

// The private key must be the certificate's: the plugins take any pair, and
// the handshake then fails with every peer, in silence.
void require_key_of_certificate(const std::string& certificate, const std::string& key) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> cf(std::fopen(certificate.c_str(), "rb"), std::fclose);
  std::unique_ptr<X509, void (*)(X509*)> cert(cf ? PEM_read_X509(cf.get(), nullptr, nullptr, nullptr) : nullptr,
                                              X509_free);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> kf(std::fopen(key.c_str(), "rb"), std::fclose);
  // No passphrase callback: an encrypted key fails here as it would in the plugins.
  std::unique_ptr<EVP_PKEY, void (*)(EVP_PKEY*)> pkey(
      kf ? PEM_read_PrivateKey(kf.get(), nullptr, [](char*, int, int, void*) { return 0; }, nullptr) : nullptr,
      EVP_PKEY_free);
  const bool matches = cert && pkey && X509_check_private_key(cert.get(), pkey.get()) == 1;
  ERR_clear_error();
  if (!cert) throw SecurityError("security: identity_certificate " + certificate + " is not a PEM certificate");
  if (!pkey)
    throw SecurityError("security: private_key " + key + " is not an unencrypted PEM private key");
  if (!matches)
    throw SecurityError("security: private_key " + key + " is not the key of identity_certificate " + certificate +
                        " (their public keys differ): give the identity's own key");
}

void set_security_properties(dds_qos_t* qos, const SecurityFiles& files) {
  for (const auto& [name, path] : files.named()) {
    if (path->empty()) throw SecurityError(std::string("security: ") + name + " is not set (expected a file path)");
    std::FILE* f = std::fopen(path->c_str(), "rb");
    if (f == nullptr)
      throw SecurityError(std::string("security: cannot read ") + name + " file " + *path + " (" +
                          std::strerror(errno) + ")");
    std::fclose(f);
  }
  require_key_of_certificate(files.identity_certificate, files.private_key);
  // The builtin plugins, by the short names Cyclone loads them by.
  struct Plugin {
    const char *prefix, *library, *init, *finalize;
  };
  static constexpr Plugin kPlugins[] = {
      {"dds.sec.auth", "dds_security_auth", "init_authentication", "finalize_authentication"},
      {"dds.sec.access", "dds_security_ac", "init_access_control", "finalize_access_control"},
      {"dds.sec.crypto", "dds_security_crypto", "init_crypto", "finalize_crypto"}};
  for (const auto& p : kPlugins) {
    const std::string prefix = p.prefix;
    dds_qset_prop(qos, (prefix + ".library.path").c_str(), p.library);
    dds_qset_prop(qos, (prefix + ".library.init").c_str(), p.init);
    dds_qset_prop(qos, (prefix + ".library.finalize").c_str(), p.finalize);
  }
  // The files, in the order of SecurityFiles::named().
  static constexpr const char* kFileProperties[] = {
      "dds.sec.auth.identity_ca",      "dds.sec.auth.identity_certificate", "dds.sec.auth.private_key",
      "dds.sec.access.permissions_ca", "dds.sec.access.governance",         "dds.sec.access.permissions"};
  const auto named = files.named();
  for (std::size_t i = 0; i < named.size(); ++i)
    dds_qset_prop(qos, kFileProperties[i], ("file:" + *named[i].second).c_str());
}

dds_entity_t create_participant(dds_domainid_t domain_id, const IncompatibleQosHandler* handler,
                                const SecurityFiles* security, bool write_batch, Entity& domain) {
  if (write_batch) {
    // The domain with CYCLONEDDS_URI's configuration and write batching on.
    const char* uri = std::getenv("CYCLONEDDS_URI");
    std::string config = uri != nullptr && *uri != '\0' ? std::string(uri) + "," : std::string();
    config += "<Internal><WriteBatch>true</WriteBatch></Internal>";
    const dds_entity_t d = dds_create_domain(domain_id, config.c_str());
    if (d == DDS_RETCODE_PRECONDITION_NOT_MET)
      throw Error("dds.write_batch: domain " + std::to_string(domain_id) +
                  " already has a participant in this process (write batching is set when the domain is made)", d);
    domain = Entity(check(d, "create domain with write batching (check CYCLONEDDS_URI)"));
  }
  dds_listener_t* listener = nullptr;
  if (handler != nullptr && *handler) {
    listener = dds_create_listener(const_cast<IncompatibleQosHandler*>(handler));
    dds_lset_offered_incompatible_qos(listener, on_offered_incompatible);
    dds_lset_requested_incompatible_qos(listener, on_requested_incompatible);
  }
  std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)> qos(dds_create_qos(), dds_delete_qos);
  std::string refused;
  if (security != nullptr) {
    try {
      set_security_properties(qos.get(), *security);
    } catch (...) {
      if (listener != nullptr) dds_delete_listener(listener);
      throw;
    }
  }
  install_log_sink();
  dds_entity_t p = 0;
  {
    std::optional<CollectedLog> collect;
    if (security != nullptr) collect.emplace(refused);
    p = dds_create_participant(domain_id, qos.get(), listener);
  }
  if (listener != nullptr) dds_delete_listener(listener);  // the participant keeps its own copy
  if (p < 0 && security != nullptr)
    throw SecurityError("create secured participant on domain " + std::to_string(domain_id) + " with identity " +
                    security->identity_certificate + " and permissions " + security->permissions + " (" +
                        (refused.empty() ? "the security plugins refused it" : refused) + ")");
  return check(p, "create participant (check CYCLONEDDS_URI and the domain id)");
}

}  // namespace

Undecodable undecodable(std::string_view topic) {
  auto& sink = log_sink();
  const std::lock_guard lock(sink.mutex);
  const auto it = sink.undecodable.find(topic);
  return it != sink.undecodable.end() ? it->second : Undecodable{};
}

Participant::Participant(dds_domainid_t domain_id, IncompatibleQosHandler on_incompatible,
                         const SecurityFiles* security, bool write_batch)
    : handler_(std::make_unique<IncompatibleQosHandler>(std::move(on_incompatible))),
      secured_(security != nullptr),
      write_batch_(write_batch) {
  Entity::operator=(Entity(create_participant(domain_id, handler_.get(), security, write_batch, domain_)));
}

dds_entity_t create_topic(const Participant& p, const dds_topic_descriptor_t* d, const char* name, const Qos& qos) {
  return check(dds_create_topic(p.get(), d, name, qos.get(), nullptr), (std::string("create topic ") + name).c_str());
}

GuardCondition::GuardCondition(const Participant& participant)
    : Entity(check(dds_create_guardcondition(participant.get()), "create guard condition")) {}

WaitSet::WaitSet(const Participant& participant)
    : Entity(check(dds_create_waitset(participant.get()), "create waitset")) {}

void WaitSet::attach(const Entity& entity, dds_attach_t token) {
  check(dds_waitset_attach(get(), entity.get(), token), "attach to waitset");
}

std::size_t WaitSet::wait(std::int64_t timeout_ns, std::span<dds_attach_t> triggered) {
  const dds_return_t n = dds_waitset_wait(get(), triggered.data(), triggered.size(), timeout_ns < 0 ? 0 : timeout_ns);
  check(n, "wait on waitset");
  return static_cast<std::size_t>(n);
}

}  // namespace als::dds
