// The MCAP writer and reader against the specification's rules, damage of
// every kind, a full disk; the wire types' CDR both ways.
#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "als/record/csv.hpp"
#include "als/record/mcap.hpp"
#include "als/record/sequence_gaps.hpp"
#include "als/record/wire_cdr.hpp"
#include "als_dds/topic_names.hpp"
#include "als_dds/wire_fields.hpp"

namespace fs = std::filesystem;
using namespace als::record;

namespace {

std::uint64_t le(const std::vector<std::uint8_t>& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b[at + static_cast<std::size_t>(i)]) << (8 * i);
  return v;
}

class RecordFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("als_record_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }

  // Three channels, n messages each, small chunks: several chunks, indexes, metadata.
  std::string make(const char* name, int n, bool compress = true) {
    Writer::Options o;
    o.library = "als test";
    o.chunk_bytes = 512;
    o.compress = compress;
    Writer w(path(name), o);
    const auto s = w.add_schema("als::wire::RadarSample", "omgidl", {'i', 'd', 'l'});
    const std::uint16_t a = w.add_channel(s, "als_radar_sample", "cdr", {{"qos", "reliable"}});
    const std::uint16_t b = w.add_channel(s, "als_pitch_command", "cdr");
    const std::uint16_t c = w.add_channel(0, "no_schema", "");
    w.add_metadata("als_recording", {{"host", "test"}, {"dds_domain", "7"}});
    for (int i = 0; i < n; ++i) {
      const auto t = static_cast<std::uint64_t>(1000 + 10 * i);
      const std::vector<std::uint8_t> d(static_cast<std::size_t>(8 + i % 5), static_cast<std::uint8_t>(i));
      w.write(a, static_cast<std::uint32_t>(i), t, t - 1, d);
      w.write(b, static_cast<std::uint32_t>(i), t + 1, t, d);
      if (i % 3 == 0) w.write(c, static_cast<std::uint32_t>(i), t + 2, t + 2, d);
    }
    w.close();
    return path(name);
  }

  std::vector<std::uint8_t> bytes(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
  }

  fs::path dir_;
};

TEST_F(RecordFile, RoundTripsEveryRecord) {
  const auto p = make("a.mcap", 100);
  Reader r(p);
  const auto c = r.read_all();
  EXPECT_TRUE(c.summary.complete) << c.summary.note;
  EXPECT_FALSE(c.summary.truncated_at.has_value());
  EXPECT_EQ(c.summary.library, "als test");
  ASSERT_EQ(c.schemas.size(), 1u);
  EXPECT_EQ(c.schemas.at(1).name, "als::wire::RadarSample");
  EXPECT_EQ(c.schemas.at(1).encoding, "omgidl");
  ASSERT_EQ(c.channels.size(), 3u);
  EXPECT_EQ(c.channels.at(1).metadata.at("qos"), "reliable");
  EXPECT_EQ(c.channels.at(3).schema_id, 0);
  EXPECT_EQ(c.messages.size(), 100u + 100u + 34u);
  EXPECT_GT(c.summary.chunks, 5u);
  ASSERT_EQ(c.metadata.size(), 1u);
  EXPECT_EQ(c.metadata[0].entries.at("dds_domain"), "7");
  // In file order, each message's content as written.
  EXPECT_EQ(c.messages[0].channel_id, 1);
  EXPECT_EQ(c.messages[0].log_time_ns, 1000u);
  EXPECT_EQ(c.messages[0].publish_time_ns, 999u);
  EXPECT_EQ(c.messages[0].data.size(), 8u);
  EXPECT_EQ(c.messages.back().data[0], 99);
}

TEST_F(RecordFile, UncompressedChunksToo) {
  const auto p = make("u.mcap", 50, false);
  const auto c = Reader(p).read_all();
  EXPECT_TRUE(c.summary.complete);
  EXPECT_EQ(c.messages.size(), 50u + 50u + 17u);
}

