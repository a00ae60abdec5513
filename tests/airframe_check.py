#!/usr/bin/env python3
"""The airframe models of `als-study aircraft`, checked by an independent
implementation (numpy, not the project's code):

- its A and B rebuilt here from the flight condition and the nondimensional
  derivatives the JSON reports (Etkin & Reid's small-perturbation equations,
  stability axes), and compared entry by entry;
- the eigenvalues of every exported A (airframe and the loop the ground
  sees) recomputed and compared with the modes and poles reported;
- the CR-2144 flight condition's modes against the published ones
  (short period 0.882 rad/s, zeta 0.625; phugoid 0.134 rad/s, zeta 0.013);
- the lateral-directional model likewise: A and B rebuilt from the
  derivatives and the body-axis inertias (turned into stability axes here),
  the roll, Dutch roll and spiral modes from numpy's eigenvalues, and the
  lateral loop the ground sees (bank hold, yaw damper) stable but for the
  heading and the lateral position.

usage: airframe_check.py ALS_STUDY
"""
import json
import os
import subprocess
import sys

from study_checks import check, finish, need_debian_python, study as run_study

need_debian_python(['numpy'])
import numpy as np  # noqa: E402

G = 9.80665


def study(*args):
    return run_study("aircraft", *args)


def rebuild(j):
    """A, B of states [u, w, q, theta, h], inputs [elevator, thrust]."""
    f, c = j["flight_condition"], j["derivatives"]
    U, rho, m, Iy = f["airspeed_m_s"], f["density_kg_m3"], f["mass_kg"], f["pitch_inertia_kg_m2"]
    S, cb, th0 = f["wing_area_m2"], f["chord_m"], f["flight_path_rad"]
    qS = 0.5 * rho * U * U * S
    Xu = -(c["cd_u"] + 2 * c["cd"]) * qS / (m * U)
    Xw = (c["cl"] - c["cd_alpha"]) * qS / (m * U)
    Zu = -(c["cl_u"] + 2 * c["cl"]) * qS / (m * U)
    Zw = -(c["cl_alpha"] + c["cd"]) * qS / (m * U)
    Zwd = -c["cl_alpha_dot"] * cb / (2 * U) * qS / (m * U)
    Zq = -c["cl_q"] * cb / (2 * U) * qS / m
    Mu = c["cm_u"] * qS * cb / (Iy * U)
    Mw = c["cm_alpha"] * qS * cb / (Iy * U)
    Mwd = c["cm_alpha_dot"] * cb / (2 * U) * qS * cb / (Iy * U)
    Mq = c["cm_q"] * cb / (2 * U) * qS * cb / Iy
    Zde, Mde = -c["cl_elevator"] * qS / m, c["cm_elevator"] * qS * cb / Iy
    # The w equation solved for w', then substituted into the q equation.
    k = 1.0 / (1.0 - Zwd)
    A = np.zeros((5, 5))
    B = np.zeros((5, 2))
    A[0] = [Xu, Xw, 0, -G * np.cos(th0), 0]
    A[1] = [k * Zu, k * Zw, k * (U + Zq), -k * G * np.sin(th0), 0]
    A[2] = [Mu + Mwd * A[1, 0], Mw + Mwd * A[1, 1], Mq + Mwd * A[1, 2], Mwd * A[1, 3], 0]
    A[3] = [0, 0, 1, 0, 0]
    A[4] = [np.sin(th0), -np.cos(th0), 0, U * np.cos(th0), 0]
    B[0] = [0, 1 / m]
    B[1] = [k * Zde, 0]
    B[2] = [Mde + Mwd * k * Zde, f["thrust_arm_m"] / Iy]
    return A, B


