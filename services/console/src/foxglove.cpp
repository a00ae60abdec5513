#include "als/console/foxglove.hpp"

namespace als::console::foxglove {

using nlohmann::json;

std::string server_info(std::string_view name, std::string_view session_id, const json& metadata) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", metadata},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema.dump()},
                    {"schemaEncoding", "jsonschema"}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status(int level, std::string_view message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}

std::string message_data(std::uint32_t subscription_id, std::uint64_t receive_time_ns, std::string_view payload) {
  std::string f(13 + payload.size(), '\0');
  f[0] = static_cast<char>(kMessageData);
  for (std::size_t i = 0; i < 4; ++i) f[1 + i] = static_cast<char>((subscription_id >> (8 * i)) & 0xFFU);
  for (std::size_t i = 0; i < 8; ++i) f[5 + i] = static_cast<char>((receive_time_ns >> (8 * i)) & 0xFFU);
  f.replace(13, payload.size(), payload);
  return f;
}

ClientMessage parse_client(std::string_view text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Invalid{"not a JSON object"};
  if (!j.contains("op") || !j["op"].is_string()) return Invalid{"no \"op\" string"};
  const auto op = j["op"].get<std::string>();
  const auto id = [](const json& v) -> std::optional<std::uint32_t> {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 0xFFFFFFFFULL) return std::nullopt;
    return static_cast<std::uint32_t>(v.get<std::uint64_t>());
  };
  if (op == "subscribe") {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array())
      return Invalid{"subscribe: \"subscriptions\" must be an array"};
    Subscribe s;
    for (const auto& e : j["subscriptions"]) {
      if (!e.is_object() || !e.contains("id") || !e.contains("channelId"))
        return Invalid{"subscribe: each subscription needs \"id\" and \"channelId\""};
      const auto sub = id(e["id"]), channel = id(e["channelId"]);
      if (!sub || !channel) return Invalid{"subscribe: \"id\" and \"channelId\" must be uint32"};
      s.subscriptions.emplace_back(*sub, *channel);
    }
    return s;
  }
  if (op == "unsubscribe") {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array())
      return Invalid{"unsubscribe: \"subscriptionIds\" must be an array"};
    Unsubscribe u;
    for (const auto& e : j["subscriptionIds"]) {
      const auto sub = id(e);
      if (!sub) return Invalid{"unsubscribe: subscription ids must be uint32"};
      u.subscription_ids.push_back(*sub);
    }
    return u;
  }
  return Ignored{op};
}

}  // namespace als::console::foxglove
