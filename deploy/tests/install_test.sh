#!/usr/bin/env bash
# The install layout as a Debian admin gets it:
#   1. cmake --install --prefix /usr into a scratch DESTDIR: the configuration
#      in /etc/als where the units read it, the units in systemd's directory,
#      man pages, --version on every program;
#   2. find_package(als) from that prefix builds and runs a tiny consumer;
#   3. cpack -G DEB builds the package, dpkg installs it into a scratch root
#      (dpkg --root) with the same layout.
set -euo pipefail
src=$1 build=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
ok() { echo "ok: $*"; }

check_layout() {  # root
  local root=$1
  local unit=$root/lib/systemd/system/als-tracker.service
  [ -f "$root/etc/als/tracker.toml" ] || fail "$root/etc/als/tracker.toml missing"
  [ ! -e "$root/usr/etc" ] || fail "configuration under /usr/etc"
  [ -f "$unit" ] || fail "$unit missing"
  grep -q '^ExecStart=/usr/bin/als-tracker --config /etc/als/tracker.toml --set security.private_key=${CREDENTIALS_DIRECTORY}/als-private-key$' "$unit" \
    || fail "the tracker unit does not run /usr/bin/als-tracker on /etc/als/tracker.toml: $(grep ExecStart "$unit")"
  grep -q 'CYCLONEDDS_URI=file:///etc/als/cyclonedds.xml' "$unit" || fail "the unit's DDS XML is not /etc/als/cyclonedds.xml"
  [ -f "$root/etc/als/cyclonedds.xml" ] || fail "/etc/als/cyclonedds.xml missing"
  [ -f "$root/etc/als/tracker.env" ] || fail "/etc/als/tracker.env missing"
  grep -q '^pki_dir = "/etc/als/pki"' "$root/etc/als/tracker.toml" || fail "tracker.toml does not name /etc/als/pki"
  local sim=$root/lib/systemd/system/als-sim.service
  [ -f "$sim" ] || fail "$sim missing"
  ! grep -q '^\[Install\]' "$sim" || fail "als-sim.service can be enabled at boot"
  grep -q '^LoadCredential=als-private-key:/etc/als/pki/tracker-primary.key$' "$unit" \
    || fail "the tracker unit does not hand its private key over as a credential"
  local console=$root/lib/systemd/system/als-console.service
  grep -q '^ExecStart=/usr/bin/als-console --domain 0 --pki-dir /etc/als/pki --identity monitor ' "$console" \
    || fail "the console unit does not run /usr/bin/als-console as the monitor: $(grep ExecStart "$console")"
  [ -f "$root/usr/share/als/console/index.html" ] && [ -f "$root/usr/share/als/console/vendor/uplot/LICENSE" ] \
    || fail "the console's page (and uPlot's licence) is not under /usr/share/als/console"
  local recorder=$root/lib/systemd/system/als-record.service
  grep -q '^ExecStart=/usr/bin/als-record record --domain 0 --pki-dir /etc/als/pki --identity monitor ' "$recorder" \
    || fail "the recorder unit does not run /usr/bin/als-record as the monitor: $(grep ExecStart "$recorder")"
  for p in als-tracker als-sim als-status als-study als-pki als-console als-plan als-record als-replay; do
    [ -x "$root/usr/bin/$p" ] || fail "/usr/bin/$p missing"
    [ -f "$root/usr/share/man/man1/$p.1" ] || [ -f "$root/usr/share/man/man1/$p.1.gz" ] || fail "man page of $p missing"
    v=$("$root/usr/bin/$p" --version) || fail "$p --version failed"
    [[ "$v" =~ ^$p\ [0-9]+\.[0-9]+\.[0-9]+$ ]] || fail "$p --version printed '$v'"
  done
  [ -f "$root/usr/share/doc/als/README.md" ] && [ -f "$root/usr/share/doc/als/docs/model.md" ] || fail "docs missing"
  [ -f "$root/usr/share/als/reproduce.py" ] || fail "the reproduction driver is missing"
  ok "layout under $root: /etc/als, $(basename "$(dirname "$unit")") units, man pages, --version"
}

