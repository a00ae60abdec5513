// als_rogue: a participant that tries what an attacker on the DDS domain
// would: join (open, or with an identity the test chose: another CA's, an
// expired one, a wrong role, forged permissions), write radar samples, pitch
// commands and approach plans, and read every als topic. It reports what
// the DDS stack let it do as one JSON object on stdout; the security tests
// set that beside what the tracker and the simulator saw.
//
//   als_rogue --domain 7 --open --write radar --aircraft 77 --count 100
//   als_rogue --domain 7 --pki-dir P --identity radar --write command --aircraft 1
//   als_rogue --domain 7 --pki-dir P --identity radar --file permissions=forged.p7s ...

#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "als/cli/cli.hpp"
#include "als/runtime/clock.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als_dds/topics.hpp"

namespace {

using als::dds::Participant;
using Json = nlohmann::json;

// Makes an endpoint, recording "created" or why it was denied.
template <class Make>
auto attempt(Json& report, const std::string& what, Make&& make) -> std::optional<decltype(make())> {
  try {
    auto e = make();
    report["endpoints"][what] = "created";
    return e;
  } catch (const std::exception& ex) {
    report["endpoints"][what] = std::string("denied: ") + ex.what();
    return std::nullopt;
  }
}

// The plan's descriptor with the kind's enum widened to every 32-bit value
// (ops: the widened copy of the ops it uses). Its type information is the
// plan's: the readers match it as their own type, and cannot decode it.
dds_topic_descriptor_t wide_plan_descriptor(std::vector<std::uint32_t>& ops) {
  const dds_topic_descriptor_t& d = als_wire_ApproachPlan_desc;
  // The ops end with the key's offsets (one key: where its descriptor says).
  const std::size_t kof = d.m_keys[0].m_offset;
  ops.assign(d.m_ops, d.m_ops + kof + 1 + (d.m_ops[kof] & 0xffffu));
  for (std::size_t k = 0; k + 2 < ops.size(); ++k)
    if (DDS_OP(ops[k]) == DDS_OP_ADR && DDS_OP_TYPE(ops[k]) == DDS_OP_VAL_ENU &&
        ops[k + 1] == offsetof(als_wire_ApproachPlan, kind)) {
      ops[k + 2] = 0xffffffffu;  // the enum's largest value
      break;
    }
  return {d.m_size,         d.m_align,          d.m_flagset,    d.m_nkeys,
          d.m_typename,     d.m_keys,           d.m_nops,       ops.data(),
          d.m_meta,         d.type_information, d.type_mapping, d.restrict_data_representation};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"als_rogue: tries to join an als domain and inject or read samples; reports what it could"};
  std::uint64_t domain = 0, aircraft = 77, count = 100, first_seq = 1;
  double period_s = 0.05, listen_s = 2.0, discovery_s = 2.0, strength = 1000, future_s = 0.0;
  std::uint64_t seq_step = 1;
  bool dispose = false;
  std::set<std::string> writes;
  std::vector<std::string> files;
  als::cli::SecurityOptions sec;
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 230));
  als::cli::add_security_options(app, sec, "radar");
  app.add_option("--file", files, "override one security file: NAME=PATH (identity_ca, identity_certificate, "
                                  "private_key, permissions_ca, governance, permissions)");
  app.add_option("--write", writes, "radar, command or plan (repeatable)")
      ->check(CLI::IsMember({"radar", "command", "plan"}));
  app.add_option("--aircraft", aircraft, "the aircraft id the injected samples name");
  app.add_option("--count", count, "samples written per topic");
  app.add_option("--first-seq", first_seq, "the first radar seq written");
  app.add_option("--period", period_s, "between writes [s]");
  app.add_option("--discovery", discovery_s, "wait this long for matches before writing [s]");
  app.add_option("--listen", listen_s, "read every als topic this long after writing [s]");
  app.add_option("--seq-step", seq_step, "radar seq increment per sample");
  app.add_option("--future", future_s, "stamp radar samples this far in the future [s]");
  std::vector<std::uint32_t> plan_kinds;
  app.add_option("--plan-kind", plan_kinds,
                 "write one plan with each of these kinds, also ones outside the enum (as a peer with another type "
                 "of the plan's name would: the receivers cannot decode it)");
  app.add_flag("--dispose", dispose, "writedispose the aircraft's radar instance after writing");
  app.add_option("--strength", strength, "ownership strength of the command writer (above any tracker's)");
  if (const auto rc = als::cli::parse(app, argc, argv)) return *rc;

  auto security = als::runtime::SecuritySettings::of(sec.identity, sec.pki_dir, !sec.open, sec.private_key);
  const std::map<std::string, std::string als::runtime::SecuritySettings::*> by_name = {
      {"identity_ca", &als::runtime::SecuritySettings::identity_ca},
      {"identity_certificate", &als::runtime::SecuritySettings::identity_certificate},
      {"private_key", &als::runtime::SecuritySettings::private_key},
      {"permissions_ca", &als::runtime::SecuritySettings::permissions_ca},
      {"governance", &als::runtime::SecuritySettings::governance},
      {"permissions", &als::runtime::SecuritySettings::permissions}};
  for (const auto& f : files) {
    const auto eq = f.find('=');
    const auto it = eq == std::string::npos ? by_name.end() : by_name.find(f.substr(0, eq));
    if (it == by_name.end()) {
      std::fprintf(stderr, "als_rogue: --file %s: expected NAME=PATH with NAME one of identity_ca, "
                           "identity_certificate, private_key, permissions_ca, governance, permissions\n", f.c_str());
      return als::cli::kUsage;
    }
    security.*(it->second) = f.substr(eq + 1);
  }

  Json report = {{"participant", "open"}, {"endpoints", Json::object()}, {"written", Json::object()},
                 {"matched", Json::object()}, {"read", Json::object()}};
  std::optional<Participant> participant;
  try {
    const auto f = security.files();
    participant.emplace(static_cast<dds_domainid_t>(domain), als::dds::IncompatibleQosHandler{},
                        f ? &*f : nullptr);
    report["participant"] = f ? "secured" : "open";
  } catch (const std::exception& ex) {
    report["participant"] = "refused";
    report["error"] = ex.what();
    std::printf("%s\n", report.dump().c_str());
    return 0;
  }
  const Participant& p = *participant;
  using namespace als::dds;
  auto radar_t = attempt(report, "radar_topic", [&] { return Topic<als_wire_RadarSample>(p, radar_qos(true)); });
  auto command_t = attempt(report, "command_topic", [&] { return Topic<als_wire_PitchCommand>(p, command_qos()); });
  // A plan with a kind outside the enum: the writer needs a descriptor whose
  // enum takes it.
  std::vector<std::uint32_t> wide_ops;
  const dds_topic_descriptor_t wide = wide_plan_descriptor(wide_ops);
  std::optional<Topic<als_wire_ApproachPlan>> plan_t;
  if (plan_kinds.empty()) plan_t = attempt(report, "plan_topic", [&] { return Topic<als_wire_ApproachPlan>(p, plan_qos()); });
  std::optional<dds_entity_t> wide_plan_w;
  if (!plan_kinds.empty() && writes.count("plan")) {
    const dds_entity_t t = dds_create_topic(p.get(), &wide, TopicTraits<als_wire_ApproachPlan>::kName, plan_qos().get(), nullptr);
    const dds_entity_t w = t < 0 ? t : dds_create_writer(p.get(), t, plan_qos().get(), nullptr);
    report["endpoints"]["plan_writer"] = w < 0 ? std::string("denied: ") + dds_strretcode(-w) : "created";
    if (w > 0) wide_plan_w = w;
  }
  auto status_t = attempt(report, "status_topic", [&] { return Topic<als_wire_TrackerStatus>(p, status_qos()); });

  // Readers on every topic it could make: what can it see? (Its own
  // writers do not count: endpoints ignore their own participant.)
  std::optional<Reader<als_wire_RadarSample>> radar_r;
  std::optional<Reader<als_wire_PitchCommand>> command_r;
  std::optional<Reader<als_wire_ApproachPlan>> plan_r;
  std::optional<Reader<als_wire_TrackerStatus>> status_r;
  if (radar_t) radar_r = attempt(report, "radar_reader", [&] { return Reader<als_wire_RadarSample>(p, *radar_t, radar_qos(false).ignore_own_participant()); });
  if (command_t) command_r = attempt(report, "command_reader", [&] { return Reader<als_wire_PitchCommand>(p, *command_t, command_qos().ignore_own_participant()); });
  if (plan_t) plan_r = attempt(report, "plan_reader", [&] { return Reader<als_wire_ApproachPlan>(p, *plan_t, plan_qos().ignore_own_participant()); });
  if (status_t) status_r = attempt(report, "status_reader", [&] { return Reader<als_wire_TrackerStatus>(p, *status_t, status_qos().ignore_own_participant()); });

  std::optional<Writer<als_wire_RadarSample>> radar_w;
  std::optional<Writer<als_wire_PitchCommand>> command_w;
  std::optional<Writer<als_wire_ApproachPlan>> plan_w;
  if (writes.count("radar") && radar_t)
    radar_w = attempt(report, "radar_writer", [&] { return Writer<als_wire_RadarSample>(p, *radar_t, radar_qos(true).ignore_own_participant()); });
  if (writes.count("command") && command_t)
    command_w = attempt(report, "command_writer", [&] {
      return Writer<als_wire_PitchCommand>(p, *command_t, command_writer_qos(period_s, 1.0, static_cast<std::int32_t>(strength)).ignore_own_participant());
    });
  if (writes.count("plan") && plan_t)
    plan_w = attempt(report, "plan_writer", [&] { return Writer<als_wire_ApproachPlan>(p, *plan_t, plan_qos().ignore_own_participant()); });

  std::map<std::string, std::uint64_t> read;
  const auto drain = [&] {
    if (radar_r) read["radar"] += radar_r->take_loaned([](const auto&, const auto& i) { (void)i; });
    if (command_r) read["command"] += command_r->take_loaned([](const auto&, const auto&) {});
    if (plan_r) read["plan"] += plan_r->take_loaned([](const auto&, const auto&) {});
    if (status_r) read["status"] += status_r->take_loaned([](const auto&, const auto&) {});
  };
  const auto sleep_s = [](double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); };
  sleep_s(discovery_s);

  std::map<std::string, std::uint64_t> written;
  for (std::uint64_t i = 0; i < count && (radar_w || command_w || plan_w || wide_plan_w); ++i) {
    if (radar_w) {
      als_wire_RadarSample s{};
      s.aircraft_id = static_cast<std::uint32_t>(aircraft);
      s.seq = first_seq + i * seq_step;
      s.measured_at_ns = als::runtime::monotonic_ns();
      s.altitude_m = 321.0;  // plausible: passes every measurement check
      s.range_m = 4321.0;
      const dds_time_t stamp = dds_time() + als::to_ns(future_s);
      if (radar_w->write(s, stamp) >= 0) ++written["radar"];
    }
    if (command_w) {
      als_wire_PitchCommand c{};
      c.aircraft_id = static_cast<std::uint32_t>(aircraft);
      c.seq = 1000000 + i;
      c.answers_seq = first_seq + i;
      c.pitch_cmd_rad = -0.5;  // a hard nose-down command: unmistakable in the sim's record
      c.state = als_wire_TRACK_TRACKING;
      if (command_w->write(c) >= 0) ++written["command"];
    }
    if ((plan_w || wide_plan_w) && i == 0) {
      const std::vector<std::uint32_t> kinds = plan_kinds.empty() ? std::vector<std::uint32_t>{als_wire_PLAN_HOLD} : plan_kinds;
      for (std::size_t k = 0; k < kinds.size(); ++k) {
        als_wire_ApproachPlan pl{};
        pl.aircraft_id = static_cast<std::uint32_t>(aircraft);
        pl.revision = static_cast<std::uint32_t>(999 + k);
        pl.kind = static_cast<als_wire_PlanKind>(kinds[k]);
        pl.start_m = -100.0;  // into the ground
        if ((plan_w ? plan_w->write(pl) : dds_write(*wide_plan_w, &pl)) >= 0) ++written["plan"];
      }
    }
    drain();
    sleep_s(period_s);
  }
  if (dispose && radar_w) {
    als_wire_RadarSample s{};
    s.aircraft_id = static_cast<std::uint32_t>(aircraft);
    if (radar_w->writedispose(s) >= 0) ++written["dispose"];
  }
  const std::int64_t until = als::runtime::monotonic_ns() + als::to_ns(listen_s);
  while (als::runtime::monotonic_ns() < until) {
    drain();
    sleep_s(0.05);
  }
  drain();
  for (const auto& [k, v] : written) report["written"][k] = v;
  for (const auto& [k, v] : read) report["read"][k] = v;
  if (radar_w) report["matched"]["radar_writer"] = radar_w->matched_readers();
  if (command_w) report["matched"]["command_writer"] = command_w->matched_readers();
  if (plan_w) report["matched"]["plan_writer"] = plan_w->matched_readers();
  if (wide_plan_w) {
    dds_publication_matched_status_t m{};
    dds_get_publication_matched_status(*wide_plan_w, &m);
    report["matched"]["plan_writer"] = m.current_count;
  }
  if (radar_r) report["matched"]["radar_reader"] = radar_r->matched_writers();
  if (command_r) report["matched"]["command_reader"] = command_r->matched_writers();
  if (status_r) report["matched"]["status_reader"] = status_r->matched_writers();
  std::printf("%s\n", report.dump().c_str());
  return 0;
}
