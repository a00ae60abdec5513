// The recorder and the readers of recordings behind als-record (recorder.hpp).
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <dds/ddsi/ddsi_serdata.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "als/record/csv.hpp"
#include "als/record/mcap.hpp"
#include "als/record/sequence_gaps.hpp"
#include "als/record/wire_cdr.hpp"
#include "als/runtime/clock.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als/runtime/logging.hpp"
#include "als/runtime/wire_json.hpp"
#include "als/version.hpp"
#include "als_dds/topics.hpp"

#include "als/recorder/recorder.hpp"

namespace als::recorder {

namespace fs = std::filesystem;

namespace {

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string iso_utc(std::int64_t ns) {
  const std::time_t t = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[64];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>((ns / 1'000'000) % 1000));
  return out;
}

std::string hostname() {
  char h[256] = {};
  ::gethostname(h, sizeof h - 1);
  return h;
}

// One recorded topic: its DDS reader (serialized samples are taken, never
// decoded) and its counts.
struct Stream {
  const record::RecordedTopic& meta;  // its topic, type and whether its writers number it
  dds::Entity topic_entity;
  dds::Entity reader;
  dds::Entity ready;
  std::uint64_t received{0};  // valid samples taken
  std::uint64_t disposes{0};          // recorded on the dispose channel
  std::uint64_t instance_changes{0};  // unregisters without data (not recorded)
  std::uint32_t sequence{0};
  std::uint16_t channel{0};
  record::SequenceGaps gaps{};    // numbered samples DDS never delivered
};

// A payload too short to hold its key and seq is recorded all the same; it
// has no place in the numbering.
void count_gaps(record::SequenceGaps& gaps, dds_instance_handle_t writer, std::span<const std::uint8_t> cdr) {
  try {
    const record::Numbered n = record::numbered_of(cdr);
    gaps.on_sample(writer, n.key, n.seq);
  } catch (const record::CdrError&) {
  }
}

template <class T>
void open_stream(const dds::Participant& p, Stream& s, const dds::Qos& topic_qos, dds::Qos reader_qos) {
  s.topic_entity = dds::Entity(dds::create_topic(p, dds::TopicTraits<T>::descriptor(), s.meta.topic, topic_qos));
  s.reader = dds::Entity(dds::check(dds_create_reader(p.get(), s.topic_entity.get(), reader_qos.get(), nullptr),
                                    (std::string("create reader on ") + s.meta.topic).c_str()));
  s.ready = dds::Entity(dds::check(dds_create_readcondition(s.reader.get(), DDS_ANY_STATE), "create read condition"));
}

// The recording in files, rotated by size or duration.
class Files {
 public:
  Files(const RecordOptions& o, std::vector<Stream>& streams) : o_(o), streams_(streams) {}

  record::Writer& current() {
    if (!writer_) open();
    return *writer_;
  }
  void maybe_rotate(std::int64_t now_mono_ns) {
    if (!writer_) return;
    // Each file holds at least one chunk: a limit below the schemas' own
    // size still rotates once a second, not at every batch.
    const bool by_size = o_.max_size_mb > 0 && writer_->chunks() > 0 &&
                         static_cast<double>(writer_->size_bytes()) >= o_.max_size_mb * 1e6;
    const bool by_time = o_.max_duration_s > 0 && now_mono_ns - opened_ns_ >= to_ns(o_.max_duration_s);
    if (by_size || by_time) close();
  }
  void close() {
    if (!writer_) return;
    writer_->close();
    spdlog::info("closed {}: {} messages in {} chunks, {:.1f} kB", writer_->path(), writer_->messages(),
                 writer_->chunks(), static_cast<double>(writer_->size_bytes()) / 1e3);
    writer_.reset();
  }
  void abandon() { writer_.reset(); }
  std::uint16_t dispose_channel() const noexcept { return dispose_channel_; }
  const std::vector<std::string>& paths() const noexcept { return paths_; }

