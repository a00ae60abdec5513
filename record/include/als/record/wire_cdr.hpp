#pragma once
// The als wire types in CDR, as DDS serializes them on the wire and as a
// recording keeps them: a 4-byte encapsulation header (the representation
// id, big-endian, and 2 option bytes), then the @final struct's members in
// declaration order. Both representations a DDS writer may use are read:
//
//   XCDR1  CDR_BE 0x0000, CDR_LE 0x0001: each primitive aligned to its size
//   XCDR2  CDR2_BE 0x0006, CDR2_LE 0x0007 (PLAIN_CDR2): aligned to at most
//          4, and a sequence of structs preceded by its byte length (DHEADER)
//
// Alignment counts from the end of the encapsulation header. The member
// lists below are als.idl's, in its order; a payload that is short, has an
// unknown header or an enumerator out of range is a CdrError, never a read
// past its end. This needs no DDS library: the offline study reads
// recordings with it.

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "als.h"

namespace als::record {

class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! TrackerStatus with its aircraft in a vector (the wire struct's sequence
//! is left empty).
struct DecodedStatus {
  als_wire_TrackerStatus status{};
  std::vector<als_wire_AircraftStatus> aircraft;
};

void decode(std::span<const std::uint8_t> cdr, als_wire_RadarSample& out);
void decode(std::span<const std::uint8_t> cdr, als_wire_PitchCommand& out);
void decode(std::span<const std::uint8_t> cdr, als_wire_ApproachPlan& out);
void decode(std::span<const std::uint8_t> cdr, als_wire_AircraftTruth& out);
void decode(std::span<const std::uint8_t> cdr, als_wire_AircraftAirData& out);
void decode(std::span<const std::uint8_t> cdr, als_wire_LateralSample& out);
void decode(std::span<const std::uint8_t> cdr, als_wire_BankCommand& out);
void decode(std::span<const std::uint8_t> cdr, als_wire_AircraftReport& out);
void decode(std::span<const std::uint8_t> cdr, DecodedStatus& out);

//! XCDR1 little-endian (what Cyclone DDS writes for these types), for tests
//! and tools that make recordings without DDS.
std::vector<std::uint8_t> encode(const als_wire_RadarSample& s);
std::vector<std::uint8_t> encode(const als_wire_PitchCommand& s);
std::vector<std::uint8_t> encode(const als_wire_ApproachPlan& s);
std::vector<std::uint8_t> encode(const als_wire_AircraftTruth& s);
std::vector<std::uint8_t> encode(const als_wire_AircraftAirData& s);
std::vector<std::uint8_t> encode(const als_wire_LateralSample& s);
std::vector<std::uint8_t> encode(const als_wire_BankCommand& s);
std::vector<std::uint8_t> encode(const als_wire_AircraftReport& s);
std::vector<std::uint8_t> encode(const DecodedStatus& s);

//! als.idl's text, the schema a recording embeds (encoding "omgidl").
std::string_view wire_idl() noexcept;

//! The key of any als type: its first member (aircraft_id, or the status's
//! tracker_id), also all a key-only (dispose) payload holds.
std::uint32_t key_of(std::span<const std::uint8_t> cdr);
//! The key and seq of a numbered als type (RecordedTopic::numbered: radar
//! sample, command, truth, report): its first two members, read in one pass.
struct Numbered {
  std::uint32_t key;
  std::uint64_t seq;
};
Numbered numbered_of(std::span<const std::uint8_t> cdr);

//! Disposes are recorded on a channel of their own, one JSON message each:
//!   {"topic": "als_radar_sample", "key": 7, "sequence": 401}
//! sequence: the recorded data message of the same topic that carried the
//! dispose (a write-and-dispose); absent for a plain (key-only) dispose.
inline constexpr const char* kDisposeTopic = "als_instance_disposed";
inline constexpr const char* kDisposeSchemaName = "als.InstanceDisposed";
std::string_view dispose_json_schema() noexcept;
std::string dispose_json(std::string_view topic, std::uint32_t key, std::optional<std::uint32_t> sequence);
struct Dispose {
  std::string topic;
  std::uint32_t key{0};
  std::optional<std::uint32_t> sequence;
};
//! Throws CdrError for a message that is not such an object.
Dispose parse_dispose(std::span<const std::uint8_t> json);

//! One recorded topic: its DDS topic name and the fully qualified IDL name
//! of its type, the recording's channel topic and schema name.
struct RecordedTopic {
  const char* topic;
  const char* type_name;
  bool numbered;  //!< its writer numbers the samples of each key (a seq after the key)
};
//! Every als topic, in als.idl's order of the types.
std::span<const RecordedTopic> recorded_topics() noexcept;

}  // namespace als::record
