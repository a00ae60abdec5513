// The recorder's own price per message: a radar sample's CDR into an MCAP
// chunk (zstd level 3, 1 MiB chunks, the CRC, the message index), and the
// reader's per message (decompress, CRC, index checks, CDR decode). The
// recorder process adds DDS's take and, when secured, decryption: the
// record_keep-up test prints that whole figure per message.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "als/record/mcap.hpp"
#include "als/record/wire_cdr.hpp"

namespace {

using namespace als::record;

std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string(name) + "-" + std::to_string(::getpid()) + ".mcap"))
      .string();
}

als_wire_RadarSample sample(std::uint64_t i) {
  return {static_cast<std::uint32_t>(1 + i % 256), i / 256, static_cast<std::int64_t>(i * 195'312),
          60.0 - 0.001 * static_cast<double>(i % 10000) + 1e-7 * static_cast<double>(i % 7), 1500.0 - 0.01 * static_cast<double>(i % 1000)};
}

void BM_WriteRadarSample(benchmark::State& state) {
  const std::string path = temp_path("als-bench-write");
  std::filesystem::remove(path);
  Writer::Options o;
  o.compress = state.range(0) != 0;
  Writer w(path, o);
  const auto ch = w.add_channel(w.add_schema("als::wire::RadarSample", "omgidl", {}), "als_radar_sample", "cdr");
  std::uint64_t i = 0;
  for (auto _ : state) {
    const auto cdr = encode(sample(i));
    w.write(ch, static_cast<std::uint32_t>(i), 1'000'000'000 + i * 195'312, 1'000'000'000 + i * 195'312, cdr);
    ++i;
  }
  w.close();
  state.counters["bytes_per_message"] =
      static_cast<double>(std::filesystem::file_size(path)) / static_cast<double>(std::max<std::uint64_t>(i, 1));
  std::filesystem::remove(path);
  state.SetItemsProcessed(static_cast<std::int64_t>(i));
}
BENCHMARK(BM_WriteRadarSample)->Arg(1)->Arg(0)->ArgName("zstd");

void BM_ReadAndDecode(benchmark::State& state) {
  const std::string path = temp_path("als-bench-read");
  std::filesystem::remove(path);
  constexpr std::uint64_t kMessages = 100'000;
  {
    Writer w(path, Writer::Options{});
    const auto ch = w.add_channel(w.add_schema("als::wire::RadarSample", "omgidl", {}), "als_radar_sample", "cdr");
    for (std::uint64_t i = 0; i < kMessages; ++i)
      w.write(ch, static_cast<std::uint32_t>(i), 1'000'000'000 + i * 195'312, 1'000'000'000 + i * 195'312,
              encode(sample(i)));
    w.close();
  }
  Reader r(path);
  double sum = 0.0;
  for (auto _ : state) {
    Reader::Handlers h;
    h.message = [&](const MessageView& m) {
      als_wire_RadarSample s;
      decode(m.data, s);
      sum += s.altitude_m;
    };
    benchmark::DoNotOptimize(r.read(h));
  }
  benchmark::DoNotOptimize(sum);
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kMessages));
}
BENCHMARK(BM_ReadAndDecode)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
