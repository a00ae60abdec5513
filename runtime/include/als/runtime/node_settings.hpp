#pragma once
// A program that joins the loop's DDS domain is a node: its participant
// ([dds], [shard], [security]), its real-time thread ([realtime]) and its
// HTTP endpoint ([http]). The five sections, their parameter-table entries
// and their checks are written here once; als-tracker and als-sim take the
// lot (their configs derive from NodeSettings), and open_participant
// (dds_settings.hpp) opens the participant from them.

#include <functional>
#include <string>

#include "als/config/parameter_table.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als/runtime/http_settings.hpp"
#include "als/runtime/realtime.hpp"

namespace als::runtime {

struct NodeSettings {
  DdsSettings dds{};
  ShardSettings shard{};  //!< the tracker: the shard served; the simulator: the trackers' shards
  SecuritySettings security{};
  RealtimeSettings realtime{};
  HttpSettings http{};

  //! Checks the five sections; throws ConfigError naming "section.key".
  void validate_node() const;
};

//! The five sections' entries; http_what says what the program serves over HTTP.
template <class Root>
void add_node_entries(ParameterTable<Root>& t, std::function<NodeSettings&(Root&)> node, const std::string& http_what) {
  add_dds_entries<Root>(t, [node](Root& r) -> DdsSettings& { return node(r).dds; });
  add_shard_entries<Root>(t, [node](Root& r) -> ShardSettings& { return node(r).shard; });
  add_security_entries<Root>(t, [node](Root& r) -> SecuritySettings& { return node(r).security; });
  add_realtime_entries<Root>(t, [node](Root& r) -> RealtimeSettings& { return node(r).realtime; });
  add_http_entries<Root>(t, "http", [node](Root& r) -> HttpSettings& { return node(r).http; }, http_what);
}

}  // namespace als::runtime
