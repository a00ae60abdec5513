#pragma once
// Writes ClosedLoop samples as CSV, one row per sample, every number in the
// shortest form that reads back to the same double (std::to_chars), so a
// reader reproduces the run to the last bit.

#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "als/loop/closed_loop.hpp"

namespace als::io {

//! The columns, in order; units are in the names (turbulence is in rad).
std::string_view csv_header() noexcept;

class CsvWriter {
 public:
  //! path "-" writes to standard output; throws std::runtime_error naming the
  //! file when it cannot be opened. extra_columns follow the standard ones
  //! (als-sim adds its timing columns).
  explicit CsvWriter(const std::string& path, std::vector<std::string> extra_columns = {});
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  //! extra: one value per extra column.
  void write(const ClosedLoop::Sample& s, std::span<const double> extra = {});
  //! Flushes and closes; throws std::runtime_error when data could not be written.
  void close();

 private:
  std::string path_;
  std::size_t extra_count_;
  std::FILE* file_{nullptr};
  bool owned_{false};
};

}  // namespace als::io
