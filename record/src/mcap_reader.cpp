#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <set>
#include <system_error>
#include <utility>

#include <zlib.h>
#include <zstd.h>

#include "als/record/mcap.hpp"
#include "mcap_bytes.hpp"

namespace als::record {

FormatError::FormatError(std::uint64_t offset, const std::string& what)
    : std::runtime_error("offset " + std::to_string(offset) + ": " + what), offset_(offset) {}

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) noexcept {
  uLong c = crc;
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  while (n > 0) {
    const uInt step = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    c = ::crc32(c, p, step);
    p += step;
    n -= step;
  }
  return static_cast<std::uint32_t>(c);
}

namespace {

// A chunk may claim any size: the reader allocates no more than this for one.
constexpr std::uint64_t kMaxChunkBytes = 256ull << 20;

const char* name_of(std::uint8_t op) noexcept {
  switch (static_cast<Opcode>(op)) {
    case Opcode::kHeader: return "Header";
    case Opcode::kFooter: return "Footer";
    case Opcode::kSchema: return "Schema";
    case Opcode::kChannel: return "Channel";
    case Opcode::kMessage: return "Message";
    case Opcode::kChunk: return "Chunk";
    case Opcode::kMessageIndex: return "Message Index";
    case Opcode::kChunkIndex: return "Chunk Index";
    case Opcode::kAttachment: return "Attachment";
    case Opcode::kAttachmentIndex: return "Attachment Index";
    case Opcode::kStatistics: return "Statistics";
    case Opcode::kMetadata: return "Metadata";
    case Opcode::kMetadataIndex: return "Metadata Index";
    case Opcode::kSummaryOffset: return "Summary Offset";
    case Opcode::kDataEnd: return "Data End";
  }
  return "unknown";
}

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

std::uint64_t le64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

Schema parse_schema(Fields& f) {
  Schema s;
  s.id = f.u16();
  s.name = f.str("name");
  s.encoding = f.str("encoding");
  const std::uint32_t n = f.u32();
  const auto d = f.take(n, "data");
  s.data.assign(d.begin(), d.end());
  return s;
}

Channel parse_channel(Fields& f) {
  Channel c;
  c.id = f.u16();
  c.schema_id = f.u16();
  c.topic = f.str("topic");
  c.message_encoding = f.str("message_encoding");
  c.metadata = f.map("metadata");
  return c;
}

// What the scan saw of one chunk, for the checks of its message indexes and
// of its Chunk Index.
struct SeenChunk {
  std::uint64_t offset{0}, length{0}, start_ns{0}, end_ns{0}, compressed{0}, uncompressed{0};
  std::string compression;
  std::map<std::uint64_t, std::pair<std::uint16_t, std::uint64_t>> messages;  // offset -> channel, time
  std::map<std::uint16_t, std::uint64_t> index_offsets;                      // channel -> Message Index offset
  std::uint64_t index_length{0};
};

class Scan {
 public:
  Scan(std::span<const std::uint8_t> file, const Reader::Handlers& h, std::vector<std::vector<std::uint8_t>>& chunks)
      : file_(file), h_(h), chunks_(chunks) {}

