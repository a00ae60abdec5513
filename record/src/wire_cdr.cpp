#include "als/record/wire_cdr.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "als_dds/topic_names.hpp"
#include "als_dds/wire_fields.hpp"

namespace als::record {

namespace {

// Reads members in order, aligned as the encapsulation's representation asks.
class CdrIn {
 public:
  explicit CdrIn(std::span<const std::uint8_t> cdr) : b_(cdr) {
    if (b_.size() < 4) throw CdrError("CDR payload of " + std::to_string(b_.size()) + " bytes: no encapsulation header");
    const unsigned id = (static_cast<unsigned>(b_[0]) << 8) | b_[1];
    switch (id) {
      case 0x0000: big_ = true; break;
      case 0x0001: break;
      case 0x0006: big_ = true; xcdr2_ = true; break;
      case 0x0007: xcdr2_ = true; break;
      default: {
        char h[8];
        std::snprintf(h, sizeof h, "0x%04x", id);
        throw CdrError(std::string("CDR representation ") + h + " is not plain XCDR1 or XCDR2");
      }
    }
    pos_ = 4;
  }

  template <class T>
  void operator()(T& v) {
    if constexpr (std::is_enum_v<T>) {
      // Checked before the cast: an enum holding no enumerator is undefined.
      std::uint32_t raw = 0;
      prim(raw);
      if (raw > wire::max_enumerator<T>())
        throw CdrError(std::string(wire::enum_type_name(T{})) + " " + std::to_string(raw) + " is no enumerator of als.idl");
      v = static_cast<T>(raw);
    } else if constexpr (std::is_same_v<T, bool>) {
      std::uint8_t raw = 0;
      prim(raw);
      if (raw > 1) throw CdrError("a boolean of value " + std::to_string(raw) + " at byte " + std::to_string(pos_ - 1));
      v = raw != 0;
    } else if constexpr (std::is_array_v<T>) {
      for (auto& e : v) (*this)(e);
    } else {
      prim(v);
    }
  }
  //! A sequence's length, after the DHEADER XCDR2 puts before a sequence of structs.
  std::uint32_t sequence_length(std::size_t min_element_bytes) {
    if (xcdr2_) {
      std::uint32_t dheader = 0;
      prim(dheader);
    }
    std::uint32_t n = 0;
    prim(n);
    if (n > (b_.size() - pos_) / min_element_bytes)
      throw CdrError("a sequence of " + std::to_string(n) + " elements in " + std::to_string(b_.size() - pos_) +
                     " bytes");
    return n;
  }

 private:
  template <class T>
  void prim(T& v) {
    const std::size_t size = sizeof(T);
    const std::size_t align = std::min<std::size_t>(size, xcdr2_ ? 4 : 8);
    const std::size_t body = pos_ - 4;
    pos_ += (align - body % align) % align;
    if (pos_ > b_.size() || b_.size() - pos_ < size)
      throw CdrError("CDR payload of " + std::to_string(b_.size()) + " bytes ends inside a member at byte " +
                     std::to_string(pos_));
    std::array<std::uint8_t, sizeof(T)> raw;
    std::memcpy(raw.data(), b_.data() + pos_, size);
    if (big_) std::reverse(raw.begin(), raw.end());
    std::memcpy(&v, raw.data(), size);
    pos_ += size;
  }
  std::span<const std::uint8_t> b_;
  std::size_t pos_{0};
  bool big_{false}, xcdr2_{false};
};

// Writes members in order: XCDR1, little-endian.
class CdrOut {
 public:
  CdrOut() : b_{0x00, 0x01, 0x00, 0x00} {}
  template <class T>
  void operator()(const T& v) {
    if constexpr (std::is_enum_v<T>) {
      prim(static_cast<std::uint32_t>(v));
    } else if constexpr (std::is_same_v<T, bool>) {
      prim(static_cast<std::uint8_t>(v ? 1 : 0));
    } else if constexpr (std::is_array_v<T>) {
      for (const auto& e : v) (*this)(e);
    } else {
      prim(v);
    }
  }
  void length(std::uint32_t n) { prim(n); }
  std::vector<std::uint8_t> take() { return std::move(b_); }

 private:
  template <class T>
  void prim(T v) {
    const std::size_t size = sizeof(T);
    while ((b_.size() - 4) % size != 0) b_.push_back(0);
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, size);  // little-endian host (x86-64, aarch64)
    b_.insert(b_.end(), raw, raw + size);
  }
  std::vector<std::uint8_t> b_;
};

// als.idl's members, in its order (als_dds/wire_fields.hpp): one list for
// reading and writing.
template <class Io, class S>
void members(Io& io, S& s) {
  wire::for_each_field(s, [&](const char*, const char*, auto& member) { io(member); });
}

template <class S>
void decode_plain(std::span<const std::uint8_t> cdr, S& out) {
  CdrIn in(cdr);
  S s{};
  members(in, s);
  out = s;
}

template <class S>
std::vector<std::uint8_t> encode_plain(const S& s) {
  CdrOut out;
  members(out, s);
  return out.take();
}

constexpr RecordedTopic kTopics[] = {
    {dds::kRadarTopic, "als::wire::RadarSample", true},   {dds::kCommandTopic, "als::wire::PitchCommand", true},
    {dds::kPlanTopic, "als::wire::ApproachPlan", false},  {dds::kStatusTopic, "als::wire::TrackerStatus", false},
    {dds::kTruthTopic, "als::wire::AircraftTruth", true}, {dds::kReportTopic, "als::wire::AircraftReport", true},
    {dds::kAirDataTopic, "als::wire::AircraftAirData", true},
    {dds::kLateralTopic, "als::wire::LateralSample", true},   {dds::kBankTopic, "als::wire::BankCommand", true},
};

}  // namespace

