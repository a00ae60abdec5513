#pragma once
// MCAP (https://mcap.dev/spec, major version 0): a writer and a reader of the
// records this project uses, exact to the specification.
//
//   <Magic><Header><Data section>[<Summary section>][<Summary Offset section>]<Footer><Magic>
//   record = <opcode u8><content length u64><content>, integers little-endian,
//   String = u32 length + UTF-8, Map/Array = u32 byte length + entries.
//
// The writer puts Schema, Channel and Metadata records in the data section
// as they are added, and every Message in a Chunk (zstd, with the CRC32 of
// its uncompressed records), followed by one Message Index per channel of
// the chunk. Each chunk reaches the file in one write(2) when it closes, so
// a process killed at any instant leaves every closed chunk readable. close()
// writes Data End (the CRC32 of everything before it), the summary (Schema,
// Channel, Statistics, Chunk Index, Metadata Index groups), one Summary
// Offset per group, and the Footer (the CRC32 of the summary sections).
//
// The reader scans the data section record by record, checks every CRC the
// file carries, and, when the file is complete, the summary against what
// the scan found. A file that ends early (a killed recorder) reads up to its
// last complete record, and the reader says where it stopped; anything else
// malformed is a FormatError naming the byte offset.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace als::record {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

using StringMap = std::map<std::string, std::string>;

struct Schema {
  std::uint16_t id{0};
  std::string name;      //!< e.g. "als::wire::RadarSample"
  std::string encoding;  //!< e.g. "omgidl"
  std::vector<std::uint8_t> data;
  bool operator==(const Schema&) const = default;
};

struct Channel {
  std::uint16_t id{0};
  std::uint16_t schema_id{0};
  std::string topic;
  std::string message_encoding;  //!< e.g. "cdr"
  StringMap metadata;
  bool operator==(const Channel&) const = default;
};

//! A message as the reader hands it out: data points into the reader's
//! buffer and stays valid while the reader lives.
struct MessageView {
  std::uint16_t channel_id{0};
  std::uint32_t sequence{0};
  std::uint64_t log_time_ns{0};      //!< when it was recorded
  std::uint64_t publish_time_ns{0};  //!< when it was published
  std::span<const std::uint8_t> data;
};

struct Metadata {
  std::string name;
  StringMap entries;
  bool operator==(const Metadata&) const = default;
};

//! A file that breaks the specification (or a CRC that does not match):
//! offset is the byte offset of the record or field at fault.
class FormatError : public std::runtime_error {
 public:
  FormatError(std::uint64_t offset, const std::string& what);
  std::uint64_t offset() const noexcept { return offset_; }

 private:
  std::uint64_t offset_;
};

//! A write the file system refused (disk full, I/O error): the file holds
//! every chunk closed before it and reads as a truncated recording.
class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& path, std::uint64_t offset, int errno_value, std::uint64_t kept_bytes);
  int error_number() const noexcept { return errno_; }
  std::uint64_t kept_bytes() const noexcept { return kept_; }

 private:
  int errno_;
  std::uint64_t kept_;
};

//! The CRC32 of the specification (zlib's crc32: ISO-HDLC, reflected 0xEDB88320).
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0) noexcept;

class Writer {
 public:
  struct Options {
    std::string profile;                    //!< the Header's profile ("" : none of the well-known ones)
    std::string library;                    //!< the Header's library, e.g. "als 0.1.0"
    std::size_t chunk_bytes{1u << 20};      //!< a chunk closes when its records reach this size [B], > 0
    std::uint64_t chunk_span_ns{1'000'000'000};  //!< ... or when its messages span this long [ns]; 0: size only
    bool compress{true};                    //!< zstd chunks; false: uncompressed ("")
    int zstd_level{3};                      //!< 1 (fast) .. 19
    void validate() const;
  };