  ReadSummary run() {
    if (file_.size() < sizeof kMagic || !std::equal(std::begin(kMagic), std::end(kMagic), file_.begin()))
      throw FormatError(0, "not an MCAP file: it does not start with the magic bytes 89 4D 43 41 50 30 0D 0A");
    // A file that ends with the magic was finished: a record that runs past
    // its end is damage, not a recorder stopped short.
    finished_ = file_.size() >= 2 * sizeof kMagic &&
                std::equal(std::begin(kMagic), std::end(kMagic), file_.end() - sizeof kMagic);
    std::uint64_t pos = sizeof kMagic;
    for (;;) {
      const std::uint64_t left = file_.size() - pos;
      if (left == 0) return truncated(pos, "the file ends after its last complete record, with no Footer");
      if (left < 9) return truncated(pos, "the file ends inside a record's opcode and length");
      const std::uint8_t op = file_[pos];
      const std::uint64_t len = le64(&file_[pos + 1]);
      if (len > left - 9)
        return truncated(pos, std::string("a ") + name_of(op) + " record of " + std::to_string(len) +
                                  " bytes runs past the end of the file (" + std::to_string(left - 9) + " left)");
      Fields f(file_.subspan(pos + 9, len), pos + 9, name_of(op));
      record(op, f, pos, 9 + len);
      pos += 9 + len;
      out_.end_offset = pos;
      if (op == static_cast<std::uint8_t>(Opcode::kFooter)) break;
    }
    const std::uint64_t tail = file_.size() - pos;
    const bool magic_prefix =
        tail <= sizeof kMagic && std::equal(file_.begin() + static_cast<std::ptrdiff_t>(pos), file_.end(), kMagic);
    if (!magic_prefix) throw FormatError(pos, "the Footer must be followed by the magic bytes and the end of the file");
    check_summary();
    if (tail < sizeof kMagic) {
      out_.truncated_at = pos;
      out_.note = "incomplete recording: the trailing magic bytes are cut off at offset " + std::to_string(pos) +
                  "; everything before them read";
      return out_;
    }
    out_.complete = true;
    return out_;
  }

 private:
  ReadSummary truncated(std::uint64_t pos, const std::string& why) {
    if (finished_) throw FormatError(pos, why + ", in a file that ends with the magic bytes: damaged");
    if (!have_header_) throw FormatError(pos, "no complete Header: " + why);
    index_pending_ = false;  // the last chunk's indexes may be what was cut off
    out_.truncated_at = pos;
    out_.note = "incomplete recording: " + why + " at offset " + std::to_string(pos) + "; read " +
                std::to_string(out_.chunks) + " complete chunks and " + std::to_string(out_.messages) + " messages";
    return out_;
  }

  void record(std::uint8_t op, Fields& f, std::uint64_t pos, std::uint64_t length) {
    if (!have_header_) {
      if (op != static_cast<std::uint8_t>(Opcode::kHeader)) f.fail("the first record must be the Header");
      out_.profile = f.str("profile");
      out_.library = f.str("library");
      have_header_ = true;
      return;
    }
    if (op != static_cast<std::uint8_t>(Opcode::kMessageIndex) && index_pending_) close_index();
    if (in_summary_) return summary_record(op, f, pos, length);
    switch (static_cast<Opcode>(op)) {
      case Opcode::kHeader: f.fail("a second Header");
      case Opcode::kSchema: return schema(parse_schema(f), f.offset());
      case Opcode::kChannel: return channel(parse_channel(f), f.offset());
      case Opcode::kMessage: return message(f, nullptr, 0);
      case Opcode::kChunk: return chunk(f, pos, length);
      case Opcode::kMessageIndex: return message_index(f, pos, length);
      case Opcode::kAttachment: return attachment(f);
      case Opcode::kMetadata: return metadata(f, pos, length);
      case Opcode::kDataEnd: {
        const std::uint32_t stored = f.u32();
        if (stored != 0) {
          const std::uint32_t computed = crc32(file_.first(pos));
          if (computed != stored)
            throw FormatError(pos, "Data End: the data section's CRC is " + hex(computed) + ", the record says " +
                                       hex(stored));
        }
        in_summary_ = true;
        data_end_ = pos + length;
        return;
      }
      case Opcode::kFooter: return footer(f, pos);
      case Opcode::kChunkIndex:
      case Opcode::kAttachmentIndex:
      case Opcode::kStatistics:
      case Opcode::kMetadataIndex:
      case Opcode::kSummaryOffset: f.fail("a summary record in the data section, before Data End");
    }
    if (op == 0) f.fail("opcode 0x00 is not valid");
    // Opcodes this reader does not know (0x10..0x7F reserved, 0x80..0xFF
    // extensions) are skipped, as the specification asks.
  }

