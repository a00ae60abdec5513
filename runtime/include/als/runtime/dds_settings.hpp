#pragma once
// The [dds] section that every DDS program of als reads.

#include <cstdint>
#include <functional>

#include "als/config/parameter_table.hpp"

namespace als::runtime {

//! [dds] section, shared by every DDS program.
struct DdsSettings {
  std::uint64_t domain_id{0};   //!< DDS domain (0..230)
  bool radar_reliable{true};    //!< reliable radar topic (see topics.hpp)
  //! Liveliness lease the readers request of their peers' writers [s]; 0:
  //! none (matches any writer, e.g. another vendor's radar offering none).
  double peer_lease_s{0.0};
  double offered_lease_s{1.0};  //!< liveliness lease the periodic writers offer [s]
  std::int64_t ownership_strength{0};  //!< command writers: the higher wins (hot standby)
  void validate() const;
};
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
}

}  // namespace als::runtime