TEST_F(RecordFile, LayoutIsTheSpecifications) {
  const auto b = bytes(make("l.mcap", 40));
  ASSERT_GT(b.size(), 16u);
  // Magic at both ends.
  EXPECT_EQ(std::memcmp(b.data(), kMagic, 8), 0);
  EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, kMagic, 8), 0);
  // The Header is the first record, the Footer (20 bytes) the last.
  EXPECT_EQ(b[8], static_cast<std::uint8_t>(Opcode::kHeader));
  const std::size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], static_cast<std::uint8_t>(Opcode::kFooter));
  EXPECT_EQ(le(b, footer + 1, 8), 20u);
  const std::uint64_t summary_start = le(b, footer + 9, 8);
  const std::uint64_t summary_offset_start = le(b, footer + 17, 8);
  const auto summary_crc = static_cast<std::uint32_t>(le(b, footer + 25, 4));
  // The Footer's CRC: from the summary through summary_offset_start.
  EXPECT_EQ(crc32(std::span(b).subspan(summary_start, footer + 25 - summary_start)), summary_crc);
  // Data End immediately before the summary, with the CRC of all before it.
  const std::size_t data_end = summary_start - 13;
  ASSERT_EQ(b[data_end], static_cast<std::uint8_t>(Opcode::kDataEnd));
  EXPECT_EQ(le(b, data_end + 1, 8), 4u);
  EXPECT_EQ(crc32(std::span(b).first(data_end)), static_cast<std::uint32_t>(le(b, data_end + 9, 4)));
  // Every Summary Offset names a group that starts with its opcode and ends
  // where the next begins.
  std::size_t at = summary_offset_start;
  int groups = 0;
  std::uint64_t expect_start = summary_start;
  while (at < footer) {
    ASSERT_EQ(b[at], static_cast<std::uint8_t>(Opcode::kSummaryOffset));
    const std::uint8_t op = b[at + 9];
    const std::uint64_t start = le(b, at + 10, 8), length = le(b, at + 18, 8);
    EXPECT_EQ(start, expect_start);
    EXPECT_EQ(b[start], op);
    expect_start = start + length;
    at += 9 + le(b, at + 1, 8);
    ++groups;
  }
  EXPECT_EQ(expect_start, summary_offset_start);
  EXPECT_EQ(groups, 5);  // Schema, Channel, Statistics, Chunk Index, Metadata Index
  // Every chunk: the CRC of its decompressed records is checked by the reader;
  // here, the first chunk after the data-section records starts with opcode 6
  // and its Message Indexes follow it directly.
  std::size_t pos = 8;
  bool saw_chunk = false;
  while (pos < data_end) {
    const std::uint8_t op = b[pos];
    const std::uint64_t len = le(b, pos + 1, 8);
    if (op == static_cast<std::uint8_t>(Opcode::kChunk)) {
      saw_chunk = true;
      EXPECT_EQ(b[pos + 9 + len], static_cast<std::uint8_t>(Opcode::kMessageIndex));
    }
    EXPECT_NE(op, static_cast<std::uint8_t>(Opcode::kMessage)) << "every message is in a chunk";
    pos += 9 + len;
  }
  EXPECT_EQ(pos, data_end);
  EXPECT_TRUE(saw_chunk);
}

TEST_F(RecordFile, EveryTruncationReadsItsCompleteChunks) {
  const auto full = bytes(make("t.mcap", 30));
  Reader whole(full);  // the messages' data live in their reader
  const auto all = whole.read_all();
  std::uint64_t last_messages = 0;
  for (std::size_t cut = 0; cut < full.size(); ++cut) {
    std::vector<std::uint8_t> part(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut));
    Reader r(part);
    try {
      const auto c = r.read_all();
      ASSERT_TRUE(c.summary.truncated_at.has_value()) << "cut " << cut;
      EXPECT_FALSE(c.summary.complete);
      EXPECT_LE(*c.summary.truncated_at, cut);
      EXPECT_GE(c.messages.size(), last_messages) << "cut " << cut;
      last_messages = c.messages.size();
      // What was read is what was written, message for message.
      for (std::size_t i = 0; i < c.messages.size(); ++i) {
        EXPECT_EQ(c.messages[i].log_time_ns, all.messages[i].log_time_ns);
        EXPECT_TRUE(std::equal(c.messages[i].data.begin(), c.messages[i].data.end(), all.messages[i].data.begin()));
      }
    } catch (const FormatError& e) {
      // Only a file without a whole Header is refused outright.
      EXPECT_LT(cut, 8u + 9u + 4u + 4u + 8u) << "cut " << cut << ": " << e.what();
    }
  }
  EXPECT_EQ(last_messages, all.messages.size());
}

