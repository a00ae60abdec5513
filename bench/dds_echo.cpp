// The bare transport for the latency comparison: the same publish-and-answer
// pattern as als-tracker, with the same types, topics, QoS and waitset loop
// on the application thread, but no control code. Each radar sample is
// answered at once by a PitchCommand that echoes its seq and measured_at_ns.
// Run als-sim --mode realtime against it, then against als-tracker, in the
// same run (bench/latency.py). With --listener it answers in Cyclone's
// receive thread (a data-available listener) instead: one thread hop less,
// what a listener-driven tracker would save.
//
//   dds_echo --domain 17 [--fifo-priority 80] [--lock-memory] [--write-batch] [--listener]

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "als/cli/cli.hpp"

#include "als_dds/topics.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als/runtime/logging.hpp"
#include "als/runtime/realtime.hpp"

namespace {
std::atomic<bool> g_stop{false};
als::dds::GuardCondition* g_guard = nullptr;
void on_signal(int) {
  g_stop.store(true);
  if (g_guard) g_guard->trigger();
}

// Takes every sample there is and answers each; the answers of one take in one flush.
struct Echo {
  als::dds::Reader<als_wire_RadarSample>& reader;
  als::dds::Writer<als_wire_PitchCommand>& writer;
  std::array<als_wire_RadarSample, 64> samples{};
  std::array<dds_sample_info_t, 64> infos{};
  std::uint64_t seq = 0;
  std::atomic<std::uint64_t> answered{0};

  void answer_all() noexcept {
    for (;;) {
      const std::size_t n = reader.take(samples, infos);
      for (std::size_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
        als_wire_PitchCommand c{};
        c.aircraft_id = samples[i].aircraft_id;
        c.seq = ++seq;
        c.answers_seq = samples[i].seq;
        c.answers_measured_at_ns = samples[i].measured_at_ns;
        c.state = als_wire_TRACK_TRACKING;
        writer.write_deferred(c);
        answered.fetch_add(1, std::memory_order_relaxed);
      }
      writer.flush();
      if (n < samples.size()) break;
    }
  }
};

void on_data_available(dds_entity_t, void* echo) { static_cast<Echo*>(echo)->answer_all(); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dds_echo: answers every radar sample with a pitch command (no control code)"};
  std::uint64_t domain = 0;
  als::runtime::RealtimeSettings rt;
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 230));
  app.add_option("--fifo-priority", rt.fifo_priority, "SCHED_FIFO priority (0: off)");
  app.add_flag("--lock-memory", rt.lock_memory, "mlockall, as realtime.lock_memory");
  app.add_option("--cpu-latency-us", rt.cpu_latency_us, "PM QoS CPU wake-up latency, as realtime.cpu_latency_us (-1: off)");
  bool write_batch = false;
  app.add_flag("--write-batch", write_batch, "one take's answers in one message, as dds.write_batch");
  bool listener = false;
  app.add_flag("--listener", listener, "answer in Cyclone's receive thread (a data-available listener), not a waitset loop");
  als::cli::SecurityOptions sec;
  als::cli::add_security_options(app, sec, "tracker-primary");  // it plays the tracker
  if (const auto rc = als::cli::parse(app, argc, argv)) return *rc;
  als::runtime::setup_logging("dds_echo");
  for (const auto& w : als::runtime::apply_realtime(rt)) std::fprintf(stderr, "dds_echo: warning: %s\n", w.c_str());
  const als::runtime::CpuLatencyRequest cpu_latency(rt.cpu_latency_us);
  als::runtime::log_cpu_latency(cpu_latency);
  try {
    const auto security = als::runtime::SecuritySettings::of(sec.identity, sec.pki_dir, !sec.open, sec.private_key);
    als::dds::Participant participant = als::runtime::open_participant(domain, security, "dds_echo", write_batch);
    als::dds::Topics topics(participant, true);
    als::dds::Reader<als_wire_RadarSample> reader(participant, topics.radar, als::dds::radar_qos(true));
    als::dds::Writer<als_wire_PitchCommand> writer(participant, topics.command, als::dds::command_qos());
    // Plans are read as the tracker reads them (so the sim finds a peer), then ignored.
    als::dds::Reader<als_wire_ApproachPlan> plans(participant, topics.plan, als::dds::plan_qos());
    als::dds::GuardCondition guard(participant);
    als::dds::ReadCondition ready(reader);
    als::dds::WaitSet ws(participant);
    ws.attach(guard, 1);
    if (!listener) ws.attach(ready, 2);
    g_guard = &guard;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    // Its endpoints offer and request no deadline, so with SharedMemory in
    // CYCLONEDDS_URI and iox-roudi running they may go over shared memory.
    std::fprintf(stderr, "dds_echo: shared memory: radar reader %s, command writer %s\n",
                 reader.shared_memory() ? "yes" : "no", writer.shared_memory() ? "yes" : "no");
    Echo echo{reader, writer};
    if (listener) {
      // Cyclone's receive thread answers; this thread only waits for the signal.
      dds_listener_t* l = dds_create_listener(&echo);
      dds_lset_data_available(l, on_data_available);
      const dds_return_t rc = dds_set_listener(reader.get(), l);
      dds_delete_listener(l);
      // (A sample that came before is taken with the next one.)
      if (rc != DDS_RETCODE_OK) throw std::runtime_error("set the radar reader's listener: " + std::string(dds_strretcode(rc)));
    }
    std::array<dds_attach_t, 2> triggered{};
    while (!g_stop) {
      ws.wait(als::to_ns(1.0), triggered);
      if (!listener) echo.answer_all();
    }
    if (listener) dds_set_listener(reader.get(), nullptr);
    const unsigned long long answered = echo.answered.load();
    std::fprintf(stderr, "dds_echo: answered %llu samples\n", answered);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_echo: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
