#pragma once
// The [dds] and [security] sections that every DDS program of als reads.

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "als/config/parameter_table.hpp"
#include "als_dds/dds.hpp"

namespace als::runtime {

struct ShardSettings;

//! [dds] section, shared by every DDS program.
struct DdsSettings {
  std::uint64_t domain_id{0};   //!< DDS domain (0..230)
  bool radar_reliable{true};    //!< reliable radar topic (see topics.hpp)
  //! Liveliness lease the readers request of their peers' writers [s]; 0:
  //! none (matches any writer, e.g. another vendor's radar offering none).
  double peer_lease_s{0.0};
  double offered_lease_s{1.0};  //!< liveliness lease the periodic writers offer [s]
  std::int64_t ownership_strength{0};  //!< command writers: the higher wins (hot standby)
  //! The hot writer (the tracker's commands, the sim's radar) sends a batch
  //! of samples in one message: fewer packets, signatures and wake-ups, for
  //! the time it takes to make the batch.
  bool write_batch{false};
  //! The loop's periodic endpoints (radar samples, commands) leave out the
  //! DDS deadline, the one QoS of theirs that Cyclone's shared-memory
  //! transport (iceoryx) refuses, so that on one host the samples go through
  //! shared memory when CYCLONEDDS_URI enables it and iox-roudi runs. The
  //! programs log which endpoints got it. A bench option: the transport
  //! drops what overflows its queue and a hot standby does not take over.
  bool shared_memory{false};
  void validate() const;
};
//! dds.shared_memory with more than one shard: refused (Cyclone's shared
//! memory does not keep the shards' DDS partitions apart).
void require_shared_memory_unsharded(const DdsSettings& d, const ShardSettings& s);

//! With shared_memory on: logs which of the named endpoints Cyclone serves
//! over shared memory, and warns of each one it does not (what it needs).
//! Off: nothing.
void report_shared_memory(const DdsSettings& s,
                          std::initializer_list<std::pair<const char*, const dds::Entity*>> endpoints);

template <class Root>
void add_dds_entries(ParameterTable<Root>& t, std::function<DdsSettings&(Root&)> dds) {
  t.add("dds", "domain_id", "-", "DDS domain id (0..230); the XML config comes from CYCLONEDDS_URI",
        [dds](Root& r) { return &dds(r).domain_id; });
  t.add("dds", "radar_reliable", "-", "reliable radar samples (false: best effort, matches any radar writer)",
        [dds](Root& r) { return &dds(r).radar_reliable; });
  t.add("dds", "peer_lease_s", "s",
        "liveliness lease requested of the peer's writers (0: none); a dead peer is reported after it",
        [dds](Root& r) { return &dds(r).peer_lease_s; });
  t.add("dds", "offered_lease_s", "s", "liveliness lease the periodic writers offer (radar, commands)",
        [dds](Root& r) { return &dds(r).offered_lease_s; });
  t.add("dds", "ownership_strength", "-",
        "strength of the command writer under exclusive ownership: the standby runs lower than the primary",
        [dds](Root& r) { return &dds(r).ownership_strength; });
  t.add("dds", "write_batch", "-",
        "the hot writer (commands, radar) sends the samples of one batch in one message (fewer packets and "
        "signatures, the batch's time of latency)",
        [dds](Root& r) { return &dds(r).write_batch; });
  t.add("dds", "shared_memory", "-",
        "radar and command endpoints without a DDS deadline, so that Cyclone's shared-memory transport can carry "
        "them on one host (CYCLONEDDS_URI with SharedMemory enabled, iox-roudi running); a bench option: it drops "
        "samples under load and gives no hot standby",
        [dds](Root& r) { return &dds(r).shared_memory; });
}

//! [shard] section: aircraft split between trackers. Each shard's radar
//! samples, reports, plans and commands travel in a DDS partition of its
//! own ("als.shard.K"), so a tracker that serves shard K never receives
//! another shard's samples: DDS matches its readers to that partition's
//! writers only. Each shard may have its hot standby (exclusive ownership,
//! as without shards). count 1: one tracker for every aircraft, the default
//! partition.
struct ShardSettings {
  std::uint64_t count{1};        //!< shards (1: no sharding)
  std::uint64_t index{0};        //!< the shard this tracker serves (0 .. count − 1)
  std::string by{"range"};       //!< range: shard = ((id − 1) / range_size) mod count; hash: a hash of the id
  std::uint64_t range_size{100}; //!< range: aircraft ids per range
  bool sharded() const noexcept { return count > 1; }
  //! The shard of an aircraft id.
  std::uint32_t shard_of(std::uint32_t aircraft_id) const noexcept;
  //! The partition of shard k ("" when not sharded: the default partition).
  std::string partition(std::uint64_t k) const;
  //! Shard k's partition as an endpoint's list (empty when not sharded: the default partition).
  std::vector<std::string> partitions_of(std::uint64_t k) const;
  void validate() const;
};
template <class Root>
void add_shard_entries(ParameterTable<Root>& t, std::function<ShardSettings&(Root&)> sh) {
  t.add("shard", "count", "-", "shards the aircraft are split into, one tracker (and its standby) each; 1: none",
        [sh](Root& r) { return &sh(r).count; });
  t.add("shard", "index", "-", "the shard served (0 .. count - 1): its DDS partition is als.shard.<index>",
        [sh](Root& r) { return &sh(r).index; });
  t.add("shard", "by", "-", "range: shard ((id - 1) / range_size) mod count; hash: a hash of the id, mod count",
        [sh](Root& r) { return &sh(r).by; });
  t.add("shard", "range_size", "-", "range: aircraft ids per range", [sh](Root& r) { return &sh(r).range_size; });
}

//! [security] section: the participant's DDS Security identity. Secured by
//! default; the files default to the layout als-pki writes under pki_dir.
struct SecuritySettings {
  bool enabled{true};                //!< false: an open participant (warned loudly)
  std::string pki_dir{"/etc/als/pki"};
  std::string identity;              //!< the identity's name in pki_dir: tracker-primary, simulator, ...
  // Each empty: derived from pki_dir and identity.
  std::string identity_ca, identity_certificate, private_key, permissions_ca, governance, permissions;