TEST_F(RecordFile, EveryBitFlipIsFoundAndNamed) {
  const auto full = bytes(make("f.mcap", 12));
  for (std::size_t at = 0; at < full.size(); ++at) {
    auto damaged = full;
    damaged[at] ^= 0x10;
    Reader r(damaged);
    try {
      const auto c = r.read_all();
      ADD_FAILURE() << "a flip at byte " << at << " read as a good file (complete " << c.summary.complete << ")";
    } catch (const FormatError& e) {
      EXPECT_LE(e.offset(), full.size());
      EXPECT_NE(std::string(e.what()).find("offset "), std::string::npos);
    }
  }
}

TEST_F(RecordFile, AWrongChunkCrcNamesTheChunk) {
  auto b = bytes(make("c.mcap", 20, false));
  // The first chunk: its uncompressed_crc follows 3 uint64 after the record header.
  std::size_t pos = 8;
  while (b[pos] != static_cast<std::uint8_t>(Opcode::kChunk)) pos += 9 + le(b, pos + 1, 8);
  b[pos + 9 + 24] ^= 0xFF;
  // Without the trailing magic the file reads as a truncated one up to the
  // bad chunk: the CRC is still an error there.
  b.resize(b.size() - 8);
  try {
    Reader(b).read_all();
    FAIL() << "a chunk with a wrong CRC was read";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.offset(), pos);
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
}

TEST_F(RecordFile, NotAnMcapFile) {
  std::vector<std::uint8_t> junk{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'};
  EXPECT_THROW(Reader(junk).read_all(), FormatError);
  EXPECT_THROW(Reader(std::vector<std::uint8_t>{}).read_all(), FormatError);
}

TEST_F(RecordFile, RecoverMakesACompleteFileOfATruncatedOne) {
  auto b = bytes(make("r.mcap", 60));
  const auto all = Reader(b).read_all();
  b.resize(b.size() * 2 / 3);
  {
    std::ofstream f(path("cut.mcap"), std::ios::binary);
    f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  Writer::Options o;
  const auto s = recover(path("cut.mcap"), path("fixed.mcap"), o);
  ASSERT_TRUE(s.truncated_at.has_value());
  const auto c = Reader(path("fixed.mcap")).read_all();
  EXPECT_TRUE(c.summary.complete);
  EXPECT_EQ(c.messages.size(), s.messages);
  EXPECT_GT(c.messages.size(), all.messages.size() / 3);
  EXPECT_EQ(c.channels.size(), 3u);
  EXPECT_EQ(c.metadata.size(), 1u);
}

TEST_F(RecordFile, TheWriterRefusesToOverwrite) {
  make("x.mcap", 1);
  EXPECT_THROW(Writer(path("x.mcap"), Writer::Options{}), std::system_error);
}

// A full disk: a 64 KiB tmpfs in a mount namespace of a child process.
TEST_F(RecordFile, AFullDiskEndsTheFileCleanly) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root for a private tmpfs";
  const std::string mnt = path("small");
  fs::create_directories(mnt);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (::unshare(CLONE_NEWNS) != 0 || ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        ::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0)
      ::_exit(10);
    const std::string p = mnt + "/full.mcap";
    int code = 11;
    std::uint64_t written = 0;
    try {
      Writer::Options o;
      o.compress = false;
      o.chunk_bytes = 4096;
      Writer w(p, o);
      const auto ch = w.add_channel(0, "t", "");
      std::vector<std::uint8_t> d(100, 7);
      try {
        for (std::uint32_t i = 0; i < 100000; ++i) {
          w.write(ch, i, i, i, d);
          ++written;
        }
      } catch (const WriteError& e) {
        code = std::string(e.what()).find("No space left") != std::string::npos ? 0 : 12;
      }
      try {
        w.close();
      } catch (const WriteError&) {  // the summary may not fit either
      }
    } catch (...) {
      ::_exit(13);
    }
    if (code != 0) ::_exit(code);
    // Whatever reached the disk reads: complete, or truncated at a record.
    try {
      Reader r(p);
      const auto s = r.read_all().summary;
      if (s.messages == 0 || s.messages > written) ::_exit(14);
      if (!s.complete && !s.truncated_at) ::_exit(15);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "the file does not read: %s\n", e.what());
      ::_exit(16);
    }
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10: no tmpfs, 12: not ENOSPC, 14-16: the file does not read";
}