 private:
  // Rotated: STEM-<start, UTC>-NNN.mcap, so a restarted recorder never
  // meets its earlier files.
  std::string next_path() const {
    if (o_.max_size_mb <= 0 && o_.max_duration_s <= 0) return o_.output;
    const fs::path p(o_.output);
    char n[16];
    std::snprintf(n, sizeof n, "-%03zu", paths_.size());
    return (p.parent_path() / (p.stem().string() + "-" + started_ + n + p.extension().string())).string();
  }
  std::string started_ = [] {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char b[32];
    std::strftime(b, sizeof b, "%Y%m%dT%H%M%SZ", &tm);
    return std::string(b);
  }();
  void open() {
    record::Writer::Options wo;
    wo.library = std::string("als-record ") + kVersion;
    wo.chunk_bytes = o_.chunk_kb * 1024;
    wo.zstd_level = o_.zstd_level;
    const std::string path = next_path();
    writer_ = std::make_unique<record::Writer>(path, wo);
    const std::int64_t now = realtime_ns();
    writer_->add_metadata("als_recording", {{"host", hostname()},
                                            {"dds_domain", std::to_string(o_.domain)},
                                            {"start_time", iso_utc(now)},
                                            {"start_time_ns", std::to_string(now)},
                                            {"als_version", kVersion},
                                            {"file_index", std::to_string(paths_.size())},
                                            {"identity", o_.security.open ? "" : o_.security.identity}});
    const auto idl = record::wire_idl();
    const std::vector<std::uint8_t> schema(idl.begin(), idl.end());
    for (auto& s : streams_) {
      const auto id = writer_->add_schema(s.meta.type_name, "omgidl", schema);
      s.channel = writer_->add_channel(id, s.meta.topic, "cdr", {{"dds_topic", s.meta.topic}});
    }
    const auto js = record::dispose_json_schema();
    const auto dispose_schema =
        writer_->add_schema(record::kDisposeSchemaName, "jsonschema", std::vector<std::uint8_t>(js.begin(), js.end()));
    dispose_channel_ = writer_->add_channel(dispose_schema, record::kDisposeTopic, "json");
    paths_.push_back(path);
    opened_ns_ = runtime::monotonic_ns();
    spdlog::info("recording into {}", path);
  }

  const RecordOptions& o_;
  std::vector<Stream>& streams_;
  std::unique_ptr<record::Writer> writer_;
  std::vector<std::string> paths_;
  std::int64_t opened_ns_{0};
  std::uint16_t dispose_channel_{0};
};

}  // namespace