  void schema(Schema s, std::uint64_t at) {
    if (s.id == 0) return;  // invalid: ignored, as the specification says
    if (auto it = schemas_.find(s.id); it != schemas_.end()) {
      if (!(it->second == s)) throw FormatError(at, "Schema " + std::to_string(s.id) + " differs from its first record");
      return;
    }
    if (h_.schema) h_.schema(s);
    schemas_.emplace(s.id, std::move(s));
  }

  void channel(Channel c, std::uint64_t at) {
    if (c.schema_id != 0 && !schemas_.contains(c.schema_id))
      throw FormatError(at, "Channel " + std::to_string(c.id) + " (" + c.topic + ") names schema " +
                                std::to_string(c.schema_id) + ", which no earlier record defines");
    if (auto it = channels_.find(c.id); it != channels_.end()) {
      if (!(it->second == c))
        throw FormatError(at, "Channel " + std::to_string(c.id) + " differs from its first record");
      return;
    }
    if (h_.channel) h_.channel(c);
    channels_.emplace(c.id, std::move(c));
  }

  // A message in the data section (chunk null) or in a chunk.
  void message(Fields& f, SeenChunk* chunk, std::uint64_t at_in_chunk) {
    MessageView m;
    m.channel_id = f.u16();
    m.sequence = f.u32();
    m.log_time_ns = f.u64();
    m.publish_time_ns = f.u64();
    m.data = f.rest();
    if (!channels_.contains(m.channel_id))
      f.fail("channel " + std::to_string(m.channel_id) + " is not defined by an earlier record");
    if (chunk != nullptr) {
      if (m.log_time_ns < chunk->start_ns || m.log_time_ns > chunk->end_ns)
        f.fail("log time " + std::to_string(m.log_time_ns) + " outside the chunk's [" +
               std::to_string(chunk->start_ns) + ", " + std::to_string(chunk->end_ns) + "]");
      chunk->messages[at_in_chunk] = {m.channel_id, m.log_time_ns};
    }
    ++out_.messages;
    ++channel_counts_[m.channel_id];
    if (out_.messages == 1) start_ns_ = end_ns_ = m.log_time_ns;
    start_ns_ = std::min(start_ns_, m.log_time_ns);
    end_ns_ = std::max(end_ns_, m.log_time_ns);
    if (h_.message) h_.message(m);
  }

  void chunk(Fields& f, std::uint64_t pos, std::uint64_t length) {
    SeenChunk c;
    c.offset = pos;
    c.length = length;
    c.start_ns = f.u64();
    c.end_ns = f.u64();
    c.uncompressed = f.u64();
    const std::uint32_t stored_crc = f.u32();
    c.compression = f.str("compression");
    const std::uint64_t n = f.u64();
    const auto body = f.take(n, "records");
    c.compressed = n;
    if (c.start_ns > c.end_ns) throw FormatError(pos, "Chunk: message_start_time after message_end_time");
    std::span<const std::uint8_t> records;
    if (c.compression.empty()) {
      if (n != c.uncompressed)
        throw FormatError(pos, "Chunk: uncompressed, but records hold " + std::to_string(n) + " bytes and " +
                                   "uncompressed_size says " + std::to_string(c.uncompressed));
      records = body;
    } else if (c.compression == "zstd") {
      if (c.uncompressed > kMaxChunkBytes)
        throw FormatError(pos, "Chunk: uncompressed_size " + std::to_string(c.uncompressed) +
                                   " exceeds this reader's limit of " + std::to_string(kMaxChunkBytes));
      std::vector<std::uint8_t> out(static_cast<std::size_t>(c.uncompressed));
      const std::size_t got = ZSTD_decompress(out.data(), out.size(), body.data(), body.size());
      if (ZSTD_isError(got))
        throw FormatError(pos, std::string("Chunk: zstd cannot decompress the records: ") + ZSTD_getErrorName(got));
      if (got != c.uncompressed)
        throw FormatError(pos, "Chunk: records decompress to " + std::to_string(got) + " bytes, uncompressed_size says " +
                                   std::to_string(c.uncompressed));
      chunks_.push_back(std::move(out));
      records = chunks_.back();
    } else {
      throw FormatError(pos, "Chunk: compression \"" + c.compression + "\" is not supported (zstd or none)");
    }
    if (stored_crc != 0) {
      const std::uint32_t computed = crc32(records);
      if (computed != stored_crc)
        throw FormatError(pos, "Chunk: the CRC of its records is " + hex(computed) + ", the record says " +
                                   hex(stored_crc));
    }
    std::uint64_t at = 0;
    try {
      while (at < records.size()) {
        if (records.size() - at < 9) throw FormatError(at, "a record's opcode and length cut off");
        const std::uint8_t op = records[at];
        const std::uint64_t len = le64(&records[at + 1]);
        if (len > records.size() - at - 9) throw FormatError(at, std::string(name_of(op)) + " runs past the chunk's end");
        Fields inner(records.subspan(at + 9, len), at + 9, name_of(op));
        switch (static_cast<Opcode>(op)) {
          case Opcode::kSchema: schema(parse_schema(inner), inner.offset()); break;
          case Opcode::kChannel: channel(parse_channel(inner), inner.offset()); break;
          case Opcode::kMessage: message(inner, &c, at); break;
          default: throw FormatError(at, std::string("a ") + name_of(op) + " record inside a chunk");
        }
        at += 9 + len;
      }
    } catch (const FormatError& e) {
      throw FormatError(pos, "Chunk: its uncompressed records, " + std::string(e.what()));
    }
    ++out_.chunks;
    seen_.push_back(std::move(c));
    index_pending_ = true;
    index_start_ = pos + length;
  }