void decode(std::span<const std::uint8_t> cdr, als_wire_RadarSample& out) { decode_plain(cdr, out); }
void decode(std::span<const std::uint8_t> cdr, als_wire_PitchCommand& out) { decode_plain(cdr, out); }
void decode(std::span<const std::uint8_t> cdr, als_wire_ApproachPlan& out) { decode_plain(cdr, out); }
void decode(std::span<const std::uint8_t> cdr, als_wire_AircraftTruth& out) { decode_plain(cdr, out); }
void decode(std::span<const std::uint8_t> cdr, als_wire_AircraftAirData& out) { decode_plain(cdr, out); }
void decode(std::span<const std::uint8_t> cdr, als_wire_LateralSample& out) { decode_plain(cdr, out); }
void decode(std::span<const std::uint8_t> cdr, als_wire_BankCommand& out) { decode_plain(cdr, out); }
void decode(std::span<const std::uint8_t> cdr, als_wire_AircraftReport& out) { decode_plain(cdr, out); }

void decode(std::span<const std::uint8_t> cdr, DecodedStatus& out) {
  CdrIn in(cdr);
  DecodedStatus d;
  members(in, d.status);
  const std::uint32_t n = in.sequence_length(sizeof(als_wire_AircraftStatus) / 2);
  d.aircraft.resize(n);
  for (auto& a : d.aircraft) members(in, a);
  out = std::move(d);
}

std::vector<std::uint8_t> encode(const als_wire_RadarSample& s) { return encode_plain(s); }
std::vector<std::uint8_t> encode(const als_wire_PitchCommand& s) { return encode_plain(s); }
std::vector<std::uint8_t> encode(const als_wire_ApproachPlan& s) { return encode_plain(s); }
std::vector<std::uint8_t> encode(const als_wire_AircraftTruth& s) { return encode_plain(s); }
std::vector<std::uint8_t> encode(const als_wire_AircraftAirData& s) { return encode_plain(s); }
std::vector<std::uint8_t> encode(const als_wire_LateralSample& s) { return encode_plain(s); }
std::vector<std::uint8_t> encode(const als_wire_BankCommand& s) { return encode_plain(s); }
std::vector<std::uint8_t> encode(const als_wire_AircraftReport& s) { return encode_plain(s); }

std::vector<std::uint8_t> encode(const DecodedStatus& s) {
  CdrOut out;
  members(out, s.status);
  out.length(static_cast<std::uint32_t>(s.aircraft.size()));
  for (const auto& a : s.aircraft) members(out, a);
  return out.take();
}

std::span<const RecordedTopic> recorded_topics() noexcept { return kTopics; }

std::uint32_t key_of(std::span<const std::uint8_t> cdr) {
  CdrIn in(cdr);
  std::uint32_t key = 0;
  in(key);
  return key;
}

Numbered numbered_of(std::span<const std::uint8_t> cdr) {
  CdrIn in(cdr);
  Numbered n{0, 0};
  in(n.key);
  in(n.seq);
  return n;
}

std::string_view dispose_json_schema() noexcept {
  return R"js({"type":"object","title":"als.InstanceDisposed","required":["topic","key"],)js"
         R"js("properties":{"topic":{"type":"string","description":"the DDS topic of the disposed instance"},)js"
         R"js("key":{"type":"integer","description":"its first key: aircraft_id (tracker_id for a status page)"},)js"
         R"js("sequence":{"type":"integer","description":"the recorded data message that carried the dispose"}}})js";
}

std::string dispose_json(std::string_view topic, std::uint32_t key, std::optional<std::uint32_t> sequence) {
  nlohmann::json j = {{"topic", topic}, {"key", key}};
  if (sequence) j["sequence"] = *sequence;
  return j.dump();
}

Dispose parse_dispose(std::span<const std::uint8_t> json) {
  const auto j = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("topic") || !j["topic"].is_string() || !j.contains("key") ||
      !j["key"].is_number_unsigned())
    throw CdrError("a dispose record is not {\"topic\": string, \"key\": integer, ...}");
  Dispose d{j["topic"].get<std::string>(), j["key"].get<std::uint32_t>(), std::nullopt};
  if (j.contains("sequence") && j["sequence"].is_number_unsigned()) d.sequence = j["sequence"].get<std::uint32_t>();
  return d;
}

}  // namespace als::record
