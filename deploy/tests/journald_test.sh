#!/usr/bin/env bash
# Under systemd (JOURNAL_STREAM set) the tracker logs to journald with its
# priorities: `journalctl -p warning` shows its warnings and not its info
# lines. A private journald runs in a mount namespace of its own (tmpfs over
# /run/systemd and /run/log), so the host's logging is not touched.
# usage: journald_test.sh ALS_TRACKER PKI_DIR  (exit 77: skipped, with the reason)
set -euo pipefail
tracker=$1 pki=$2
journald=/lib/systemd/systemd-journald
[ -x "$journald" ] || { echo "SKIPPED: no $journald (apt-get install systemd)"; exit 77; }
[ "$(id -u)" -eq 0 ] || { echo "SKIPPED: a private journald needs root"; exit 77; }
unshare -m true 2>/dev/null || { echo "SKIPPED: cannot make a mount namespace here"; exit 77; }
[[ "${CYCLONEDDS_URI:-}" == *loopback* ]] || { echo "CYCLONEDDS_URI must name the loopback-only config"; exit 1; }

exec unshare -m bash -s "$tracker" "$journald" "$pki" <<'INNER'
set -euo pipefail
tracker=$1 journald=$2 pki=$3
mkdir -p /run/systemd /run/log
mount -t tmpfs tmpfs /run/systemd
mount -t tmpfs tmpfs /run/log
"$journald" &
jpid=$!
trap 'kill $jpid 2>/dev/null || true' EXIT
for _ in $(seq 100); do [ -S /run/systemd/journal/socket ] && break; sleep 0.05; done
[ -S /run/systemd/journal/socket ] || { echo "FAIL: journald did not start"; exit 1; }
# realtime.cpu names a CPU this machine does not have: one warning.
JOURNAL_STREAM=0:0 timeout -s TERM 2 "$tracker" --set dds.domain_id=160 --set security.pki_dir="$pki" --set realtime.cpu=1023 >/dev/null 2>&1 || true
sleep 0.5
all=$(journalctl -D /run/log/journal -t als-tracker --no-pager -o cat)
warnings=$(journalctl -D /run/log/journal -t als-tracker -p warning --no-pager -o cat)
echo "--- journalctl -t als-tracker -p warning:"
echo "$warnings"
grep -q "running on DDS domain 160" <<<"$all" || { echo "FAIL: the tracker's info lines are not in the journal"; exit 1; }
grep -qi "cpu" <<<"$warnings" || { echo "FAIL: the warning is not at warning priority"; exit 1; }
! grep -q "running on DDS domain" <<<"$warnings" || { echo "FAIL: info lines pass -p warning"; exit 1; }
echo "1 passed, 0 failed: the tracker logs to journald with its priorities"
INNER
