#include "als/io/csv_writer.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

namespace als::io {

std::string_view csv_header() noexcept {
  return "t_s,reference_m,altitude_m,measured_m,position_m,error_m,ze_m,error_rate_m_s,error_acc_m_s2,"
         "pitch_cmd_rad,turbulence,noise_m";
}

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> extra_columns)
    : path_(path), extra_count_(extra_columns.size()) {
  if (path == "-") {
    file_ = stdout;
  } else {
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw std::runtime_error("cannot open '" + path + "' for writing: " + std::strerror(errno));
    owned_ = true;
  }
  std::string header(csv_header());
  for (const auto& c : extra_columns) header += "," + c;
  header += "\n";
  std::fwrite(header.data(), 1, header.size(), file_);
}

CsvWriter::~CsvWriter() {
  if (owned_ && file_) std::fclose(file_);
}

void CsvWriter::write(const ClosedLoop::Sample& s, std::span<const double> extra) {
  const double values[] = {s.t_s,      s.reference_m,    s.altitude_m,     s.measured_m,
                           s.position_m, s.error_m,      s.ze_m,           s.error_rate_m_s,
                           s.error_acc_m_s2, s.pitch_cmd_rad, s.turbulence_rad, s.noise_m};
  char line[1024];
  char* p = line;
  char* const end = line + sizeof line;
  for (std::size_t i = 0; i < std::size(values); ++i) {
    if (i) *p++ = ',';
    p = std::to_chars(p, end - 2, values[i]).ptr;
  }
  for (std::size_t i = 0; i < extra_count_; ++i) {
    *p++ = ',';
    p = std::to_chars(p, end - 2, i < extra.size() ? extra[i] : 0.0).ptr;
  }
  *p++ = '\n';
  std::fwrite(line, 1, static_cast<std::size_t>(p - line), file_);
}

void CsvWriter::close() {
  if (!file_) return;
  const bool failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
  if (owned_) std::fclose(file_);
  file_ = nullptr;
  if (failed) throw std::runtime_error("error while writing '" + path_ + "'");
}

}  // namespace als::io