int run_record(const RecordOptions& o, const std::atomic<bool>& stop) {
  const auto security = runtime::SecuritySettings::of(o.security.identity, o.security.pki_dir, !o.security.open,
                                                      o.security.private_key);
  dds::Participant participant = runtime::open_participant(o.domain, security, "als-record");

  std::vector<Stream> streams;
  for (const auto& t : record::recorded_topics()) streams.push_back(Stream{t, {}, {}, {}});
  // Each reader matches the writers of its topic; a deep history per
  // instance rides out a slow disk, or a loop flying in lockstep faster than
  // the recorder gets the CPU, without losing a sample: 16384 per aircraft
  // (13.6 min at 20 Hz; a whole lockstep flight of that length), bounded
  // over every aircraft so a backlog cannot take the machine's memory.
  // Every partition: a sharded fleet's aircraft are in their shards'.
  constexpr std::int32_t kDepth = 16384, kMaxSamples = 1 << 20;
  const dds::Qos radar = dds::radar_qos(!o.radar_best_effort);
  const auto all = dds::every_partition();
  open_stream<als_wire_PitchCommand>(participant, streams[1], dds::command_qos(),
                                     dds::command_qos().keep_last(kDepth).max_samples(kMaxSamples).partitions(all));
  open_stream<als_wire_ApproachPlan>(participant, streams[2], dds::plan_qos(), dds::plan_qos().keep_last(16).partitions(all));
  open_stream<als_wire_TrackerStatus>(participant, streams[3], dds::status_qos(), dds::status_qos().keep_last(16));
  open_stream<als_wire_AircraftTruth>(participant, streams[4], dds::truth_qos(), dds::truth_qos().keep_last(kDepth).max_samples(kMaxSamples));
  open_stream<als_wire_AircraftReport>(participant, streams[5], dds::report_qos(),
                                       dds::report_qos().keep_last(kDepth).max_samples(kMaxSamples).partitions(all));
  // A topic newer than the identity's grants is refused: recorded without it.
  try {
    open_stream<als_wire_AircraftAirData>(participant, streams[6], dds::air_data_qos(),
                                          dds::air_data_qos().keep_last(kDepth).max_samples(kMaxSamples));
  } catch (const dds::Error& e) {
    if (!dds::not_permitted(e)) throw;
    spdlog::warn("the permissions do not grant {}: it is not recorded (als-pki issues grants with it)", dds::kAirDataTopic);
  }
  // The lateral axis's samples and bank commands: the same, newer than grants version 4.
  try {
    open_stream<als_wire_BankCommand>(participant, streams[8], dds::command_qos(),
                                      dds::command_qos().keep_last(kDepth).max_samples(kMaxSamples).partitions(all));
    open_stream<als_wire_LateralSample>(participant, streams[7], radar,
                                        dds::Qos(radar).keep_last(kDepth).max_samples(kMaxSamples).partitions(all));
  } catch (const dds::Error& e) {
    if (!dds::not_permitted(e)) throw;
    spdlog::warn("the permissions do not grant {} and {}: the lateral axis is not recorded (als-pki issues grants "
                 "with them)", dds::kLateralTopic, dds::kBankTopic);
  }
  // The radar reader last: a simulator waiting for it (sim.radar_readers)
  // starts once the recorder hears the tracker, when asked to wait for one.
  if (o.wait_for_tracker_s > 0.0) {
    const std::int64_t give_up = runtime::monotonic_ns() + to_ns(o.wait_for_tracker_s);
    dds_subscription_matched_status_t m{};
    while (dds_get_subscription_matched_status(streams[1].reader.get(), &m) == DDS_RETCODE_OK && m.current_count == 0 &&
           runtime::monotonic_ns() < give_up && !stop)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (m.current_count == 0)
      spdlog::warn("no tracker's commands after {} s (--wait-for-tracker): recording without", o.wait_for_tracker_s);
  }
  open_stream<als_wire_RadarSample>(participant, streams[0], radar,
                                    dds::Qos(radar).keep_last(kDepth).max_samples(kMaxSamples).partitions(all));

  dds::WaitSet ws(participant);
  for (std::size_t k = 0; k < streams.size(); ++k)
    if (streams[k].ready.get() > 0) ws.attach(streams[k].ready, static_cast<dds_attach_t>(k + 1));

  Files files(o, streams);
  files.current();
  spdlog::info("recording DDS domain {}: {} topics", o.domain, streams.size());
  const std::int64_t start = runtime::monotonic_ns();
  std::int64_t last_progress = start, last_flush = start;
  std::uint64_t last_total = 0;
  std::vector<std::uint8_t> buf;
  std::uint32_t disposes = 0;
  std::array<ddsi_serdata*, 64> data{};
  std::array<dds_sample_info_t, 64> infos{};
  std::array<dds_attach_t, 8> triggered{};
  // Every sample the readers hold, into the file; returns how many.
  const auto take_all = [&] {
    std::uint64_t taken = 0;
    for (auto& s : streams) {
      if (s.reader.get() <= 0) continue;  // a topic the grants refused
      for (;;) {
        const dds_return_t n = dds_takecdr(s.reader.get(), data.data(), static_cast<std::uint32_t>(data.size()),
                                           infos.data(), DDS_ANY_STATE);
        if (n <= 0) break;
        taken += static_cast<std::uint64_t>(n);
        const auto received_at = static_cast<std::uint64_t>(realtime_ns());
        for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
          const dds_sample_info_t& info = infos[i];
          const std::uint32_t size = ddsi_serdata_size(data[i]);
          buf.resize(size);
          ddsi_serdata_to_ser(data[i], 0, size, buf.data());
          ddsi_serdata_unref(data[i]);
          std::optional<std::uint32_t> sequence;
          if (info.valid_data) {
            if (s.meta.numbered) count_gaps(s.gaps, info.publication_handle, buf);
            sequence = s.sequence++;
            files.current().write(s.channel, *sequence, received_at,
                                  static_cast<std::uint64_t>(info.source_timestamp), buf);
            ++s.received;
          }
          // The instance state is the instance's: only its last sample of
          // the batch is the dispose (as the tracker reads it). A full batch
          // may end before the instance's last samples: whether the reader
          // still holds one of it says (the dispose is the last).
          bool later = false;
          for (std::size_t j = i + 1; j < static_cast<std::size_t>(n) && !later; ++j)
            later = infos[j].instance_handle == info.instance_handle;
          if (!later && info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED &&
              static_cast<std::size_t>(n) == data.size()) {
            ddsi_serdata* next = nullptr;
            dds_sample_info_t next_info{};
            if (dds_readcdr_instance(s.reader.get(), &next, 1, &next_info, info.instance_handle, DDS_ANY_STATE) > 0) {
              later = true;
              ddsi_serdata_unref(next);
            }
          }
          if (info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED && !later) {
            const std::string d = record::dispose_json(s.meta.topic, record::key_of(buf), sequence);
            files.current().write(files.dispose_channel(), disposes++, received_at,
                                  static_cast<std::uint64_t>(info.source_timestamp),
                                  std::span(reinterpret_cast<const std::uint8_t*>(d.data()), d.size()));
            ++s.disposes;
          } else if (!info.valid_data) {
            ++s.instance_changes;
          }
        }
      }
    }
    return taken;
  };
  int rc = 0;
  try {
    while (!stop) {
      ws.wait(to_ns(0.1), triggered);
      take_all();
      const std::int64_t now = runtime::monotonic_ns();
      if (now - last_flush >= to_ns(1.0)) {  // an idle second still reaches the file
        files.current().flush_chunk();
        last_flush = now;
      }
      files.maybe_rotate(now);
      if (now - last_progress >= to_ns(1.0)) {
        std::uint64_t total = 0;
        for (const auto& s : streams) total += s.received;
        spdlog::info("t = {:.0f} s, {:.0f} messages/s, radar {}, commands {}, plans {}, status {}, truth {}, reports {}, "
                     "air data {}, lateral {}, bank {}, file {:.1f} MB",
                     to_s(now - start), static_cast<double>(total - last_total) / to_s(now - last_progress),
                     streams[0].received, streams[1].received, streams[2].received, streams[3].received,
                     streams[4].received, streams[5].received, streams[6].received, streams[7].received,
                     streams[8].received, static_cast<double>(files.current().size_bytes()) / 1e6);
        last_total = total;
        last_progress = now;
      }
      if (o.duration_s > 0 && now - start >= to_ns(o.duration_s)) break;
    }
    // Stopped: what is still arriving (a reader a little behind its writers:
    // a lockstep flight outruns the recorder) goes into the file before it
    // closes, until 0.3 s pass without a sample, for at most 3 s.
    for (std::int64_t quiet_since = runtime::monotonic_ns(), give_up = quiet_since + to_ns(3.0);;) {
      const std::int64_t now = runtime::monotonic_ns();
      if (take_all() > 0) quiet_since = now;
      if (now - quiet_since >= to_ns(0.3) || now >= give_up) break;
      ws.wait(to_ns(0.05), triggered);
    }
    files.close();
  } catch (const record::WriteError& e) {
    spdlog::error("{}", e.what());
    try {
      files.close();  // the summary, when it still fits
    } catch (const std::exception& e2) {
      spdlog::error("the recording ends without its summary ({}); `als-record recover` makes it whole", e2.what());
      files.abandon();
    }
    rc = 1;
  }

  // What DDS itself lost or refused, beside the recorder's own counts.
  nlohmann::json stats = {{"files", files.paths()}, {"topics", nlohmann::json::object()}};
  for (const auto& s : streams) {
    dds_sample_lost_status_t lost{};
    dds_sample_rejected_status_t rejected{};
    dds_get_sample_lost_status(s.reader.get(), &lost);
    dds_get_sample_rejected_status(s.reader.get(), &rejected);
    stats["topics"][s.meta.topic] = {{"recorded", s.received},
                                {"disposes", s.disposes},
                                {"instance_changes", s.instance_changes},
                                {"dds_sample_lost", lost.total_count},
                                {"dds_sample_rejected", rejected.total_count}};
    if (!s.meta.numbered) {
      spdlog::info("{}: {} recorded, {} lost and {} rejected by DDS", s.meta.topic, s.received, lost.total_count,
                   rejected.total_count);
      continue;
    }
    // A reader behind a keep-last writer loses what the writer's history
    // dropped, and DDS counts none of it: the writers' numbering does.
    stats["topics"][s.meta.topic]["sequence_gaps"] = s.gaps.missing();
    spdlog::log(s.gaps.missing() == 0 ? spdlog::level::info : spdlog::level::warn,
                "{}: {} recorded, {} lost and {} rejected by DDS, {} missing by the writers' numbering", s.meta.topic,
                s.received, lost.total_count, rejected.total_count, s.gaps.missing());
  }
  if (!o.stats_json.empty()) std::ofstream(o.stats_json) << stats.dump(2) << "\n";
  return rc;
}