  void message_index(Fields& f, std::uint64_t pos, std::uint64_t length) {
    if (!index_pending_ || seen_.empty()) f.fail("a Message Index that does not follow a chunk");
    SeenChunk& c = seen_.back();
    const std::uint16_t channel = f.u16();
    const std::uint32_t n = f.u32();
    if (n % 16 != 0) f.fail("records of " + std::to_string(n) + " bytes: not a whole number of (time, offset) pairs");
    Fields entries(f.take(n, "records"), f.offset() - n, "Message Index");
    std::uint64_t count = 0;
    while (!entries.done()) {
      const std::uint64_t time = entries.u64();
      const std::uint64_t offset = entries.u64();
      const auto it = c.messages.find(offset);
      if (it == c.messages.end() || it->second.first != channel || it->second.second != time)
        entries.fail("entry (" + std::to_string(time) + ", " + std::to_string(offset) +
                     ") is no message of channel " + std::to_string(channel) + " in the chunk before");
      ++count;
    }
    std::uint64_t expected = 0;
    for (const auto& [off, m] : c.messages) expected += m.first == channel ? 1 : 0;
    if (count != expected)
      f.fail("channel " + std::to_string(channel) + " has " + std::to_string(expected) + " messages in the chunk, " +
             "its index lists " + std::to_string(count));
    if (c.index_offsets.contains(channel)) f.fail("a second Message Index for channel " + std::to_string(channel));
    c.index_offsets[channel] = pos;
    c.index_length = pos + length - index_start_;
  }

  void close_index() {
    index_pending_ = false;
    SeenChunk& c = seen_.back();
    if (c.index_offsets.empty()) return;  // no message indexes: allowed
    std::map<std::uint16_t, int> channels;
    for (const auto& [off, m] : c.messages) channels[m.first] = 1;
    for (const auto& [ch, one] : channels)
      if (!c.index_offsets.contains(ch))
        throw FormatError(c.offset, "Chunk: no Message Index follows it for channel " + std::to_string(ch));
  }

  void attachment(Fields& f) {
    const std::uint64_t start = f.offset();
    f.u64();
    f.u64();
    f.str("name");
    f.str("media_type");
    f.take(f.u64(), "data");
    const std::uint64_t end = f.offset();
    const std::uint32_t stored = f.u32();
    if (stored != 0) {
      const std::uint32_t computed = crc32(file_.subspan(start, end - start));
      if (computed != stored) f.fail("the attachment's CRC is " + hex(computed) + ", the record says " + hex(stored));
    }
    ++attachments_;
  }