  //! Secured as identity, from the installation's PKI.
  static SecuritySettings of(std::string identity) {
    SecuritySettings s;
    s.identity = std::move(identity);
    return s;
  }
  //! As a command line gives it (--identity, --pki-dir, --open, --private-key).
  static SecuritySettings of(std::string identity, std::string pki_dir, bool enabled, std::string private_key = {}) {
    SecuritySettings s = of(std::move(identity));
    s.pki_dir = std::move(pki_dir);
    s.enabled = enabled;
    s.private_key = std::move(private_key);
    return s;
  }
  //! The files to secure the participant with; nullopt when open.
  std::optional<dds::SecurityFiles> files() const;
  void validate() const;
};
template <class Root>
void add_security_entries(ParameterTable<Root>& t, std::function<SecuritySettings&(Root&)> sec) {
  t.add("security", "enabled", "-",
        "DDS Security on (authenticated, access-controlled, encrypted); false runs open, with a warning",
        [sec](Root& r) { return &sec(r).enabled; });
  t.add("security", "pki_dir", "-", "the folder als-pki made: CAs, governance, identities and permissions",
        [sec](Root& r) { return &sec(r).pki_dir; });
  t.add("security", "identity", "-", "this program's identity in pki_dir (its .pem, .key and permissions_*.p7s)",
        [sec](Root& r) { return &sec(r).identity; });
  const auto file = [&t, sec](const char* key, const char* what, std::string SecuritySettings::*m) {
    t.add("security", key, "-", std::string(what) + " (empty: from pki_dir and identity)",
          [sec, m](Root& r) { return &(sec(r).*m); });
  };
  file("identity_ca", "the identity CA's certificate", &SecuritySettings::identity_ca);
  file("identity_certificate", "this program's certificate", &SecuritySettings::identity_certificate);
  file("private_key", "this program's private key", &SecuritySettings::private_key);
  file("permissions_ca", "the permissions CA's certificate", &SecuritySettings::permissions_ca);
  file("governance", "the signed governance document", &SecuritySettings::governance);
  file("permissions", "this program's signed permissions document", &SecuritySettings::permissions);
}

//! The program's participant on domain_id, secured as s says (a file or a
//! document refused: throws dds::SecurityError naming it; never falls back to
//! open). Logs the identity it runs with, or a loud warning when it runs
//! open; incompatible-QoS events go to the log as warnings.
dds::Participant open_participant(std::uint64_t domain_id, const SecuritySettings& s, const char* program,
                                  bool write_batch = false);

}  // namespace als::runtime