// --- reading ---------------------------------------------------------------

namespace {

struct Opened {
  std::unique_ptr<record::Reader> reader;
  record::Reader::Contents contents;
};

Opened open_recording(const std::string& path) {
  Opened o;
  o.reader = std::make_unique<record::Reader>(path);
  o.contents = o.reader->read_all();
  if (o.contents.summary.truncated_at) spdlog::warn("{}: {}", path, o.contents.summary.note);
  return o;
}

}  // namespace

int run_info(const std::string& path) {
  const Opened o = open_recording(path);
  const auto& c = o.contents;
  nlohmann::json j;
  j["file"] = path;
  j["complete"] = c.summary.complete;
  if (c.summary.truncated_at) j["truncated_at"] = *c.summary.truncated_at;
  j["library"] = c.summary.library;
  j["chunks"] = c.summary.chunks;
  j["messages"] = c.summary.messages;
  std::map<std::uint16_t, std::uint64_t> counts;
  std::uint64_t first = 0, last = 0;
  for (const auto& m : c.messages) {
    ++counts[m.channel_id];
    first = first == 0 ? m.log_time_ns : std::min(first, m.log_time_ns);
    last = std::max(last, m.log_time_ns);
  }
  for (const auto& [id, ch] : c.channels)
    j["channels"].push_back({{"id", id},
                             {"topic", ch.topic},
                             {"schema", c.schemas.contains(ch.schema_id) ? c.schemas.at(ch.schema_id).name : ""},
                             {"message_encoding", ch.message_encoding},
                             {"messages", counts[id]}});
  j["duration_s"] = last > first ? static_cast<double>(last - first) / 1e9 : 0.0;
  for (const auto& m : c.metadata) j["metadata"][m.name] = m.entries;
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}