def rebuild_lateral(j, f):
    """A, B of states [v, p, r, phi, psi, y], inputs [aileron, rudder, gust_v],
    in the primed form (Etkin & Reid eq 4.9,19): the product of inertia
    folded into each derivative rather than solved out of a matrix."""
    c, ib = j["derivatives"], j["inertias_body_kg_m2"]
    U, rho, m, S, b, th0 = (f["airspeed_m_s"], f["density_kg_m3"], f["mass_kg"], f["wing_area_m2"], j["span_m"],
                            f["flight_path_rad"])
    e = j["body_alpha_rad"]
    # The inertia tensor turned about y by e (x along the trim velocity).
    Ib = np.array([[ib["ixx"], 0, -ib["izx"]], [0, 1, 0], [-ib["izx"], 0, ib["izz"]]])
    R = np.array([[np.cos(e), 0, np.sin(e)], [0, 1, 0], [-np.sin(e), 0, np.cos(e)]])
    Is = R @ Ib @ R.T
    Ix, Iz, Izx = Is[0, 0], Is[2, 2], -Is[0, 2]
    qS = 0.5 * rho * U * U * S
    L = np.array([c["cl_beta"] / U, c["cl_p"] * b / (2 * U), c["cl_r"] * b / (2 * U), c["cl_aileron"],
                  c["cl_rudder"]]) * qS * b
    N = np.array([c["cn_beta"] / U, c["cn_p"] * b / (2 * U), c["cn_r"] * b / (2 * U), c["cn_aileron"],
                  c["cn_rudder"]]) * qS * b
    Y = np.array([c["cy_beta"] / U, c["cy_p"] * b / (2 * U), c["cy_r"] * b / (2 * U), c["cy_aileron"],
                  c["cy_rudder"]]) * qS / m
    d = Ix * Iz - Izx ** 2
    Lp = (Iz * L + Izx * N) / d   # L' of Etkin & Reid: [v, p, r, da, dr]
    Np = (Izx * L + Ix * N) / d
    A = np.zeros((6, 6))
    B = np.zeros((6, 3))
    A[0] = [Y[0], Y[1], Y[2] - U, G * np.cos(th0), 0, 0]
    A[1] = [Lp[0], Lp[1], Lp[2], 0, 0, 0]
    A[2] = [Np[0], Np[1], Np[2], 0, 0, 0]
    A[3] = [0, 1, np.tan(th0), 0, 0, 0]
    A[4] = [0, 0, 1 / np.cos(th0), 0, 0, 0]
    A[5] = [1, 0, 0, 0, U * np.cos(th0), 0]
    B[0] = [Y[3], Y[4], -Y[0]]
    B[1] = [Lp[3], Lp[4], -Lp[0]]
    B[2] = [Np[3], Np[4], -Np[0]]
    return A, B


def close(a, b, rel=1e-9):
    scale = max(np.max(np.abs(a)), np.max(np.abs(b)), 1e-300)
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) <= rel * scale


def modes4(A):
    ev = np.linalg.eigvals(A[:4, :4])
    pairs = sorted([(abs(l), -l.real / abs(l)) for l in ev if l.imag > 0], reverse=True)
    return pairs


