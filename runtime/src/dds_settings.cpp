#include "als/runtime/dds_settings.hpp"
#include "als/runtime/node_settings.hpp"

#include <spdlog/spdlog.h>

#include "als/runtime/mix32.hpp"

#include "als/blocks/parameter_error.hpp"
#include "als/config/config.hpp"

namespace als::runtime {

void DdsSettings::validate() const {
  require_closed("domain_id", static_cast<double>(domain_id), 0.0, 230.0);
  require_closed("peer_lease_s", peer_lease_s, 0.0, 3600.0);
  require_closed("offered_lease_s", offered_lease_s, 0.001, 3600.0);
  require_closed("ownership_strength", static_cast<double>(ownership_strength), -2147483648.0, 2147483647.0);
}

void require_shared_memory_unsharded(const DdsSettings& d, const ShardSettings& s) {
  if (d.shared_memory && s.sharded())
    throw ParameterError("shared_memory", 1.0,
                         "false when [shard] count > 1 (Cyclone's shared memory hands a sample to every reader of "
                         "the topic on the host, whatever its partition: a tracker would receive every shard's)");
}

void report_shared_memory(const DdsSettings& s,
                          std::initializer_list<std::pair<const char*, const dds::Entity*>> endpoints) {
  if (!s.shared_memory) return;
  std::string on, off;
  for (const auto& [name, e] : endpoints) {
    std::string& list = e->shared_memory() ? on : off;
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  if (!on.empty()) {
    spdlog::info("shared memory (iceoryx) carries: {}", on);
    spdlog::warn("dds.shared_memory: on Cyclone 0.10 a burst beyond iceoryx's subscriber queue is dropped without a "
                 "DDS loss report, and a hot standby does not take over; for a few aircraft on one host, not a "
                 "deployment (docs/dds.md, Shared memory)");
  }
  if (!off.empty())
    spdlog::warn("dds.shared_memory is on, but Cyclone gives no shared memory to: {} (it needs SharedMemory enabled "
                 "in CYCLONEDDS_URI, iox-roudi running, and no DDS deadline on either side); these go over the "
                 "network",
                 off);
}

std::uint32_t ShardSettings::shard_of(std::uint32_t aircraft_id) const noexcept {
  if (count <= 1) return 0;
  if (by == "hash") {
    return static_cast<std::uint32_t>(mix32(aircraft_id) % count);
  }
  const std::uint64_t id = aircraft_id == 0 ? 0 : aircraft_id - 1;
  return static_cast<std::uint32_t>((id / range_size) % count);
}

std::string ShardSettings::partition(std::uint64_t k) const {
  return count <= 1 ? std::string() : "als.shard." + std::to_string(k);
}

std::vector<std::string> ShardSettings::partitions_of(std::uint64_t k) const {
  if (!sharded()) return {};
  return {partition(k)};
}

void ShardSettings::validate() const {
  require_closed("count", static_cast<double>(count), 1.0, 1024.0);
  require_closed("index", static_cast<double>(index), 0.0, static_cast<double>(count - 1));
  require_one_of("shard.by", by, {"range", "hash"});
  require_closed("range_size", static_cast<double>(range_size), 1.0, 4294967295.0);
}

std::optional<dds::SecurityFiles> SecuritySettings::files() const {
  if (!enabled) return std::nullopt;
  const auto in_dir = [this](const std::string& set, const std::string& name) {
    return !set.empty() ? set : pki_dir + "/" + name;
  };
  dds::SecurityFiles f;
  f.identity_ca = in_dir(identity_ca, "identity_ca.pem");
  f.identity_certificate = in_dir(identity_certificate, identity + ".pem");
  f.private_key = in_dir(private_key, identity + ".key");
  f.permissions_ca = in_dir(permissions_ca, "permissions_ca.pem");
  f.governance = in_dir(governance, "governance.p7s");
  f.permissions = in_dir(permissions, "permissions_" + identity + ".p7s");
  return f;
}

void SecuritySettings::validate() const {
  if (!enabled) return;
  const bool derived = identity_certificate.empty() || private_key.empty() || permissions.empty() ||
                       identity_ca.empty() || permissions_ca.empty() || governance.empty();
  if (derived && pki_dir.empty())
    throw ConfigError("security.pki_dir = \"\": expected the folder als-pki made (or every file named)");
  if ((identity_certificate.empty() || private_key.empty() || permissions.empty()) && identity.empty())
    throw ConfigError("security.identity = \"\": expected an identity's name in pki_dir (for example tracker-primary)");
}

dds::Participant open_participant(std::uint64_t domain_id, const SecuritySettings& s, const char* program,
                                  bool write_batch) {
  const auto files = s.files();
  if (!files)
    spdlog::warn("{} RUNS OPEN: security.enabled=false. Any process on the DDS domain can read every sample and "
               "publish radar samples, approach plans and pitch commands; nothing is authenticated or encrypted. "
               "Run secured (security.enabled=true, an identity from als-pki) beside a real radar.",
               program);
  dds::Participant p(static_cast<dds_domainid_t>(domain_id), [](const std::string& m) { spdlog::warn("DDS: {}", m); },
                     files ? &*files : nullptr, write_batch);
  if (files) spdlog::info("DDS Security on: identity {}, permissions {}", files->identity_certificate, files->permissions);
  return p;
}

void NodeSettings::validate_node() const {
  validate_section("dds", [&] {
    dds.validate();
    require_shared_memory_unsharded(dds, shard);
  });
  validate_section("shard", [&] { shard.validate(); });
  security.validate();
  validate_section("realtime", [&] { realtime.validate(); });
  validate_section("http", [&] { http.validate(); });
}

}  // namespace als::runtime