// Every member of each wire type, distinct values: filled through the field
// list, written as CDR, exported to CSV by the recorder's writer and read
// back by the importer, member by member.
template <class S>
S filled(int salt) {
  S s{};
  int k = salt;
  als::wire::for_each_field(s, [&](const char*, const char*, auto& v) {
    using T = std::remove_reference_t<decltype(v)>;
    ++k;
    if constexpr (std::is_enum_v<T>) v = static_cast<T>(static_cast<std::uint32_t>(k) % (als::wire::max_enumerator<T>() + 1));
    else if constexpr (std::is_same_v<T, bool>) v = k % 2 == 1;
    else if constexpr (std::is_floating_point_v<T>) v = k * 0.1 - 1.0 / 3.0;
    else if constexpr (std::is_array_v<T>) {
      for (auto& e : v) e = static_cast<std::remove_reference_t<decltype(e)>>(++k);
    } else v = static_cast<T>(k * 1000003);
  });
  return s;
}

template <class S>
void expect_same_members(const S& a, const S& b, const char* type) {
  std::vector<std::string> names;
  als::wire::for_each_field(a, [&](const char* name, const char*, const auto&) { names.emplace_back(name); });
  // Member by member, as bytes (a double bit for bit).
  std::vector<std::vector<unsigned char>> bytes_a, bytes_b;
  als::wire::for_each_field(a, [&](const char*, const char*, const auto& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    bytes_a.emplace_back(p, p + sizeof v);
  });
  als::wire::for_each_field(b, [&](const char*, const char*, const auto& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    bytes_b.emplace_back(p, p + sizeof v);
  });
  ASSERT_EQ(bytes_a.size(), bytes_b.size());
  for (std::size_t k = 0; k < bytes_a.size(); ++k) EXPECT_EQ(bytes_a[k], bytes_b[k]) << type << "." << names[k];
}

