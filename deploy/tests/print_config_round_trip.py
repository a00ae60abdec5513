#!/usr/bin/env python3
"""--print-config (als-study: config --toml) output loads back with --config and
prints the same again, for every program, from the defaults and from each
deployed config."""
import os
import subprocess
import sys
import tempfile

tracker, sim, study, config_dir = sys.argv[1:5]
failures = []
attempts = 0


def round_trip(name, printer, loader):
    global attempts
    attempts += 1
    with tempfile.TemporaryDirectory() as tmp:
        first = subprocess.run(printer, capture_output=True, text=True)
        if first.returncode != 0:
            failures.append(f"{name}: printing exited {first.returncode}: {first.stderr.strip()}")
            return
        path = os.path.join(tmp, "printed.toml")
        with open(path, "w") as f:
            f.write(first.stdout)
        second = subprocess.run(loader(path), capture_output=True, text=True)
        if second.returncode != 0:
            failures.append(f"{name}: the printed config does not load back: {second.stderr.strip()}")
        elif second.stdout != first.stdout:
            failures.append(f"{name}: loading the printed config prints something else")
        else:
            print(f"ok: {name}")


round_trip("als-tracker defaults", [tracker, "--print-config"], lambda p: [tracker, "--config", p, "--print-config"])
for cfg in ("tracker.toml", "tracker-standby.toml"):
    round_trip(f"als-tracker {cfg}", [tracker, "--config", os.path.join(config_dir, cfg), "--print-config"],
               lambda p: [tracker, "--config", p, "--print-config"])
round_trip("als-sim defaults", [sim, "--print-config"], lambda p: [sim, "--config", p, "--print-config"])
round_trip("als-sim sim.toml", [sim, "--config", os.path.join(config_dir, "sim.toml"), "--print-config"],
           lambda p: [sim, "--config", p, "--print-config"])
round_trip("als-study defaults", [study, "config", "--toml"], lambda p: [study, "config", "--config", p, "--toml"])
# The 747's config serves every program.
b747 = os.path.join(config_dir, "b747-approach.toml")
round_trip("als-tracker b747-approach.toml", [tracker, "--config", b747, "--print-config"],
           lambda p: [tracker, "--config", p, "--print-config"])
round_trip("als-sim b747-approach.toml", [sim, "--config", b747, "--print-config"],
           lambda p: [sim, "--config", p, "--print-config"])
round_trip("als-study b747-approach.toml", [study, "config", "--config", b747, "--toml"],
           lambda p: [study, "config", "--config", p, "--toml"])

# Both axes: the daemon takes approach.lateral (it tracks whatever lateral
# samples come); the simulator flies it in the approach scenario and refuses
# it with another scenario, naming the key and the scenario.
attempts += 1
r = subprocess.run([tracker, "--set", "approach.lateral=true", "--print-config"], capture_output=True, text=True)
if r.returncode == 0 and "lateral = true" in r.stdout:
    print("ok: als-tracker takes approach.lateral = true")
else:
    failures.append(f"als-tracker with approach.lateral = true: exit {r.returncode}, {r.stderr.strip()[-200:]}")
for scenario, ok in (("approach", True), ("glide", False)):
    attempts += 1
    r = subprocess.run([sim, "--set", "approach.lateral=true", "--scenario", scenario, "--print-config"],
                       capture_output=True, text=True)
    if ok and r.returncode == 0:
        print("ok: als-sim takes approach.lateral = true in the approach scenario")
    elif not ok and r.returncode == 2 and "approach.lateral = true" in r.stderr and f'"{scenario}"' in r.stderr:
        print(f"ok: als-sim refuses approach.lateral = true with scenario {scenario}, naming both")
    else:
        failures.append(f"als-sim --scenario {scenario} with approach.lateral = true: exit {r.returncode}, "
                        f"{r.stderr.strip()[-200:]}")
attempts += 1
r = subprocess.run([study, "montecarlo", "--runs", "8", "--set", "approach.lateral=true", "--json", "-"],
                   capture_output=True, text=True)
if r.returncode == 0 and '"lateral": true' in r.stdout:
    print("ok: als-study montecarlo flies approach.lateral = true")
else:
    failures.append(f"als-study with approach.lateral = true: exit {r.returncode}, {r.stderr.strip()[-200:]}")

for f in failures:
    print("FAIL:", f)
print(f"{attempts - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