# 1. cmake --install --prefix /usr into a scratch DESTDIR.
DESTDIR=$work/root cmake --install "$build" --prefix /usr >/dev/null
check_layout "$work/root"

# 1b. Into another prefix: the configuration and the units agree on where
# the PKI is (the prefix's etc/als), and the unit's environment file is there.
p=$work/opt/als
cmake --install "$build" --prefix "$p" >/dev/null
grep -q "^pki_dir = \"$p/etc/als/pki\"" "$p/etc/als/tracker.toml" \
  || fail "the prefix's tracker.toml does not name $p/etc/als/pki: $(grep pki_dir "$p/etc/als/tracker.toml")"
grep -q "^LoadCredential=als-private-key:$p/etc/als/pki/tracker-primary.key$" "$p/lib/systemd/system/als-tracker.service" \
  || fail "the prefix's unit reads another key"
grep -q "^EnvironmentFile=-$p/etc/als/tracker.env$" "$p/lib/systemd/system/als-tracker.service" && \
  [ -f "$p/etc/als/tracker.env" ] || fail "the unit's tracker.env is not installed beside it"
ok "prefix $p: tracker.toml, the unit and tracker.env agree on $p/etc/als"

# 2. find_package(als) from the installed prefix.
cmake -S "$src/deploy/tests/consumer" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$work/root/usr" >/dev/null \
  || fail "find_package(als) failed"
cmake --build "$work/consumer" >/dev/null || fail "the consumer does not build against the installed library"
out=$("$work/consumer/als_consumer")
[[ "$out" == *"step overshoot 37.8 %"* ]] || fail "the consumer printed '$out'"
ok "find_package(als): $out"

# 3. The Debian package, installed by dpkg into a scratch root.
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/deb" >/dev/null) || fail "cpack -G DEB failed"
deb=$(ls "$work"/deb/als_*.deb)
# Each output is read whole before grep -q sees it: grep -q stops at the first
# match, and under pipefail the writer's SIGPIPE would fail a good package.
info=$(dpkg-deb -I "$deb") conffiles=$(dpkg-deb -I "$deb" conffiles)
grep -q '^ *Package: als$' <<<"$info" || fail "not an als package: $(head -c 400 <<<"$info")"
grep -q '^/etc/als/tracker.toml$' <<<"$conffiles" || fail "/etc/als/tracker.toml is not a conffile: $conffiles"
# Debian's own checker: no error and no warning (its informational tags are
# listed, not failed on).
command -v lintian >/dev/null || fail "lintian is not installed (quickstart.sh test installs it)"
report=$(lintian --tag-display-limit 0 "$deb" 2>&1 | grep -v 'running with root privileges' || true)
errors=$(grep -c '^E:' <<<"$report" || true) warnings=$(grep -c '^W:' <<<"$report" || true)
[ "$errors" -eq 0 ] && [ "$warnings" -eq 0 ] || fail "lintian: $errors errors, $warnings warnings: $report"
ok "lintian $(basename "$deb"): 0 errors, 0 warnings"
r=$work/dpkgroot
mkdir -p "$r/var/lib/dpkg/info" "$r/var/lib/dpkg/updates"
touch "$r/var/lib/dpkg/status"
dpkg --root="$r" --force-depends --force-script-chrootless --log=/dev/null -i "$deb" >/dev/null \
  || fail "dpkg -i $(basename "$deb") into a scratch root failed"
status=$(dpkg --root="$r" -s als)
grep -q '^Status: install ok installed' <<<"$status" || fail "dpkg does not list als as installed: $status"
check_layout "$r"
ok "$(basename "$deb") installs ($(dpkg-deb -f "$deb" Depends | cut -c1-80)...)"
echo "1 passed, 0 failed: install layout, find_package(als), Debian package"