int run_export(const std::string& path, const std::string& dir) {
  const Opened o = open_recording(path);
  record::CsvWriter csv(dir);
  std::map<std::uint16_t, std::string> topic_of;
  for (const auto& [id, ch] : o.contents.channels) topic_of[id] = ch.topic;
  for (const auto& m : o.contents.messages) {
    const std::string& t = topic_of[m.channel_id];
    try {
      csv.write(t, {m.log_time_ns, m.publish_time_ns, m.sequence}, m.data);
    } catch (const record::CdrError& e) {
      throw std::runtime_error(path + ": a " + t + " message (sequence " + std::to_string(m.sequence) +
                               ") does not decode: " + e.what());
    }
  }
  const auto rows = csv.rows();
  spdlog::info("{}: {} rows into {} (radar, commands, plans, truth, reports, air_data, lateral, bank, status, disposes .csv)", path, rows, dir);
  return 0;
}

int run_recover(const std::string& in, const std::string& out) {
  record::Writer::Options wo;
  wo.library = std::string("als-record recover ") + kVersion;
  const auto s = record::recover(in, out, wo);
  if (s.truncated_at) spdlog::warn("{}: {}", in, s.note);
  spdlog::info("{}: {} messages in {} chunks recovered into {}", in, s.messages, s.chunks, out);
  return 0;
}

}  // namespace als::recorder
