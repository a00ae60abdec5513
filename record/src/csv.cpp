#include "als/record/csv.hpp"

#include <charconv>
#include <cstdlib>
#include <iomanip>
#include <stdexcept>
#include <type_traits>

#include "als/record/wire_cdr.hpp"
#include "als_dds/topic_names.hpp"
#include "als_dds/wire_fields.hpp"

namespace als::record {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMessageColumns = "log_time_ns,publish_time_ns,sequence";

template <class S>
std::string header_of(const char* extra = nullptr) {
  std::string h = kMessageColumns;
  const S s{};
  wire::for_each_field(s, [&](const char* name, const char*, const auto&) { (h += ',') += name; });
  if (extra) (h += ',') += extra;
  return h;
}

template <class T>
void cell(std::ostream& o, const T& v) {
  if constexpr (std::is_enum_v<T>) o << wire::name_of(v);
  else if constexpr (std::is_same_v<T, bool>) o << (v ? 1 : 0);
  else if constexpr (std::is_same_v<T, std::uint8_t>) o << static_cast<unsigned>(v);
  else if constexpr (std::is_array_v<T>) {
    bool first = true;
    for (const auto& e : v) {
      if (!first) o << ';';
      cell(o, e);
      first = false;
    }
  } else o << v;
}

template <class S>
void fields_row(std::ostream& o, const S& s) {
  wire::for_each_field(s, [&](const char*, const char*, const auto& v) {
    o << ',';
    cell(o, v);
  });
}

}  // namespace

struct CsvWriter::File {
  std::ofstream out;
  void begin(const CsvMessage& m) { out << m.log_time_ns << ',' << m.publish_time_ns << ',' << m.sequence; }
};

CsvWriter::CsvWriter(const fs::path& dir) {
  fs::create_directories(dir);
  const auto open = [&](std::string_view topic, const char* name, const std::string& header) {
    auto f = std::make_unique<File>();
    f->out.open(dir / name);
    if (!f->out) throw std::runtime_error("cannot write " + (dir / name).string());
    f->out << std::setprecision(17) << header << "\n";
    files_.emplace(std::string(topic), std::move(f));
  };
  open(dds::kRadarTopic, "radar.csv", header_of<als_wire_RadarSample>());
  open(dds::kCommandTopic, "commands.csv", header_of<als_wire_PitchCommand>());
  open(dds::kPlanTopic, "plans.csv", header_of<als_wire_ApproachPlan>());
  open(dds::kTruthTopic, "truth.csv", header_of<als_wire_AircraftTruth>());
  open(dds::kReportTopic, "reports.csv", header_of<als_wire_AircraftReport>());
  open(dds::kAirDataTopic, "air_data.csv", header_of<als_wire_AircraftAirData>());
  open(dds::kLateralTopic, "lateral.csv", header_of<als_wire_LateralSample>());
  open(dds::kBankTopic, "bank.csv", header_of<als_wire_BankCommand>());
  open(dds::kStatusTopic, "status.csv", header_of<als_wire_TrackerStatus>("aircraft"));
  open(kDisposeTopic, "disposes.csv", std::string(kMessageColumns) + ",topic,key,data_sequence");
}

CsvWriter::~CsvWriter() = default;

bool CsvWriter::write(std::string_view topic, const CsvMessage& m, std::span<const std::uint8_t> data) {
  const auto it = files_.find(topic);
  if (it == files_.end()) return false;
  File& f = *it->second;
  const auto plain = [&](auto s) {
    decode(data, s);
    f.begin(m);
    fields_row(f.out, s);
  };
  if (topic == dds::kRadarTopic) plain(als_wire_RadarSample{});
  else if (topic == dds::kCommandTopic) plain(als_wire_PitchCommand{});
  else if (topic == dds::kPlanTopic) plain(als_wire_ApproachPlan{});
  else if (topic == dds::kTruthTopic) plain(als_wire_AircraftTruth{});
  else if (topic == dds::kReportTopic) plain(als_wire_AircraftReport{});
  else if (topic == dds::kAirDataTopic) plain(als_wire_AircraftAirData{});
  else if (topic == dds::kLateralTopic) plain(als_wire_LateralSample{});
  else if (topic == dds::kBankTopic) plain(als_wire_BankCommand{});
  else if (topic == dds::kStatusTopic) {
    DecodedStatus d;
    decode(data, d);
    f.begin(m);
    fields_row(f.out, d.status);
    f.out << ',' << d.aircraft.size();
  } else {
    const Dispose d = parse_dispose(data);
    f.begin(m);
    f.out << ',' << d.topic << ',' << d.key << ',';
    if (d.sequence) f.out << *d.sequence;
  }
  f.out << '\n';
  ++rows_;
  return true;
}

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  for (const char c : line)
    if (c == ',') out.emplace_back();
    else if (c != '\r') out.back() += c;
  return out;
}

}  // namespace

