#pragma once
// A recording as CSV (als-record export --csv), and back (als-study
// recording and als-replay read the folder as they read the recording).
// One file per topic: radar, commands, plans, truth, reports, status and
// disposes .csv. Each row is one recorded message: its log_time_ns,
// publish_time_ns and sequence, then the wire type's members by their
// als.idl names (als_dds/wire_fields.hpp, the list the CDR codec walks too);
// numbers at full precision (a row reads back as the same double), an
// enumerator by its name, a boolean 0 or 1. A status row holds the
// tracker's figures and the page's aircraft count.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "als.h"

namespace als::record {

//! The columns every row starts with: the recorded message's.
struct CsvMessage {
  std::uint64_t log_time_ns{0};
  std::uint64_t publish_time_ns{0};
  std::uint32_t sequence{0};
};

//! Writes a recording's messages into a folder of CSV files.
class CsvWriter {
 public:
  explicit CsvWriter(const std::filesystem::path& dir);  //!< creates the folder and every file, with its header
  ~CsvWriter();
  //! One recorded message (CDR, or a dispose record's JSON); false: its
  //! topic is none of the CSV files'. Throws CdrError when it does not decode.
  bool write(std::string_view topic, const CsvMessage& m, std::span<const std::uint8_t> data);
  std::uint64_t rows() const noexcept { return rows_; }

 private:
  struct File;
  std::map<std::string, std::unique_ptr<File>, std::less<>> files_;
  std::uint64_t rows_{0};
};

//! Reads one CSV file of such a folder, row by row; errors name the file,
//! the line and the column.
class CsvReader {
 public:
  CsvReader(const std::filesystem::path& dir, const char* name);
  bool next();  //!< the next row; false at the end
  const std::string& cell(std::string_view column) const;
  CsvMessage message() const;
  //! The row's wire struct: every member from its column.
  template <class S>
  S get() const;

 private:
  template <class T>
  void parse(std::string_view column, T& out) const;
  std::string path_;
  std::ifstream in_;
  std::map<std::string, std::size_t> columns_;
  std::vector<std::string> cells_;
  std::size_t line_{0};
};

}  // namespace als::record