  void metadata(Fields& f, std::uint64_t pos, std::uint64_t length) {
    Metadata m;
    m.name = f.str("name");
    m.entries = f.map("metadata");
    metadata_at_[pos] = {length, m.name};
    if (h_.metadata) h_.metadata(m);
  }

  void summary_record(std::uint8_t op, Fields& f, std::uint64_t pos, std::uint64_t length) {
    if (summary_start_ == 0 && op != static_cast<std::uint8_t>(Opcode::kFooter)) summary_start_ = pos;
    const bool offset_record = op == static_cast<std::uint8_t>(Opcode::kSummaryOffset);
    if (offset_record && summary_offset_start_ == 0) summary_offset_start_ = pos;
    if (!offset_record && op != static_cast<std::uint8_t>(Opcode::kFooter) && summary_offset_start_ != 0)
      f.fail("a summary record after the Summary Offset section began");
    // Summary records are grouped by opcode: a group may not come back.
    if (op != last_summary_op_ && op != static_cast<std::uint8_t>(Opcode::kFooter)) {
      if (!groups_seen_.insert(op).second) f.fail("summary records are not grouped by opcode");
      last_summary_op_ = op;
      group_at_[op] = {pos, 0};
    }
    if (group_at_.contains(op)) group_at_[op].second = pos + length - group_at_[op].first;
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: {
        const Schema s = parse_schema(f);
        if (s.id != 0 && (!schemas_.contains(s.id) || !(schemas_[s.id] == s)))
          f.fail("Schema " + std::to_string(s.id) + " in the summary is not the one in the data section");
        return;
      }
      case Opcode::kChannel: {
        const Channel c = parse_channel(f);
        if (!channels_.contains(c.id) || !(channels_[c.id] == c))
          f.fail("Channel " + std::to_string(c.id) + " in the summary is not the one in the data section");
        summary_channels_.insert(c.id);
        return;
      }
      case Opcode::kChunkIndex: return chunk_index(f);
      case Opcode::kAttachmentIndex: return;
      case Opcode::kStatistics: return statistics(f);
      case Opcode::kMetadataIndex: {
        const std::uint64_t offset = f.u64(), len = f.u64();
        const std::string name = f.str("name");
        const auto it = metadata_at_.find(offset);
        if (it == metadata_at_.end() || it->second.first != len || it->second.second != name)
          f.fail("no Metadata record \"" + name + "\" of " + std::to_string(len) + " bytes at offset " +
                 std::to_string(offset));
        ++metadata_indexed_;
        return;
      }
      case Opcode::kSummaryOffset: {
        const std::uint8_t group = f.u8();
        const std::uint64_t start = f.u64(), len = f.u64();
        summary_offsets_.push_back({group, start, len, pos});
        return;
      }
      case Opcode::kFooter: return footer(f, pos);
      default: f.fail(std::string("a ") + name_of(op) + " record in the summary section");
    }
  }

  void chunk_index(Fields& f) {
    SeenChunk ci;
    ci.start_ns = f.u64();
    ci.end_ns = f.u64();
    ci.offset = f.u64();
    ci.length = f.u64();
    Fields m(f.take(f.u32(), "message_index_offsets"), f.offset(), "Chunk Index");
    while (!m.done()) {
      const std::uint16_t ch = m.u16();
      ci.index_offsets[ch] = m.u64();
    }
    ci.index_length = f.u64();
    ci.compression = f.str("compression");
    ci.compressed = f.u64();
    ci.uncompressed = f.u64();
    const auto it = std::find_if(seen_.begin(), seen_.end(), [&](const SeenChunk& c) { return c.offset == ci.offset; });
    if (it == seen_.end()) f.fail("it points at offset " + std::to_string(ci.offset) + ", where no chunk is");
    const SeenChunk& c = *it;
    if (c.length != ci.length || c.start_ns != ci.start_ns || c.end_ns != ci.end_ns || c.compressed != ci.compressed ||
        c.uncompressed != ci.uncompressed || c.compression != ci.compression)
      f.fail("it does not describe the chunk at offset " + std::to_string(ci.offset));
    if (!ci.index_offsets.empty() && (ci.index_offsets != c.index_offsets || ci.index_length != c.index_length))
      f.fail("its message index offsets are not those after the chunk at offset " + std::to_string(ci.offset));
    ++chunk_indexes_;
  }

