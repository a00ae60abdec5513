#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

#include <zstd.h>

#include "als/record/mcap.hpp"
#include "mcap_bytes.hpp"

namespace als::record {

WriteError::WriteError(const std::string& path, std::uint64_t offset, int errno_value, std::uint64_t kept_bytes)
    : std::runtime_error(path + ": write at offset " + std::to_string(offset) + " failed: " +
                         std::strerror(errno_value) + "; the file keeps its first " + std::to_string(kept_bytes) +
                         " bytes, every chunk closed before, and reads as a truncated recording"),
      errno_(errno_value),
      kept_(kept_bytes) {}

void Writer::Options::validate() const {
  if (chunk_bytes == 0) throw std::invalid_argument("chunk_bytes: expected > 0");
  if (zstd_level < 1 || zstd_level > 19) throw std::invalid_argument("zstd_level: expected 1..19");
}

Writer::Writer(const std::string& path, const Options& options) : path_(path), options_(options) {
  options_.validate();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "create " + path);
  Bytes b(scratch_);
  scratch_.clear();
  b.magic();
  const auto at = b.begin(Opcode::kHeader);
  b.str(options_.profile);
  b.str(options_.library);
  b.end(at);
  try {
    append(scratch_);
  } catch (...) {
    ::close(std::exchange(fd_, -1));
    throw;
  }
}

Writer::~Writer() {
  if (fd_ < 0) return;
  try {
    if (!closed_) close();
  } catch (...) {  // a destructor must not throw; close() explicitly to see the error
  }
  if (fd_ >= 0) ::close(fd_);
}

void Writer::append(std::span<const std::uint8_t> bytes) {
  if (failed_) throw WriteError(path_, offset_, ENOSPC, offset_);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(n < 0 ? errno : ENOSPC);
    done += static_cast<std::size_t>(n);
  }
  offset_ += bytes.size();
  data_crc_ = crc32(bytes, data_crc_);
}

void Writer::fail(int errno_value) {
  // Part of a record may have reached the file: cut it back to the end of
  // the last whole one, so the file is a clean, truncated recording.
  failed_ = true;
  if (::ftruncate(fd_, static_cast<off_t>(offset_)) == 0) ::lseek(fd_, static_cast<off_t>(offset_), SEEK_SET);
  throw WriteError(path_, offset_, errno_value, offset_);
}

std::uint16_t Writer::add_schema(std::string name, std::string encoding, std::vector<std::uint8_t> data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), std::move(name), std::move(encoding), std::move(data)};
  scratch_.clear();
  Bytes b(scratch_);
  put_schema(b, s);
  append(scratch_);
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string topic, std::string message_encoding,
                                  StringMap metadata) {
  if (schema_id != 0 && schema_id > schemas_.size())
    throw std::invalid_argument("add_channel " + topic + ": schema " + std::to_string(schema_id) + " not added");
  Channel c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, std::move(topic), std::move(message_encoding),
            std::move(metadata)};
  scratch_.clear();
  Bytes b(scratch_);
  put_channel(b, c);
  append(scratch_);
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

void Writer::add_metadata(std::string name, StringMap entries) {
  scratch_.clear();
  Bytes b(scratch_);
  const auto at = b.begin(Opcode::kMetadata);
  b.str(name);
  b.map(entries);
  b.end(at);
  const std::uint64_t offset = offset_;
  append(scratch_);
  metadata_indexes_.push_back({offset, scratch_.size(), std::move(name)});
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::invalid_argument("write: channel " + std::to_string(channel_id) + " not added");
  if (open_.empty()) {
    open_.start_ns = log_time_ns;
    open_.end_ns = log_time_ns;
  }
  open_.start_ns = std::min(open_.start_ns, log_time_ns);
  open_.end_ns = std::max(open_.end_ns, log_time_ns);
  open_.index[channel_id].emplace_back(log_time_ns, open_.records.size());
  Bytes b(open_.records);
  const auto at = b.begin(Opcode::kMessage);
  b.u16(channel_id);
  b.u32(sequence);
  b.u64(log_time_ns);
  b.u64(publish_time_ns);
  b.raw(data);
  b.end(at);

  ++open_.messages;
  ++open_.channel_counts[channel_id];

  if (open_.records.size() >= options_.chunk_bytes ||
      (options_.chunk_span_ns > 0 && open_.end_ns - open_.start_ns >= options_.chunk_span_ns))
    flush_chunk();
}

