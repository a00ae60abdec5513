#!/usr/bin/env bash
# The README's Quick start: install what is missing, build once, then
#   run   the main job: als-tracker and als-sim closing the loop over DDS on
#         loopback in real time (two aircraft on a glide path to touchdown),
#         a progress line every second, round trips and costs at the end
#   test  every test (ctest, two at a time)
#   reproduce  the paper's tables and figures into out/reproduction (reproduction.md, PNG, SVG)
#   soak  (not in CI) one hour of simulated flight in lockstep and ten minutes
#         in real time with every radar fault on (tests/dds/soak.py)
# Works on a fresh Debian 12 machine; uses sudo for apt-get when not root.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD

usage() { echo "usage: $0 run|test|reproduce|soak" >&2; exit 2; }
[ $# -eq 1 ] || usage
case "$1" in run|test|reproduce|soak) ;; *) usage ;; esac

packages=(
  cmake ninja-build g++ python3
  libeigen3-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libnlopt-cxx-dev
  libspdlog-dev libboost-dev libsystemd-dev pkg-config cyclonedds-dev cyclonedds-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  libfastrtps-dev fastddsgen   # the cross-vendor test's Fast DDS peer
  gnuplot-nox                  # the reproduction's figures
  clang libclang-rt-14-dev     # libFuzzer and the sanitizer runtimes
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "quickstart: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake --preset release >/dev/null
cmake --build --preset release

# Every DDS process of this project stays on loopback (no multicast).
export CYCLONEDDS_URI="file://$root/deploy/dds/cyclonedds-loopback.xml"

run_loop() {
  local bin=$root/build/release domain=17
  "$bin/services/als-tracker/als-tracker" --set dds.domain_id=$domain \
    --set daemon.timing_json="$bin/als-tracker-timing.json" &
  local tracker=$!
  trap 'kill -TERM $tracker 2>/dev/null || true' EXIT
  "$bin/sim/als-sim" --set dds.domain_id=$domain --mode realtime --scenario glide --aircraft 2 --duration 60 \
    --summary-json "$bin/als-sim-summary.json"
  kill -TERM $tracker
  wait $tracker
  trap - EXIT
  echo "summary JSON: $bin/als-sim-summary.json; tracker timing: $bin/als-tracker-timing.json"
}

case "$1" in
  run)  run_loop ;;
  test)
    ctest --preset release
    # The unit suite and the lockstep DDS cases under ASan + UBSan (the
    # real-time ones are timing tests, run above without instrumentation).
    cmake --preset asan >/dev/null
    cmake --build --preset asan
    ctest --preset asan -E "realtime|kill|standby|two_hosts|interop|coasts|reproduce|deploy"
    # The tracker's threads (real-time loop, Asio status thread, SIGHUP
    # hand-off) under TSan, on the DDS cases that exercise them.
    cmake --preset tsan >/dev/null
    cmake --build --preset tsan --target als-tracker als-sim als-status
    TSAN_OPTIONS="halt_on_error=1 suppressions=$root/tests/tsan.supp" \
      ctest --test-dir build/tsan -R "dds_(multi-aircraft|faults-accounted|sigterm)" --output-on-failure
    # Fuzzers: a bounded run of each on a copy of the committed corpus.
    cmake --preset fuzz >/dev/null
    cmake --build --preset fuzz
    for f in track config; do
      work=$(mktemp -d)
      cp -r "fuzz/corpus/$f/." "$work/"
      "build/fuzz/fuzz/fuzz_$f" "$work" -max_total_time="${ALS_FUZZ_SECONDS:-60}" -print_final_stats=1 2>&1 | tail -5
      rm -rf "$work"
    done
    ;;
  soak) python3 tests/dds/soak.py "$root/build/release" "${ALS_SOAK_LOCKSTEP_S:-3600}" "${ALS_SOAK_REALTIME_S:-600}" ;;
  reproduce)
    build/release/tools/als-study/als-study reproduce --out out/reproduction ;;
esac