for model in ("b747-approach", "b747-cr2144-fc2"):
    j = study("--model", model)
    A, B = rebuild(j)
    Aj = np.array(j["airframe"]["A"])
    Bj = np.array(j["airframe"]["B"])
    check(j["airframe"]["states"] == ["u_m_s", "w_m_s", "q_rad_s", "theta_rad", "h_m"], f"{model}: the state names")
    check(close(A, Aj), f"{model}: A rebuilt from the derivatives equals the exported A")
    check(close(B, Bj), f"{model}: B rebuilt from the derivatives equals the exported B")
    mine = modes4(Aj)
    theirs = [(m["wn_rad_s"], m["zeta"]) for m in j["modes"]]
    check(len(mine) == 2 and all(abs(a[0] - b[0]) < 1e-9 and abs(a[1] - b[1]) < 1e-9 for a, b in zip(mine, theirs)),
          f"{model}: numpy's eigenvalues of A give the reported modes {theirs}")
    check([m["name"] for m in j["modes"]] == ["short-period", "phugoid"], f"{model}: the modes are named")
    loop = j["ground_loop"]
    ev = np.linalg.eigvals(np.array(loop["A"]))
    reported = np.array([complex(p["re"], p["im"]) for p in j["ground_loop_poles"]])
    check(all(np.min(np.abs(reported - e)) < 1e-7 for e in ev),
          f"{model}: numpy's eigenvalues of the ground loop's A are the reported poles")
    check(all(e.real < 1e-9 for e in ev), f"{model}: the loop the ground sees is stable (one integrator: h)")
    check(abs(j["ground_gain_m_s_per_rad"] / j["flight_condition"]["airspeed_m_s"] - 1) < 1e-4,
          f"{model}: with the autothrottle the climb rate per pitch command is U at DC")
    if "lateral" in j:
        lat = j["lateral"]
        A, B = rebuild_lateral(lat, j["flight_condition"])
        Aj, Bj = np.array(lat["airframe"]["A"]), np.array(lat["airframe"]["B"])
        check(lat["airframe"]["states"] == ["v_m_s", "p_rad_s", "r_rad_s", "phi_rad", "psi_rad", "y_m"],
              f"{model}: the lateral state names")
        check(close(A, Aj) and close(B, Bj),
              f"{model}: the lateral A and B rebuilt in the primed form equal the exported ones")
        ev = np.linalg.eigvals(Aj[:4, :4])
        pair = [l for l in ev if l.imag > 0]
        real = sorted([l.real for l in ev if l.imag == 0], key=abs, reverse=True)
        names = {m["name"]: m for m in lat["modes"]}
        check(sorted(names) == ["dutch-roll", "roll", "spiral"] and len(pair) == 1 and len(real) == 2,
              f"{model}: the lateral modes are roll, Dutch roll and spiral ({sorted(names)})")
        dr = names["dutch-roll"]
        check(abs(dr["wn_rad_s"] - abs(pair[0])) < 1e-9 and abs(dr["zeta"] + pair[0].real / abs(pair[0])) < 1e-9 and
              abs(names["roll"]["roots"][0]["re"] - real[0]) < 1e-9 and
              abs(names["spiral"]["roots"][0]["re"] - real[1]) < 1e-9,
              f"{model}: numpy's eigenvalues give the reported lateral modes (Dutch roll {dr['wn_rad_s']:.4f} rad/s "
              f"zeta {dr['zeta']:.4f}, roll {real[0]:.4f}, spiral {real[1]:.5f} 1/s)")
        lev = np.linalg.eigvals(np.array(lat["ground_loop"]["A"]))
        still = sum(1 for e in lev if abs(e) < 1e-6)
        check(still == 2 and all(e.real < 0 for e in lev if abs(e) >= 1e-6),
              f"{model}: the lateral loop the ground sees is stable but for two integrators, heading and "
              f"lateral position ({still} at 0)")
        zetas = sorted(-e.real / abs(e) for e in lev if e.imag > 0.3)
        check(zetas and zetas[0] > 0.3,
              f"{model}: the yaw damper damps the Dutch roll: every oscillatory root of the loop has zeta > 0.3 "
              f"({[round(z, 3) for z in zetas]}, airframe alone {dr['zeta']:.3f})")
    if model == "b747-cr2144-fc2":
        check("lateral" not in j, f"{model}: a longitudinal-only set reports no lateral axis")
        (wsp, zsp), (wp, zp) = theirs
        check((round(wsp, 3), round(zsp, 3), round(wp, 3), round(zp, 3)) == (0.882, 0.625, 0.134, 0.013),
              f"{model}: the published modes (0.882, 0.625; 0.134, 0.013), got "
              f"({wsp:.4f}, {zsp:.4f}; {wp:.4f}, {zp:.4f})")

paper = study("--model", "paper")
p = paper["parameters"]
ev = sorted(np.linalg.eigvals(np.array(paper["airframe"]["A"])).real)
check(np.allclose(ev, sorted([0.0, -1 / p["tau1_s"], -1 / p["tau2_s"]]), atol=1e-12),
      f"paper: the plant's poles are 0, -1/tau1, -1/tau2 ({ev})")
lat = paper["lateral"]
lev = sorted(np.linalg.eigvals(np.array(lat["ground_loop"]["A"])).real)
check(np.allclose(lev, sorted([0.0, 0.0, -1 / lat["parameters"]["roll_lag_s"]]), atol=1e-12),
      f"paper: the lateral counterpart's poles are 0, 0, -1/tau_phi ({lev})")
# The ground's loop over dispersed aircraft: with no dispersion every draw is
# the nominal one; with +-20 % no draw is better than nominal in both margins.
cfg = ["--set", "aircraft.model=b747-approach", "--set", "controller.k0_rad_per_m=0.004"]
r0 = study("--robustness", "8", "--dispersion", "0", *cfg)["robustness"]
gm0, pm0 = r0["nominal"]["open_loop"]["gain_margin_db"], r0["nominal"]["open_loop"]["phase_margin_deg"]
check(r0["stable_draws"] == 8 and r0["worst_gain_margin_db"] == gm0 and r0["worst_phase_margin_deg"] == pm0,
      f"robustness at dispersion 0: 8 draws, each the nominal loop (GM {gm0:.3f} dB, PM {pm0:.2f} deg)")
r = study("--robustness", "32", *cfg)["robustness"]
check(r["worst_gain_margin_db"] <= gm0 and r["worst_phase_margin_deg"] <= pm0 and r["stable_draws"] <= 32,
      f"robustness at +-20 %: {r['stable_draws']} of 32 stable, worst GM {r['worst_gain_margin_db']:.2f} dB, "
      f"PM {r['worst_phase_margin_deg']:.1f} deg, none above nominal")
campaign = subprocess.run([sys.argv[1], "montecarlo", "--runs", "2", "--set", "aircraft.model=b747-approach"],
                          capture_output=True, text=True)