  //! Creates path (it must not exist) and writes the magic and the Header.
  //! Throws std::system_error when the file cannot be created.
  Writer(const std::string& path, const Options& options);
  ~Writer();  //!< closes the file if close() was not called (errors are swallowed)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  std::uint16_t add_schema(std::string name, std::string encoding, std::vector<std::uint8_t> data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string topic, std::string message_encoding,
                            StringMap metadata = {});
  void add_metadata(std::string name, StringMap entries);

  //! Appends a message to the open chunk; the chunk is written when full.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  //! Writes the open chunk now (a no-op when it is empty).
  void flush_chunk();
  //! fsync(2): what was written reaches the disk.
  void sync();
  //! Ends the file: the open chunk, Data End, the summary and the Footer.
  void close();

  bool closed() const noexcept { return closed_; }
  //! Bytes in the file, plus those waiting in the open chunk.
  std::uint64_t size_bytes() const noexcept { return offset_ + open_.records.size(); }
  std::uint64_t messages() const noexcept { return message_count_ + open_.messages; }
  std::uint64_t chunks() const noexcept { return chunk_indexes_.size(); }
  const std::string& path() const noexcept { return path_; }

 private:
  struct OpenChunk {
    std::vector<std::uint8_t> records;
    std::uint64_t start_ns{0}, end_ns{0};
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;  // channel -> (time, offset)
    std::uint64_t messages{0};
    std::map<std::uint16_t, std::uint64_t> channel_counts;
    bool empty() const noexcept { return index.empty(); }
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, index_length, compressed, uncompressed;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };

  void append(std::span<const std::uint8_t> bytes);  // to the file, tracking offset and CRC
  void fail(int errno_value);                         // truncates to the last whole record, throws

  std::string path_;
  Options options_;
  int fd_{-1};
  bool closed_{false};
  bool failed_{false};
  std::uint64_t offset_{0};
  std::uint32_t data_crc_{0};
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  std::uint64_t message_count_{0}, start_ns_{0}, end_ns_{0};
  OpenChunk open_;
  std::vector<std::uint8_t> scratch_;
};

//! What a read found, beside the records themselves.
struct ReadSummary {
  std::string profile, library;  //!< from the Header
  std::uint64_t messages{0};
  std::uint64_t chunks{0};
  bool complete{false};          //!< Data End, summary and Footer present and consistent
  std::optional<std::uint64_t> truncated_at;  //!< the file ended early: the offset of the incomplete record
  std::uint64_t end_offset{0};   //!< end of the last complete record read
  std::string note;              //!< why the file is incomplete, for a warning
};

class Reader {
 public:
  //! Reads path into memory; a file that cannot be read throws std::system_error.
  explicit Reader(const std::string& path);
  //! Over bytes already in memory (the fuzzer, tests).
  explicit Reader(std::vector<std::uint8_t> bytes);

  struct Handlers {
    std::function<void(const Schema&)> schema;
    std::function<void(const Channel&)> channel;
    std::function<void(const MessageView&)> message;
    std::function<void(const Metadata&)> metadata;
  };
  //! Scans the file start to end, calling the handlers in file order.
  //! Throws FormatError on anything malformed; a file that merely ends
  //! early returns with truncated_at set.
  ReadSummary read(const Handlers& handlers);

  //! Everything at once, for small files and tests.
  struct Contents {
    std::map<std::uint16_t, Schema> schemas;
    std::map<std::uint16_t, Channel> channels;
    std::vector<MessageView> messages;
    std::vector<Metadata> metadata;
    ReadSummary summary;
  };
  Contents read_all();

  std::span<const std::uint8_t> bytes() const noexcept { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
  std::vector<std::vector<std::uint8_t>> chunks_;  // decompressed chunk records, kept for MessageView::data
};

//! Copies every complete record of a damaged or truncated recording into a
//! new, complete file at out. Returns what was read from in.
ReadSummary recover(const std::string& in, const std::string& out, const Writer::Options& options);

}  // namespace als::record
