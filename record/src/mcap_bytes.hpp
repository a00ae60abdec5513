#pragma once
// The specification's serialization, both ways: little-endian integers,
// String, Map, length-prefixed records. Private to the MCAP writer and reader.

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "als/record/mcap.hpp"

namespace als::record {

inline constexpr std::uint64_t kFooterContentBytes = 8 + 8 + 4;

//! Appends to a byte vector.
class Bytes {
 public:
  explicit Bytes(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void raw(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void magic() {
    for (const std::uint8_t c : kMagic) out_.push_back(c);  // (insert of the array trips GCC 12's -Wstringop-overflow)
  }
  void str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void map(const StringMap& m) {
    std::size_t n = 0;
    for (const auto& [k, v] : m) n += 8 + k.size() + v.size();
    u32(static_cast<std::uint32_t>(n));
    for (const auto& [k, v] : m) {
      str(k);
      str(v);
    }
  }
  //! Opcode and a length to be patched by end(); returns where the length is.
  std::size_t begin(Opcode op) {
    u8(static_cast<std::uint8_t>(op));
    const std::size_t at = out_.size();
    u64(0);
    return at;
  }
  void end(std::size_t at) {
    std::uint64_t n = out_.size() - at - 8;
    for (int i = 0; i < 8; ++i) out_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(n >> (8 * i));
  }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

inline void put_schema(Bytes& b, const Schema& s) {
  const auto at = b.begin(Opcode::kSchema);
  b.u16(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.u32(static_cast<std::uint32_t>(s.data.size()));
  b.raw(s.data);
  b.end(at);
}

inline void put_channel(Bytes& b, const Channel& c) {
  const auto at = b.begin(Opcode::kChannel);
  b.u16(c.id);
  b.u16(c.schema_id);
  b.str(c.topic);
  b.str(c.message_encoding);
  b.map(c.metadata);
  b.end(at);
}

//! Reads fields of one record's content; every read is bounds-checked and a
//! short one throws FormatError at the field's offset in the file.
class Fields {
 public:
  Fields(std::span<const std::uint8_t> content, std::uint64_t file_offset, const char* record)
      : b_(content), base_(file_offset), record_(record) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1, "uint8")); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2, "uint16")); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4, "uint32")); }
  std::uint64_t u64() { return le(8, "uint64"); }
  std::span<const std::uint8_t> take(std::uint64_t n, const char* what) {
    need(n, what);
    auto s = b_.subspan(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  std::string str(const char* what) {
    const std::uint32_t n = u32();
    const auto s = take(n, what);
    return std::string(s.begin(), s.end());
  }
  StringMap map(const char* what) {
    const std::uint32_t n = u32();
    Fields m(take(n, what), offset(), record_);
    StringMap out;
    while (!m.done()) {
      std::string k = m.str(what);
      out[std::move(k)] = m.str(what);
    }
    return out;
  }
  std::span<const std::uint8_t> rest() { return take(b_.size() - pos_, "data"); }
  bool done() const noexcept { return pos_ == b_.size(); }
  std::uint64_t offset() const noexcept { return base_ + pos_; }
  [[noreturn]] void fail(const std::string& what) const { throw FormatError(offset(), std::string(record_) + ": " + what); }

 private:
  void need(std::uint64_t n, const char* what) const {
    if (n > b_.size() - pos_)
      fail(std::string(what) + " needs " + std::to_string(n) + " bytes, the record has " +
           std::to_string(b_.size() - pos_) + " left");
  }
  std::uint64_t le(int n, const char* what) {
    need(static_cast<std::uint64_t>(n), what);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b_[pos_ + static_cast<std::size_t>(i)]) << (8 * i);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  std::span<const std::uint8_t> b_;
  std::size_t pos_{0};
  std::uint64_t base_;
  const char* record_;
};

}  // namespace als::record