check(campaign.returncode == 2 and 'air.wind = "calm" with montecarlo.headwind_mean_m_s' in campaign.stderr,
      f"an airframe's campaign in calm air refuses the headwind it would drop, naming both keys "
      f"(exit {campaign.returncode}: {campaign.stderr.strip()[-200:]})")
speed = subprocess.run([sys.argv[1], "montecarlo", "--runs", "2", "--set", "aircraft.model=b747-approach",
                        "--set", "air.wind=logarithmic", "--set", "approach.airspeed_m_s=70"],
                       capture_output=True, text=True)
check(speed.returncode == 2 and "approach.airspeed_m_s" in speed.stderr and "trim airspeed" in speed.stderr,
      f"an approach speed other than the airframe's trim is refused, naming it ({speed.stderr.strip()[-200:]})")
# The approach cost: a campaign per point, its optimum no dearer than its start.
a747 = ["--set", "aircraft.model=b747-approach", "--set", "air.wind=logarithmic", "--set",
        "controller.k0_rad_per_m=0.004", "--set", "controller.limit_enabled=true", "--set",
        "controller.limit_rad=0.17453292519943295", "--set", "controller.anti_windup=true"]
opt = subprocess.run([sys.argv[1], "optimize", *a747, "--method", "constrained", "--cost", "approach",
                      "--approach-runs", "8", "--vars", "k0", "--max-iterations", "15", "--min-gm", "5",
                      "--max-overshoot", "60", "--json", "-"], capture_output=True, text=True)
check(opt.returncode == 0, f"optimize --cost approach runs ({opt.stderr.strip()[-200:]})")
o = json.loads(opt.stdout)
check(o["approach_cost"]["runs"] == 8 and o["feasible"] and 0 < o["final_cost"] <= o["initial_cost"],
      f"the approach cost's optimum: {o['initial_cost']:.2f} -> {o['final_cost']:.2f} m^2 over 8 approaches, "
      f"K0 {o['optimum']['k0']:.5f}")
descent = subprocess.run([sys.argv[1], "optimize", *a747, "--cost", "approach", "--vars", "k0"],
                         capture_output=True, text=True)
check(descent.returncode == 2 and "--method constrained" in descent.stderr,
      f"the approach cost with the paper's descent is refused, naming the method ({descent.stderr.strip()})")
# The lateral loop: its figures, and its optimiser only on its own cost.
for cfg_args, name in (([], "paper"), (["--set", "aircraft.model=b747-approach"], "b747-approach")):
    lb = subprocess.run([sys.argv[1], "bode", "--axis", "lateral", "--method", "both", "--points", "40", *cfg_args,
                         "--json", "-"], capture_output=True, text=True)
    lj = json.loads(lb.stdout) if lb.returncode == 0 else {}
    check(lb.returncode == 0 and lj["axis"] == "lateral" and lj["exact"]["stable"] and
          lj["sweep_vs_exact_worst_relative_difference"] < 1e-3,
          f"{name}: bode --axis lateral: stable, the sweeps of the loop as it runs agree with the linearisation "
          f"({lj.get('sweep_vs_exact_worst_relative_difference', 'exit %d' % lb.returncode)})")
st = subprocess.run([sys.argv[1], "step", "--axis", "lateral", "--duration", "120"], capture_output=True, text=True)
sj = json.loads(st.stdout) if st.returncode == 0 else {}
check(st.returncode == 0 and sj["axis"] == "lateral" and sj["overshoot_pct"] <= 15.5 and
      abs(sj["steady_state_error_m"]) < 0.05,
      f"step --axis lateral: the default law's course step overshoots about the 15 % its optimum was bound to "
      f"(the shipped gains rounded) "
      f"({sj.get('overshoot_pct', 'exit %d' % st.returncode)} %, settling {sj.get('settling_time_s')} s)")
wrong = subprocess.run([sys.argv[1], "optimize", "--axis", "lateral", "--cost", "turbulence", "--method", "constrained"],
                       capture_output=True, text=True)
check(wrong.returncode == 2 and "--cost lateral" in wrong.stderr,
      f"optimize --axis lateral refuses the pitch axis's costs, naming its own ({wrong.stderr.strip()[-160:]})")
pitch_only = subprocess.run([sys.argv[1], "bode", "--axis", "lateral", "--set", "aircraft.model=b747-cr2144-fc2"],
                            capture_output=True, text=True)