CsvReader::CsvReader(const fs::path& dir, const char* name) : path_((dir / name).string()), in_(path_) {
  if (!in_) throw std::runtime_error(path_ + ": cannot be read");
  std::string header;
  std::getline(in_, header);
  std::size_t k = 0;
  for (const auto& c : split(header)) columns_[c] = k++;
}

bool CsvReader::next() {
  std::string line;
  do {
    if (!std::getline(in_, line)) return false;
    ++line_;
  } while (line.empty());
  cells_ = split(line);
  return true;
}

const std::string& CsvReader::cell(std::string_view column) const {
  const auto it = columns_.find(std::string(column));
  if (it == columns_.end()) throw std::runtime_error(path_ + ": no column " + std::string(column));
  if (it->second >= cells_.size())
    throw std::runtime_error(path_ + ":" + std::to_string(line_ + 1) + ": no value for " + std::string(column));
  return cells_[it->second];
}

template <class T>
void CsvReader::parse(std::string_view column, T& out) const {
  const std::string& v = cell(column);
  const auto bad = [&](const std::string& expected) {
    throw std::runtime_error(path_ + ":" + std::to_string(line_ + 1) + ": " + std::string(column) + " = '" + v +
                             "': expected " + expected);
  };
  if constexpr (std::is_enum_v<T>) {
    const auto e = wire::enumerator_named<T>(v);
    if (!e) {
      std::string names;
      for (const auto n : wire::enum_names(T{})) (names += names.empty() ? "" : ", ") += n;
      bad("one of " + names);
    }
    out = *e;
  } else if constexpr (std::is_same_v<T, bool>) {
    if (v != "0" && v != "1") bad("0 or 1");
    out = v == "1";
  } else if constexpr (std::is_floating_point_v<T>) {
    char* end = nullptr;
    out = static_cast<T>(std::strtod(v.c_str(), &end));
    if (end == v.c_str() || *end != '\0') bad("a number");
  } else if constexpr (std::is_array_v<T>) {
    static_assert(sizeof(T) == 0, "no CSV file holds an array member");
  } else {
    const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (ec != std::errc() || p != v.data() + v.size()) bad("an integer");
  }
}

CsvMessage CsvReader::message() const {
  CsvMessage m;
  parse("log_time_ns", m.log_time_ns);
  parse("publish_time_ns", m.publish_time_ns);
  parse("sequence", m.sequence);
  return m;
}

template <class S>
S CsvReader::get() const {
  S s{};
  wire::for_each_field(s, [&](const char* name, const char*, auto& v) { parse(name, v); });
  return s;
}

template als_wire_RadarSample CsvReader::get<als_wire_RadarSample>() const;
template als_wire_PitchCommand CsvReader::get<als_wire_PitchCommand>() const;
template als_wire_ApproachPlan CsvReader::get<als_wire_ApproachPlan>() const;
template als_wire_AircraftTruth CsvReader::get<als_wire_AircraftTruth>() const;
template als_wire_AircraftReport CsvReader::get<als_wire_AircraftReport>() const;
template als_wire_AircraftAirData CsvReader::get<als_wire_AircraftAirData>() const;
template als_wire_LateralSample CsvReader::get<als_wire_LateralSample>() const;
template als_wire_BankCommand CsvReader::get<als_wire_BankCommand>() const;

}  // namespace als::record
