#pragma once
// The Foxglove WebSocket protocol, version 1 (subprotocol
// "foxglove.websocket.v1"), as far as a server of JSON channels needs it:
//   server → client: serverInfo and advertise (JSON text), message data
//     (binary: opcode 0x01, uint32 subscription id, uint64 receive time [ns],
//     the payload; little-endian), status (JSON text)
//   client → server: subscribe and unsubscribe (JSON text)
// Foxglove, Lichtblick and the bundled page speak it alike.

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <optional>

#include <nlohmann/json.hpp>

namespace als::console::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::uint8_t kMessageData = 0x01;

struct Channel {
  std::uint32_t id{0};
  std::string topic;        //!< the DDS topic name
  std::string schema_name;  //!< the IDL type, als.wire.*
  nlohmann::json schema;    //!< a JSON Schema of the payload
};

std::string server_info(std::string_view name, std::string_view session_id, const nlohmann::json& metadata);
std::string advertise(const std::vector<Channel>& channels);
//! level: 0 info, 1 warning, 2 error.
std::string status(int level, std::string_view message);
//! The binary message-data frame.
std::string message_data(std::uint32_t subscription_id, std::uint64_t receive_time_ns, std::string_view payload);

struct Subscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  //!< (subscription id, channel id)
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct Ignored {
  std::string op;  //!< a valid message this server does not act on
};
struct Invalid {
  std::string why;
};
using ClientMessage = std::variant<Subscribe, Unsubscribe, Ignored, Invalid>;

//! Parses one text message from a client; never throws.
ClientMessage parse_client(std::string_view text);

}  // namespace als::console::foxglove