  void statistics(Fields& f) {
    if (have_statistics_) f.fail("a second Statistics record");
    have_statistics_ = true;
    const std::uint64_t messages = f.u64();
    const std::uint16_t schemas = f.u16();
    const std::uint32_t channels = f.u32();
    const std::uint32_t attachments = f.u32();
    const std::uint32_t metadata = f.u32();
    const std::uint32_t chunks = f.u32();
    const std::uint64_t start = f.u64(), end = f.u64();
    const auto say = [&](const char* what, std::uint64_t stated, std::uint64_t found) {
      if (stated != found)
        f.fail(std::string(what) + ": " + std::to_string(stated) + " stated, " + std::to_string(found) + " in the file");
    };
    say("message_count", messages, out_.messages);
    say("schema_count", schemas, schemas_.size());
    say("channel_count", channels, channels_.size());
    say("attachment_count", attachments, attachments_);
    say("metadata_count", metadata, metadata_at_.size());
    say("chunk_count", chunks, out_.chunks);
    if (out_.messages > 0) {
      say("message_start_time", start, start_ns_);
      say("message_end_time", end, end_ns_);
    }
    Fields m(f.take(f.u32(), "channel_message_counts"), f.offset(), "Statistics");
    std::map<std::uint16_t, std::uint64_t> counts;
    while (!m.done()) {
      const std::uint16_t ch = m.u16();
      counts[ch] = m.u64();
    }
    if (!counts.empty()) {
      if (counts != channel_counts_) f.fail("channel_message_counts differ from the messages in the file");
      for (const auto& [ch, n] : counts)
        if (!summary_channels_.contains(ch)) f.fail("channel " + std::to_string(ch) + " counted before its summary Channel");
    }
  }

  void footer(Fields& f, std::uint64_t pos) {
    const std::uint64_t summary_start = f.u64();
    const std::uint64_t summary_offset_start = f.u64();
    const std::uint32_t stored = f.u32();
    footer_ = {pos, summary_start, summary_offset_start, stored};
    have_footer_ = true;
  }

  void check_summary() {
    const auto [pos, summary_start, summary_offset_start, stored] = footer_;
    if (summary_start != summary_start_)
      throw FormatError(pos, "Footer: summary_start " + std::to_string(summary_start) + ", the summary begins at " +
                                 std::to_string(summary_start_));
    if (summary_offset_start != summary_offset_start_)
      throw FormatError(pos, "Footer: summary_offset_start " + std::to_string(summary_offset_start) +
                                 ", the Summary Offset section begins at " + std::to_string(summary_offset_start_));
    if (stored != 0 && summary_start != 0) {
      const std::uint32_t computed = crc32(file_.subspan(summary_start, pos + 1 + 8 + 16 - summary_start));
      if (computed != stored)
        throw FormatError(pos, "Footer: the summary's CRC is " + hex(computed) + ", the Footer says " + hex(stored));
    }
    for (const auto& [group, start, len, at] : summary_offsets_) {
      const auto it = group_at_.find(group);
      if (it == group_at_.end() || it->second.first != start || it->second.second != len)
        throw FormatError(at, std::string("Summary Offset: the ") + name_of(group) + " group is not at " +
                                  std::to_string(start) + " for " + std::to_string(len) + " bytes");
    }
    if (chunk_indexes_ > 0 && chunk_indexes_ != out_.chunks)
      throw FormatError(pos, "the summary indexes " + std::to_string(chunk_indexes_) + " of " +
                                 std::to_string(out_.chunks) + " chunks");
    if (metadata_indexed_ > 0 && metadata_indexed_ != metadata_at_.size())
      throw FormatError(pos, "the summary indexes " + std::to_string(metadata_indexed_) + " of " +
                                 std::to_string(metadata_at_.size()) + " metadata records");
  }