TEST(WireCdr, EveryTypeRoundTrips) {
  als_wire_RadarSample r{7, 123456789012ull, -5, 61.25, 1234.5};
  als_wire_RadarSample r2{};
  decode(encode(r), r2);
  EXPECT_EQ(r2.aircraft_id, 7u);
  EXPECT_EQ(r2.seq, 123456789012ull);
  EXPECT_EQ(r2.measured_at_ns, -5);
  EXPECT_EQ(r2.altitude_m, 61.25);
  EXPECT_EQ(r2.range_m, 1234.5);

  als_wire_PitchCommand c{};
  c.aircraft_id = 3;
  c.seq = 9;
  c.answers_seq = 8;
  c.answers_measured_at_ns = 77;
  c.pitch_cmd_rad = -0.0125;
  c.state = als_wire_TRACK_COASTING;
  c.error_acc_m_s2 = 1e-300;
  als_wire_PitchCommand c2{};
  decode(encode(c), c2);
  EXPECT_EQ(c2.pitch_cmd_rad, c.pitch_cmd_rad);
  EXPECT_EQ(c2.state, c.state);
  EXPECT_EQ(c2.error_acc_m_s2, c.error_acc_m_s2);
  EXPECT_EQ(c2.answers_measured_at_ns, 77);
  c.approach_phase = als_wire_PHASE_WAVE_OFF;
  c.waveoff_reason = als_wire_WAVEOFF_SINK_RATE;
  c.time_to_go_s = 7.25;
  decode(encode(c), c2);
  EXPECT_EQ(c2.approach_phase, als_wire_PHASE_WAVE_OFF);
  EXPECT_EQ(c2.waveoff_reason, als_wire_WAVEOFF_SINK_RATE);
  EXPECT_EQ(c2.time_to_go_s, 7.25);

  // The lateral axis's, bit for bit through the member list.
  const auto lateral = filled<als_wire_LateralSample>(8);
  als_wire_LateralSample lateral2{};
  decode(encode(lateral), lateral2);
  expect_same_members(lateral, lateral2, "LateralSample");
  const auto bank = filled<als_wire_BankCommand>(9);
  als_wire_BankCommand bank2{};
  decode(encode(bank), bank2);
  expect_same_members(bank, bank2, "BankCommand");

  als_wire_AircraftReport a{};
  a.aircraft_id = 11;
  a.seq = 99;
  a.coupled = true;
  a.uncouple_reason = als_wire_UNCOUPLE_TILT;
  a.on_ground = true;
  a.tilts = 2;
  a.touchdown_sink_rate_m_s = 0.61;
  als_wire_AircraftReport a2{};
  decode(encode(a), a2);
  EXPECT_EQ(a2.aircraft_id, 11u);
  EXPECT_EQ(a2.seq, 99u);
  EXPECT_TRUE(a2.coupled && a2.on_ground && !a2.flying_commands);
  EXPECT_EQ(a2.uncouple_reason, als_wire_UNCOUPLE_TILT);
  EXPECT_EQ(a2.tilts, 2u);
  EXPECT_EQ(a2.touchdown_sink_rate_m_s, 0.61);

  als_wire_ApproachPlan p{};
  p.aircraft_id = 2;
  p.revision = 4;
  p.epoch_seq = -1;
  p.kind = als_wire_PLAN_RAMP;
  p.ramp_rate_m_s = -3.0;
  p.ramp_clamped = true;
  p.lockstep = true;
  p.deck_phase_rad = 1.5;
  als_wire_ApproachPlan p2{};
  decode(encode(p), p2);
  EXPECT_EQ(p2.kind, als_wire_PLAN_RAMP);
  EXPECT_TRUE(p2.ramp_clamped && p2.lockstep);
  EXPECT_EQ(p2.epoch_seq, -1);
  EXPECT_EQ(p2.deck_phase_rad, 1.5);

  DecodedStatus s;
  s.status.tracker_id = 5;
  s.status.ticks = 1000;
  s.status.sample_age_max_ns = 42;
  s.aircraft.resize(3);
  s.aircraft[2].aircraft_id = 9;
  s.aircraft[2].samples_by_fate[14] = 6;
  s.aircraft[2].plan_revision = 11;
  DecodedStatus s2;
  decode(encode(s), s2);
  EXPECT_EQ(s2.status.ticks, 1000u);
  EXPECT_EQ(s2.status.sample_age_max_ns, 42u);
  ASSERT_EQ(s2.aircraft.size(), 3u);
  EXPECT_EQ(s2.aircraft[2].samples_by_fate[14], 6u);
  EXPECT_EQ(s2.aircraft[2].plan_revision, 11u);
}