check(pitch_only.returncode != 0 and "b747-cr2144-fc2" in pitch_only.stderr and "b747-approach" in pitch_only.stderr,
      f"a pitch-only data set's lateral axis is refused, naming it and the sets that have one "
      f"({pitch_only.stderr.strip()[-200:]})")
# Campaigns in both axes: without the lateral wave-off limit the paper
# counterpart's pitch figures are the pitch-only campaign's to every digit
# (the axes do not couple); with it (20 m) the approach still 20 m off in
# the window waves off on it; the 747's shipped lateral law lines up from a
# lock-on offset within AC 20-57A's 27 ft, the lateral cost's gentler law
# does not.
def campaign(*args):
    r = subprocess.run([sys.argv[1], "montecarlo", "--profile", "runway", "--json", "-", *args],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"montecarlo {' '.join(args)} runs ({r.stderr.strip()[-200:]})")
    return json.loads(r.stdout) if r.returncode == 0 else {}


SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
lat_draws = ["--set", "montecarlo.lateral_offset_sigma_m=30", "--set", "montecarlo.heading_error_sigma_rad=0.02"]
p0 = campaign("--runs", "400", "--seed", "3", *lat_draws, "--set", "montecarlo.crosswind_sigma_m_s=3")
p1 = campaign("--runs", "400", "--seed", "3", *lat_draws, "--set", "montecarlo.crosswind_sigma_m_s=3",
              "--set", "approach.lateral=true", "--set", "waveoff.max_lateral_error_m=0")
p2 = campaign("--runs", "400", "--seed", "3", *lat_draws, "--set", "montecarlo.crosswind_sigma_m_s=3",
              "--set", "approach.lateral=true")
check(p2 and p2["waveoffs_by_reason"]["lateral"] >= 1 and p2["landed"] + p2["waveoffs_by_reason"]["lateral"] == 400
      and p2["lateral_within"],
      f"paper, the lateral limit: {p2.get('waveoffs_by_reason', {}).get('lateral')} of 400 wave off on it, the "
      f"others land (lateral σ {p2.get('touchdown_lateral_m', {}).get('sigma', 0):.2f} m)")
check(p0 and p1 and p0["touchdown_point_m"] == p1["touchdown_point_m"] and p0["sink_rate_m_s"] == p1["sink_rate_m_s"]
      and p0["touchdown_lateral_m"]["sigma"] == 0 and p1["touchdown_lateral_m"]["count"] == p1["landed"] and
      p1["lateral_within"],
      f"paper: the lateral axis leaves the pitch figures as they were and lands within "
      f"{p1.get('limits', {}).get('lateral_limit_m', 0):.2f} m (sigma {p1.get('touchdown_lateral_m', {}).get('sigma', 0):.2f} m)")
b747 = ["--config", os.path.join(SOURCE_DIR, "deploy/config/b747-approach.toml"), "--set", "air.w20_m_s=7.716666666666667",
        "--set", "approach.lateral=true", *lat_draws, "--runs", "128", "--seed", "2"]
shipped = campaign(*b747)
soft = campaign(*b747, "--set", "lateral.k0_rad_per_m=0.000634745", "--set", "lateral.kp=0.194656",
                "--set", "lateral.kd_s=28.8919")
check(shipped and soft and shipped["lateral_within"] and not soft["lateral_within"],
      f"747: the shipped lateral law lines up within the limit (2 sigma "
      f"{shipped.get('touchdown_lateral_m', {}).get('high_2sigma', 0):.2f} m), the lateral cost's gentler one does "
      f"not ({soft.get('touchdown_lateral_m', {}).get('high_2sigma', 0):.2f} m)")
no_lat = subprocess.run([sys.argv[1], "optimize", "--axis", "lateral", "--cost", "approach", "--method", "constrained",
                         "--vars", "k0"], capture_output=True, text=True)
check(no_lat.returncode == 2 and "approach.lateral" in no_lat.stderr,
      f"the lateral axis's approach cost asks for approach.lateral ({no_lat.stderr.strip()[-160:]})")
unknown = subprocess.run([sys.argv[1], "summary", "--set", "aircraft.model=b52"], capture_output=True, text=True)
check(unknown.returncode == 2 and 'aircraft.model = "b52"' in unknown.stderr,
      f"an unknown aircraft.model is a configuration error naming it ({unknown.stderr.strip()})")
bad = subprocess.run([sys.argv[1], "aircraft", "--model", "b52"], capture_output=True, text=True)
check(bad.returncode == 2 and "b52" in bad.stderr and "b747-approach" in bad.stderr,
      f"an unknown model exits 2 naming it and the known ones ({bad.stderr.strip()})")

finish()