  std::span<const std::uint8_t> file_;
  const Reader::Handlers& h_;
  std::vector<std::vector<std::uint8_t>>& chunks_;
  ReadSummary out_;
  bool finished_{false}, have_header_{false}, in_summary_{false}, index_pending_{false}, have_statistics_{false},
      have_footer_{false};
  std::uint64_t data_end_{0}, index_start_{0}, summary_start_{0}, summary_offset_start_{0};
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t start_ns_{0}, end_ns_{0}, attachments_{0}, chunk_indexes_{0}, metadata_indexed_{0};
  std::vector<SeenChunk> seen_;
  std::map<std::uint64_t, std::pair<std::uint64_t, std::string>> metadata_at_;  // offset -> length, name
  std::set<std::uint8_t> groups_seen_;
  std::uint8_t last_summary_op_{0};
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> group_at_;  // opcode -> start, length
  std::set<std::uint16_t> summary_channels_;
  struct SummaryOffset {
    std::uint8_t group;
    std::uint64_t start, length, at;
  };
  std::vector<SummaryOffset> summary_offsets_;
  struct FooterFields {
    std::uint64_t pos, summary_start, summary_offset_start;
    std::uint32_t crc;
  } footer_{};
};

std::vector<std::uint8_t> read_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "open " + path);
  std::vector<std::uint8_t> bytes;
  struct stat st{};
  if (::fstat(fd, &st) == 0 && st.st_size > 0) bytes.reserve(static_cast<std::size_t>(st.st_size));
  std::uint8_t buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw std::system_error(e, std::generic_category(), "read " + path);
    }
    if (n == 0) break;
    bytes.insert(bytes.end(), buf, buf + n);
  }
  ::close(fd);
  return bytes;
}

}  // namespace

Reader::Reader(const std::string& path) : bytes_(read_file(path)) {}
Reader::Reader(std::vector<std::uint8_t> bytes) : bytes_(std::move(bytes)) {}

ReadSummary Reader::read(const Handlers& handlers) {
  chunks_.clear();
  return Scan(bytes_, handlers, chunks_).run();
}

Reader::Contents Reader::read_all() {
  Contents c;
  Handlers h;
  h.schema = [&](const Schema& s) { c.schemas[s.id] = s; };
  h.channel = [&](const Channel& ch) { c.channels[ch.id] = ch; };
  h.message = [&](const MessageView& m) { c.messages.push_back(m); };
  h.metadata = [&](const Metadata& m) { c.metadata.push_back(m); };
  c.summary = read(h);
  return c;
}

ReadSummary recover(const std::string& in, const std::string& out, const Writer::Options& options) {
  Reader r(in);
  Writer w(out, options);
  std::map<std::uint16_t, std::uint16_t> schema_ids, channel_ids;
  Reader::Handlers h;
  h.schema = [&](const Schema& s) { schema_ids[s.id] = w.add_schema(s.name, s.encoding, s.data); };
  h.channel = [&](const Channel& c) {
    channel_ids[c.id] = w.add_channel(c.schema_id == 0 ? 0 : schema_ids.at(c.schema_id), c.topic, c.message_encoding,
                                      c.metadata);
  };
  h.message = [&](const MessageView& m) {
    w.write(channel_ids.at(m.channel_id), m.sequence, m.log_time_ns, m.publish_time_ns, m.data);
  };
  h.metadata = [&](const Metadata& m) { w.add_metadata(m.name, m.entries); };
  const ReadSummary s = r.read(h);
  w.close();
  return s;
}

}  // namespace als::record
