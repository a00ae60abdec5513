#!/usr/bin/env python3
"""An implementation of ../shared/docs/model.md written apart from libals.

Given the parameters printed by `als-study config --json` and the
disturbance columns (turbulence, noise_m) of `als-study simulate`'s CSV, it
recomputes every other column and fails when any differs by more than 1e-9.
It also checks the open-loop step against the closed form to 1e-6.

usage: independent_model.py path/to/als-study
"""
import csv
import io
import json
import math
import subprocess
import sys

TOL = 1e-9


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def params(study, extra):
    j = json.loads(run([study, "config", "--json"] + extra))
    return {f"{s}.{k}": v["value"] for s, keys in j.items() for k, v in keys.items()}


def rk4(x, h, f):
    k1 = f(x)
    k2 = f([a + 0.5 * h * b for a, b in zip(x, k1)])
    k3 = f([a + 0.5 * h * b for a, b in zip(x, k2)])
    k4 = f([a + h * b for a, b in zip(x, k3)])
    return [a + h / 6.0 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(x, k1, k2, k3, k4)]


def plant_f(G, t1, t2, u):
    # τ1 τ2 z''' + (τ1 + τ2) z'' + z' = G u   (eq 1)
    return lambda x: [x[1], x[2], (G * u - x[1] - (t1 + t2) * x[2]) / (t1 * t2)]


def simulate(p, rows, scenario, nrf):
    dt = p["loop.dt_s"]
    G, t1, t2 = p["aircraft.gain_m_per_rad_s"], p["aircraft.tau1_s"], p["aircraft.tau2_s"]
    Gm, m1, m2 = p["onboard_model.gain_m_per_rad_s"], p["onboard_model.tau1_s"], p["onboard_model.tau2_s"]
    al, be, ga = p["tracker.alpha"], p["tracker.beta"], p["tracker.gamma"]
    K0, KP, KI, KD, KDD = (p["controller.k0_rad_per_m"], p["controller.kp"], p["controller.ki_s"],
                           p["controller.kd_s"], p["controller.kdd_s2"])
    a_lp = math.exp(-dt * p["controller.omega_c_rad_s"])
    w, zeta, phi, psi = (p["noise_filter.omega_rad_s"], p["noise_filter.zeta"], p["noise_filter.phi_s"],
                         p["noise_filter.psi_s2"])
    h = p["scenario.step_height_m"]

    plane = [0.0, 0.0, 0.0]
    model = [0.0, 0.0, 0.0]
    y = [0.0, 0.0]
    ze = zed = zedd = zs = 0.0
    integ = 0.0
    cmd = 0.0
    out = []
    for n, row in enumerate(rows):
        t = n * dt
        r = h if scenario in ("step", "open-loop-step") else 0.0
        if n == 0:
            y = [row["noise_m"], 0.0]  # a track starts at its first measurement
        z = plane[0]
        x = z + row["noise_m"]                                   # 1
        if scenario == "open-loop-step":
            c, pos, e = r, x, r - x
            ze_o = zed_o = zedd_o = 0.0
        else:
            if nrf:                                              # 2, eqs 10–11
                forcing = w * w * x + phi * w * w * model[1] + psi * w * w * model[2]
                y = rk4(y, dt, lambda s: [s[1], forcing - w * w * s[0] - 2 * zeta * w * s[1]])
                pos = y[0]
            else:
                pos = x
            e = r - pos                                          # 3
            zp = ze + dt * zed                                   # eq 2
            ze_n = (1 - al) * zp + al * e                        # eq 3
            zed_n = (1 - be) * zed + be * (e - ze) / dt          # eq 4
            zs_n = (1 - ga) * zs + ga * (zed_n - zed) / dt       # eq 5
            zedd_n = zedd + ga * (zs_n - zs)                     # eq 6
            integ += K0 / KI * (ze_n + ze) / 2 * dt              # eq 7
            raw = K0 * (KP * ze_n + KD * zed_n + KDD * zedd_n) + integ   # eq 8
            cmd = a_lp * cmd + (1 - a_lp) * raw                  # eq 9
            ze, zed, zs, zedd = ze_n, zed_n, zs_n, zedd_n
            c = cmd
            ze_o, zed_o, zedd_o = ze, zed, zedd
            if nrf:
                model = rk4(model, dt, plant_f(Gm, m1, m2, c))
        out.append({"t_s": t, "reference_m": r, "altitude_m": z, "measured_m": x, "position_m": pos,
                    "error_m": e, "ze_m": ze_o, "error_rate_m_s": zed_o, "error_acc_m_s2": zedd_o,
                    "pitch_cmd_rad": c})
        plane = rk4(plane, dt, plant_f(G, t1, t2, c + row["turbulence"]))   # 6
    return out


def main():
    study = sys.argv[1]
    failures = 0
    checked = 0
    for scenario in ("step", "turbulence", "open-loop-step"):
        for nrf in (False, True):
            if scenario == "open-loop-step" and nrf:
                continue
            extra = ["--set", "noise_filter.enabled=true"] if nrf else []
            p = params(study, extra)
            text = run([study, "simulate", "--scenario", scenario, "--duration", "60", "--seed", "3", "--csv", "-"]
                       + (["--noise-filter"] if nrf else []))
            rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(io.StringIO(text))]
            if scenario == "turbulence":
                assert any(r["turbulence"] != 0 for r in rows) and any(r["noise_m"] != 0 for r in rows)
            ref = simulate(p, rows, scenario, nrf)
            worst = 0.0
            for got, want in zip(rows, ref):
                for k, v in want.items():
                    d = abs(got[k] - v)
                    if not d <= TOL:
                        if failures < 10:
                            print(f"FAIL {scenario} nrf={nrf} t={want['t_s']:.2f} {k}: {got[k]!r} vs {v!r}")
                        failures += 1
                    worst = max(worst, d)
                    checked += 1
            print(f"{scenario:15s} noise_filter={str(nrf):5s} {len(rows)} rows, worst |difference| {worst:.3g}")
            if scenario == "open-loop-step":
                G, t1, t2 = p["aircraft.gain_m_per_rad_s"], p["aircraft.tau1_s"], p["aircraft.tau2_s"]
                worst_a = 0.0
                for r in rows:
                    t = r["t_s"]
                    z = G * (t - (t1 + t2) + (t1 ** 2 * math.exp(-t / t1) - t2 ** 2 * math.exp(-t / t2)) / (t1 - t2))
                    worst_a = max(worst_a, abs(r["altitude_m"] - z))
                print(f"open-loop-step against the closed form: worst |difference| {worst_a:.3g} m")
                if not worst_a <= 1e-6:
                    failures += 1
    print(f"{checked - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