TEST(WireFields, EveryMemberRoundTripsThroughTheCsvExport) {
  const auto dir = std::filesystem::temp_directory_path() / ("als_csv_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto radar = filled<als_wire_RadarSample>(1);
  const auto command = filled<als_wire_PitchCommand>(2);
  const auto plan = filled<als_wire_ApproachPlan>(3);
  const auto truth = filled<als_wire_AircraftTruth>(4);
  const auto report = filled<als_wire_AircraftReport>(5);
  const auto lateral = filled<als_wire_LateralSample>(6);
  const auto bank = filled<als_wire_BankCommand>(7);
  {
    CsvWriter w(dir);
    EXPECT_TRUE(w.write(als::dds::kRadarTopic, {10, 11, 1}, encode(radar)));
    EXPECT_TRUE(w.write(als::dds::kCommandTopic, {20, 21, 2}, encode(command)));
    EXPECT_TRUE(w.write(als::dds::kPlanTopic, {30, 31, 3}, encode(plan)));
    EXPECT_TRUE(w.write(als::dds::kTruthTopic, {40, 41, 4}, encode(truth)));
    EXPECT_TRUE(w.write(als::dds::kReportTopic, {50, 51, 5}, encode(report)));
    EXPECT_TRUE(w.write(als::dds::kLateralTopic, {70, 71, 7}, encode(lateral)));
    EXPECT_TRUE(w.write(als::dds::kBankTopic, {80, 81, 8}, encode(bank)));
    EXPECT_FALSE(w.write("no_such_topic", {60, 61, 6}, encode(radar)));
    EXPECT_EQ(w.rows(), 7u);
  }
  const auto back = [&](const char* file, auto want, std::uint64_t log_time_ns) {
    CsvReader r(dir, file);
    ASSERT_TRUE(r.next()) << file;
    EXPECT_EQ(r.message().log_time_ns, log_time_ns) << file;
    expect_same_members(want, r.template get<decltype(want)>(), file);
    EXPECT_FALSE(r.next()) << file;
  };
  back("radar.csv", radar, 10);
  back("commands.csv", command, 20);
  back("plans.csv", plan, 30);
  back("truth.csv", truth, 40);
  back("reports.csv", report, 50);
  back("lateral.csv", lateral, 70);
  back("bank.csv", bank, 80);
  std::filesystem::remove_all(dir);
}

TEST(WireFields, AnUnknownEnumeratorInTheCsvNamesTheColumnAndTheNames) {
  const auto dir = std::filesystem::temp_directory_path() / ("als_csv_bad_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  { CsvWriter w(dir); w.write(als::dds::kCommandTopic, {1, 2, 3}, encode(filled<als_wire_PitchCommand>(0))); }
  std::string text;
  {
    std::ifstream in(dir / "commands.csv");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (const auto n : als::wire::kTrackStateNames)
    if (const auto at = text.find("," + std::string(n) + ","); at != std::string::npos) text.replace(at + 1, n.size(), "flying");
  std::ofstream(dir / "commands.csv") << text;
  CsvReader r(dir, "commands.csv");
  ASSERT_TRUE(r.next());
  try {
    (void)r.get<als_wire_PitchCommand>();
    ADD_FAILURE() << "an unknown state read as a state";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("commands.csv:2: state = 'flying': expected one of acquiring, tracking, "
                                         "coasting, lost"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(WireCdr, ReadsXcdr2AndBigEndian) {
  // RadarSample in PLAIN_CDR2 little-endian: 64-bit members aligned to 4.
  std::vector<std::uint8_t> x2{0x00, 0x07, 0x00, 0x00};
  const auto put = [&](const void* v, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(v);
    x2.insert(x2.end(), p, p + n);
  };
  const std::uint32_t id = 4;
  const std::uint64_t seq = 99;
  const std::int64_t at = 1234;
  const double alt = 55.5, range = 900.0;
  put(&id, 4), put(&seq, 8), put(&at, 8), put(&alt, 8), put(&range, 8);
  als_wire_RadarSample r{};
  decode(x2, r);
  EXPECT_EQ(r.aircraft_id, 4u);
  EXPECT_EQ(r.seq, 99u);
  EXPECT_EQ(r.altitude_m, 55.5);
  EXPECT_EQ(r.range_m, 900.0);
  // The same sample in XCDR1 big-endian: padding after the id, bytes reversed.
  auto be = encode(r);
  be[1] = 0x00;
  for (std::size_t k = 4; k + 8 <= be.size(); k += 8)
    if (k == 4) std::reverse(be.begin() + 4, be.begin() + 8);
    else std::reverse(be.begin() + static_cast<std::ptrdiff_t>(k), be.begin() + static_cast<std::ptrdiff_t>(k + 8));
  als_wire_RadarSample r2{};
  decode(be, r2);
  EXPECT_EQ(r2.seq, 99u);
  EXPECT_EQ(r2.range_m, 900.0);
}

TEST(WireCdr, NumberedOfReadsTheKeyAndTheSeqAfterIt) {
  als_wire_RadarSample r{7, 123456789012ull, -5, 61.25, 1234.5};
  EXPECT_EQ(numbered_of(encode(r)).key, 7u);
  EXPECT_EQ(numbered_of(encode(r)).seq, 123456789012ull);
  als_wire_PitchCommand c{};
  c.aircraft_id = 3;
  c.seq = 9;
  c.answers_seq = 8;
  EXPECT_EQ(numbered_of(encode(c)).key, 3u);
  EXPECT_EQ(numbered_of(encode(c)).seq, 9u);
  als_wire_AircraftTruth t{};
  t.seq = 41;
  EXPECT_EQ(numbered_of(encode(t)).seq, 41u);
  als_wire_AircraftReport a{};
  a.seq = 5;
  EXPECT_EQ(numbered_of(encode(a)).seq, 5u);
  EXPECT_THROW(numbered_of(std::vector<std::uint8_t>{0x00, 0x01, 0x00, 0x00, 7, 0, 0, 0}), CdrError);
}

TEST(SequenceGaps, CountsJumpsPerWriterAndKeyAndLateOnesFillThem) {
  SequenceGaps g;
  for (const std::uint64_t s : {10u, 11u, 12u}) g.on_sample(1, 7, s);
  EXPECT_EQ(g.missing(), 0u) << "a writer's first sample starts its count";
  g.on_sample(1, 7, 15);
  EXPECT_EQ(g.missing(), 2u) << "13 and 14";
  g.on_sample(1, 7, 15);
  EXPECT_EQ(g.missing(), 2u) << "a duplicate is no gap";
  g.on_sample(1, 7, 13);
  EXPECT_EQ(g.missing(), 1u) << "a late one fills a gap";
  g.on_sample(1, 8, 100);
  g.on_sample(2, 7, 0);
  EXPECT_EQ(g.missing(), 1u) << "another key, another writer: their own counts";
  g.on_sample(2, 7, 3);
  g.on_sample(1, 8, 101);
  EXPECT_EQ(g.missing(), 3u);
  SequenceGaps h;
  h.on_sample(1, 1, 5);
  h.on_sample(1, 1, 4);
  EXPECT_EQ(h.missing(), 0u) << "never below zero";
}

TEST(WireCdr, ShortOrForeignPayloadsAreErrors) {
  als_wire_PitchCommand c{};
  auto b = encode(c);
  for (std::size_t n = 0; n < b.size(); ++n) {
    std::vector<std::uint8_t> part(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_THROW(decode(part, c), CdrError) << n;
  }
  b[1] = 0x03;  // PL_CDR_LE: not a @final struct's encoding
  EXPECT_THROW(decode(b, c), CdrError);
  auto bad = encode(als_wire_PitchCommand{});
  bad[4 + 40] = 9;  // state (body byte 40, after the padded id and five 8-byte members): no such enumerator
  EXPECT_THROW(decode(bad, c), CdrError);
}

TEST(WireCdr, TheSchemaIsAlsIdl) {
  const auto idl = wire_idl();
  EXPECT_NE(idl.find("module als"), std::string_view::npos);
  for (const auto& t : recorded_topics()) {
    const std::string_view name(t.type_name);
    EXPECT_NE(idl.find("struct " + std::string(name.substr(name.rfind(':') + 1))), std::string_view::npos) << name;
  }
  EXPECT_EQ(recorded_topics().size(), 9u);
}

}  // namespace