void Writer::flush_chunk() {
  if (open_.empty()) return;
  const std::span<const std::uint8_t> records(open_.records);
  std::vector<std::uint8_t> compressed;
  std::span<const std::uint8_t> body = records;
  if (options_.compress) {
    compressed.resize(ZSTD_compressBound(records.size()));
    const std::size_t n =
        ZSTD_compress(compressed.data(), compressed.size(), records.data(), records.size(), options_.zstd_level);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    compressed.resize(n);
    body = compressed;
  }
  // The chunk and its message indexes go to the file in one write.
  scratch_.clear();
  Bytes b(scratch_);
  const std::uint64_t chunk_offset = offset_;
  const auto at = b.begin(Opcode::kChunk);
  b.u64(open_.start_ns);
  b.u64(open_.end_ns);
  b.u64(records.size());
  b.u32(crc32(records));
  b.str(options_.compress ? "zstd" : "");
  b.u64(body.size());
  b.raw(body);
  b.end(at);
  const std::uint64_t chunk_length = scratch_.size();
  ChunkIndex ci{open_.start_ns, open_.end_ns, chunk_offset, chunk_length, 0, body.size(), records.size(), {}};
  for (const auto& [channel, entries] : open_.index) {
    ci.index_offsets[channel] = chunk_offset + scratch_.size();
    const auto mi = b.begin(Opcode::kMessageIndex);
    b.u16(channel);
    b.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      b.u64(time);
      b.u64(offset);
    }
    b.end(mi);
  }
  ci.index_length = scratch_.size() - chunk_length;
  append(scratch_);
  chunk_indexes_.push_back(std::move(ci));
  // Counted once the chunk is in the file: a chunk a full disk refused is
  // not in the statistics either.
  if (message_count_ == 0) start_ns_ = open_.start_ns, end_ns_ = open_.end_ns;
  message_count_ += open_.messages;
  for (const auto& [channel, n] : open_.channel_counts) channel_counts_[channel] += n;
  start_ns_ = std::min(start_ns_, open_.start_ns);
  end_ns_ = std::max(end_ns_, open_.end_ns);
  open_ = OpenChunk{};
}

void Writer::sync() {
  if (fd_ >= 0 && ::fsync(fd_) != 0) throw std::system_error(errno, std::generic_category(), "fsync " + path_);
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  const bool had_failed = failed_;
  failed_ = false;  // a failed chunk was cut off: the summary may still fit
  try {
    if (!had_failed) flush_chunk();
    open_ = OpenChunk{};
    scratch_.clear();
    Bytes b(scratch_);
    auto at = b.begin(Opcode::kDataEnd);
    b.u32(data_crc_);
    b.end(at);

    // The summary, grouped by opcode, each group's place in a Summary Offset.
    const std::uint64_t summary_start = offset_ + scratch_.size();
    struct Group {
      Opcode op;
      std::uint64_t start, length;
    };
    std::vector<Group> groups;
    const auto group = [&](Opcode op, auto&& body) {
      const std::uint64_t start = offset_ + scratch_.size();
      body();
      const std::uint64_t end = offset_ + scratch_.size();
      if (end > start) groups.push_back({op, start, end - start});
    };
    group(Opcode::kSchema, [&] {
      for (const auto& s : schemas_) put_schema(b, s);
    });
    group(Opcode::kChannel, [&] {
      for (const auto& c : channels_) put_channel(b, c);
    });
    group(Opcode::kStatistics, [&] {
      const auto s = b.begin(Opcode::kStatistics);
      b.u64(message_count_);
      b.u16(static_cast<std::uint16_t>(schemas_.size()));
      b.u32(static_cast<std::uint32_t>(channels_.size()));
      b.u32(0);  // attachments
      b.u32(static_cast<std::uint32_t>(metadata_indexes_.size()));
      b.u32(static_cast<std::uint32_t>(chunk_indexes_.size()));
      b.u64(start_ns_);
      b.u64(end_ns_);
      b.u32(static_cast<std::uint32_t>(channel_counts_.size() * 10));
      for (const auto& [channel, count] : channel_counts_) {
        b.u16(channel);
        b.u64(count);
      }
      b.end(s);
    });
    group(Opcode::kChunkIndex, [&] {
      for (const auto& ci : chunk_indexes_) {
        const auto s = b.begin(Opcode::kChunkIndex);
        b.u64(ci.start_ns);
        b.u64(ci.end_ns);
        b.u64(ci.offset);
        b.u64(ci.length);
        b.u32(static_cast<std::uint32_t>(ci.index_offsets.size() * 10));
        for (const auto& [channel, offset] : ci.index_offsets) {
          b.u16(channel);
          b.u64(offset);
        }
        b.u64(ci.index_length);
        b.str(options_.compress ? "zstd" : "");
        b.u64(ci.compressed);
        b.u64(ci.uncompressed);
        b.end(s);
      }
    });
    group(Opcode::kMetadataIndex, [&] {
      for (const auto& mi : metadata_indexes_) {
        const auto s = b.begin(Opcode::kMetadataIndex);
        b.u64(mi.offset);
        b.u64(mi.length);
        b.str(mi.name);
        b.end(s);
      }
    });
    const std::uint64_t summary_offset_start = offset_ + scratch_.size();
    for (const auto& g : groups) {
      const auto s = b.begin(Opcode::kSummaryOffset);
      b.u8(static_cast<std::uint8_t>(g.op));
      b.u64(g.start);
      b.u64(g.length);
      b.end(s);
    }
    // The Footer's CRC covers its own opcode, length and two offsets: its
    // length is written outright, not patched afterwards.
    b.u8(static_cast<std::uint8_t>(Opcode::kFooter));
    b.u64(kFooterContentBytes);
    b.u64(summary_start);
    b.u64(summary_offset_start);
    const std::size_t summary_in_scratch = static_cast<std::size_t>(summary_start - offset_);
    b.u32(crc32(std::span<const std::uint8_t>(scratch_).subspan(summary_in_scratch)));
    b.magic();
    append(scratch_);
  } catch (...) {
    ::close(std::exchange(fd_, -1));
    throw;
  }
  const int fd = std::exchange(fd_, -1);
  const int synced = ::fsync(fd);
  const int sync_errno = errno;
  ::close(fd);
  if (synced != 0) throw WriteError(path_, offset_, sync_errno, offset_);
}

}  // namespace als::record
