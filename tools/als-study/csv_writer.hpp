#pragma once
// Writes ClosedLoop samples as CSV, one row per sample, every number in the
// shortest form that reads back to the same double (std::to_chars), so a
// reader reproduces the run to the last bit.

#include <cstdio>
#include <string>
#include <string_view>

#include "als/loop/closed_loop.hpp"

namespace als::study {

//! The columns, in order; units are in the names (turbulence is in rad).
std::string_view csv_header() noexcept;

class CsvWriter {
 public:
  //! path "-" writes to standard output; throws std::runtime_error naming the
  //! file when it cannot be opened.
  explicit CsvWriter(const std::string& path);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void write(const ClosedLoop::Sample& s);
  //! Flushes and closes; throws std::runtime_error when data could not be written.
  void close();

 private:
  std::string path_;
  std::FILE* file_{nullptr};
  bool owned_{false};
};

}  // namespace als::study
