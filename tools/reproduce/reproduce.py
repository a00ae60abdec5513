#!/usr/bin/env python3
"""Reproduce the paper's results with one command: every figure (PNG and SVG,
through gnuplot) and a report that sets our numbers beside the paper's and
says where they cannot agree.

usage: reproduce.py --study PATH/als-study --out DIR

All numbers come from als-study (libals); this script only orchestrates,
plots and writes the report.
"""
import argparse
import csv
import json
import os
import subprocess
import sys


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"reproduce: {' '.join(cmd)} failed:\n{r.stderr}")
    return r.stdout


def progress(msg):
    print(f"reproduce: {msg}", file=sys.stderr, flush=True)


def gnuplot(out, name, title, body):
    """Renders one figure as PNG and SVG."""
    for term, ext in (("pngcairo size 1000,650 font 'Sans,10'", "png"), ("svg size 1000,650 font 'Sans,10'", "svg")):
        script = (f"set terminal {term} noenhanced\nset output '{out}/{name}.{ext}'\nset title \"{title}\"\n"
                  f"set grid\n{body}\n")
        r = subprocess.run(["gnuplot"], input=script, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"reproduce: gnuplot failed for {name}:\n{r.stderr}\n{script}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--study", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    S = a.study
    d = lambda n: os.path.join(out, n)

    progress("frequency response (Table 1, Figures 5-6)")
    bode = {}
    for tag, extra in (("regular", []), ("filter", ["--noise-filter"])):
        run([S, "bode", *extra, "--csv", d(f"bode-{tag}.csv"), "--json", d(f"bode-{tag}.json")])
        bode[tag] = json.load(open(d(f"bode-{tag}.json")))
    for tag, fig in (("regular", "5"), ("filter", "6")):
        e = bode[tag]["exact"]
        ol, cl = e["open_loop"], e["closed_loop_reading"]
        gnuplot(out, f"figure{fig}-bode-{tag}",
                f"Figure {fig}: closed-loop Bode, {'with' if tag == 'filter' else 'without'} the noise filter",
                f"""set datafile separator ','
set logscale x
set multiplot layout 2,1
set ylabel '|T| [dB]'
set arrow 1 from {cl['peak_rad_s']},graph 0 to {cl['peak_rad_s']},graph 1 nohead dt 2
set arrow 2 from {cl['bandwidth_rad_s']},graph 0 to {cl['bandwidth_rad_s']},graph 1 nohead dt 3
set label 1 sprintf('peak %.2f dB', {cl['peak_db']}) at {cl['peak_rad_s']},graph 0.9 offset 1,0
set label 2 sprintf('bandwidth %.3f rad/s', {cl['bandwidth_rad_s']}) at {cl['bandwidth_rad_s']},graph 0.75 offset 1,0
plot '{d(f"bode-{tag}.csv")}' skip 1 using 1:2 with lines lw 2 title 'exact C (zI - A)^-1 B', \\
     '' skip 1 every 8 using 1:6 with points pt 6 title 'sinusoid sweeps'
unset arrow; unset label
set xlabel 'frequency [rad/s]'
set ylabel 'phase [deg]'
set arrow 3 from {cl['phase_crossover_rad_s'] if 'phase_crossover_rad_s' in cl else ol['phase_crossover_rad_s']},graph 0 to {ol['phase_crossover_rad_s']},graph 1 nohead dt 2
set label 3 sprintf('closed-loop GM %.2f dB, PM %.1f deg; open-loop GM %.2f dB, PM %.1f deg', {cl['gain_margin_db']}, {cl['phase_margin_deg']}, {ol['gain_margin_db']}, {ol['phase_margin_deg']}) at graph 0.02,graph 0.1
plot '{d(f"bode-{tag}.csv")}' skip 1 using 1:3 with lines lw 2 title 'exact', '' skip 1 every 8 using 1:7 with points pt 6 title 'sweeps'
unset multiplot""")

    progress("optimisation (Tables 3-5) and the Pareto front")
    opt = {}
    for name, args in (("turbulence-filter", ["--cost", "turbulence", "--noise-filter", "--max-iterations", "400"]),
                       ("step-filter", ["--cost", "step", "--noise-filter", "--max-iterations", "400"]),
                       ("step-regular", ["--cost", "step", "--max-iterations", "400"]),
                       ("turbulence-filter-nlopt", ["--cost", "turbulence", "--noise-filter", "--method", "nlopt"])):
        run([S, "optimize", *args, "--json", d(f"optimize-{name}.json")])
        opt[name] = json.load(open(d(f"optimize-{name}.json")))
    run([S, "pareto", "--noise-filter", "--points", "11", "--csv", d("pareto.csv")])
    gnuplot(out, "pareto", "Pareto front of the combined cost (noise filter, constrained), w = 0..1",
            f"""set datafile separator ','
set xlabel 'J_turb, eq 12 [m^2 s]'
set ylabel 'J_step, eq 13 [m^2 s]'
plot '{d("pareto.csv")}' skip 1 using 2:3 with linespoints pt 7 title 'constrained optimum per weight', \\
     '' skip 1 using 2:3:(sprintf('w=%.1f', $1)) with labels offset 2,0.5 notitle""")

    progress("time responses (Figures 7, 9-11, 14, 15)")
    def sim(name, scenario, *extra):
        run([S, "simulate", "--scenario", scenario, "--duration", "60", "--csv", d(f"{name}.csv"), *extra])
    tf = opt["turbulence-filter"]["optimum"]
    sf = opt["step-filter"]["optimum"]
    sim("turbulence-regular", "turbulence")
    sim("turbulence-filter", "turbulence", "--noise-filter")
    sim("turbulence-filter-optimal", "turbulence", "--noise-filter", "--set", f"controller.kd_s={tf['kd']}",
        "--set", f"controller.ki_s={tf['ki']}")
    sim("noise-regular", "turbulence", "--turbulence", "off")
    sim("noise-filter", "turbulence", "--turbulence", "off", "--noise-filter")
    sim("step-filter", "step", "--noise-filter")
    sim("step-filter-optimal", "step", "--noise-filter", "--set", f"controller.kd_s={sf['kd']}",
        "--set", f"controller.ki_s={sf['ki']}")
    cols = "set datafile separator ','\nset xlabel 'time [s]'\n"
    for fig, name, what in (("7", "turbulence-regular", "without the noise filter"),
                            ("11", "turbulence-filter", "with the noise filter"),
                            ("14", "turbulence-filter-optimal", "with the noise filter, turbulence-optimal KD, KI")):
        gnuplot(out, f"figure{fig}-{name}", f"Figure {fig}: turbulence response {what}",
                cols + f"set ylabel 'altitude, error [m]'\nplot '{d(name + '.csv')}' skip 1 using 1:3 with lines lw 2 "
                f"title 'altitude z', '' skip 1 using 1:6 with lines title 'error e'")
    gnuplot(out, "figures9-10-control-noise", "Figures 9-10: radar noise in the pitch command, without and with the filter",
            cols + f"set ylabel 'pitch command [rad], noise [m]'\nplot '{d('noise-regular.csv')}' skip 1 using 1:12 "
            f"with lines lc rgb 'gray' title 'radar noise [m]', '' skip 1 using 1:10 with lines lw 2 title "
            f"'command, no filter (Fig 9)', '{d('noise-filter.csv')}' skip 1 using 1:10 with lines lw 2 title "
            f"'command, with filter (Fig 10)'")
    gnuplot(out, "figure15-step", "Figure 15: step response with the noise filter, original vs optimal gains",
            cols + f"set ylabel 'altitude [m]'\nplot '{d('step-filter.csv')}' skip 1 using 1:3 with lines lw 2 title "
            f"'original KD 1, KI 15', '{d('step-filter-optimal.csv')}' skip 1 using 1:3 with lines lw 2 title "
            f"sprintf('step-optimal KD %.2f, KI %.1f', {sf['kd']}, {sf['ki']})")

    progress("surfaces (Figures 12-13), both cores")
    run([S, "surface", "--noise-filter", "--csv", d("figure12.csv")])
    run([S, "surface", "--noise-filter", "--x", "alpha:0.1:1.5:29", "--y", "beta:0.01:0.15:29", "--csv", d("figure13.csv")])
    for fig, xl, yl in (("12", "KI [s]", "KD [s]"), ("13", "alpha [-]", "beta [-]")):
        gnuplot(out, f"figure{fig}-surface", f"Figure {fig}: turbulence cost J_turb (eq 12) over {xl} x {yl}, noise filter; x = unstable",
                f"""set datafile separator ','
set datafile missing ''
set xlabel '{xl}'
set ylabel '{yl}'
set cblabel 'J_turb [m^2 s]'
set logscale cb
set view map
plot '{d(f"figure{fig}.csv")}' skip 1 using 1:2:($4 == 1 ? $5 : 1/0) with points pt 5 ps 1.6 palette notitle, \\
     '' skip 1 using 1:($3 == 1 && $4 == 0 ? $2 : 1/0) with points pt 2 lc rgb 'red' title 'unstable', \\
     '' skip 1 using 1:($3 == 0 ? $2 : 1/0) with points pt 1 lc rgb 'black' title 'refused (KI = 0)'""")

    progress("calibration to Table 1")
    run([S, "calibrate", "--vars", "k0,kp,omega_c,alpha,beta", "--max-evaluations", "2000",
         "--target", "cl_gain_margin_db=4.2", "--target", "cl_phase_margin_deg=40",
         "--target", "bandwidth_rad_s=1.1", "--target", "peak_db=2.5", "--json", d("calibration-table1.json")])
    cal = json.load(open(d("calibration-table1.json")))

    progress("Tables 4-5: the paper's eight gain cases")
    cases = [(1, 1.0, 15.0, "very poor", "good"), (2, 9.24, 0.91, "very good", "very poor"),
             (3, 1.32, 29.52, "very poor", "very good"), (4, 4.0, 21.0, "good", "good"),
             (5, 2.0, 5.0, "poor", "very poor"), (6, 8.0, 25.0, "good", "poor"),
             (7, 3.0, 10.0, "good", "good"), (8, 7.0, 10.0, "good", "poor")]
    case_costs = []
    for c, kd, ki, pt, ps in cases:
        j = json.loads(run([S, "cost", "--cost", "turbulence", "--noise-filter", "--set", f"controller.kd_s={kd}",
                            "--set", f"controller.ki_s={ki}"]))
        case_costs.append((c, kd, ki, pt, ps, j["stable"], j["turbulence_cost_m2s"], j["step_cost_m2s"]))

    progress("report")
    run([S, "summary", "--json", d("summary.json")])
    sm = json.load(open(d("summary.json")))
    br, bf = bode["regular"]["exact"], bode["filter"]["exact"]
    r = []
    r.append("# Roemer (1990) reproduced\n")
    r.append("Generated by `tools/reproduce/reproduce.py` from `als-study` (libals). Every number below is computed "
             "here; the paper's are quoted from its text. model.md explains the readings.\n")
    def diff(paper, ours, fmt):
        """ours − paper, and relative to the paper"""
        if paper is None:
            return "—"
        d_ = ours - paper
        return f"{d_:+{fmt}} ({100 * d_ / paper:+.0f} %)" if paper else f"{d_:+{fmt}}"
    why_t1 = ("default set: model.md's, chosen to keep Tables 4–5 stable; it does not meet Table 1 "
              "(calibrated set below meets it)")
    r.append("## Table 1: closed-loop Bode figures\n")
    r.append("| figure | loop | paper | ours | ours − paper | why they differ |\n|---|---|---|---|---|---|")
    cl = lambda b, k: b["closed_loop_reading"][k]
    for name, key, unit, fmt, pr, pf in (("gain margin (closed-loop reading)", "gain_margin_db", "dB", ".2f", 4.2, 4.3),
                                         ("phase margin (closed-loop reading)", "phase_margin_deg", "°", ".1f", 40.0, None),
                                         ("bandwidth (−3 dB)", "bandwidth_rad_s", "rad/s", ".3f", 1.1, 1.2),
                                         ("maximum gain", "peak_db", "dB", ".2f", 2.5, 3.0)):
        for loop, b, pv in (("regular", br, pr), ("filter", bf, pf)):
            paper_txt = "4?° (OCR: second digit lost)" if pv is None else f"{pv:g} {unit}"
            r.append(f"| {name} | {loop} | {paper_txt} | {cl(b, key):{fmt}} {unit} | {diff(pv, cl(b, key), fmt)} | {why_t1} |")
    r.append(f"| open-loop GM / PM | regular | — | {br['open_loop']['gain_margin_db']:.2f} dB / {br['open_loop']['phase_margin_deg']:.1f}° | — | the paper gives only the closed-loop reading |")
    r.append(f"| open-loop GM / PM | filter | — | {bf['open_loop']['gain_margin_db']:.2f} dB / {bf['open_loop']['phase_margin_deg']:.1f}° | — | the paper gives only the closed-loop reading |\n")
    r.append("The default parameter set is model.md's (fitted so every gain pair of Tables 4–5 stays stable); it does "
             "not meet Table 1. `als-study calibrate` finds a set that meets all four regular-loop numbers (see the "
             "README), and model.md shows why Table 1 cannot be four open-loop and closed-loop figures of one loop.\n")
    r.append("Calibrated to Table 1's regular column (`als-study calibrate`, fitting "
             + ", ".join(f"{k} = {v:.4g}" for k, v in cal["fitted"].items()) + f"; {cal['status']}, "
             f"{cal['evaluations']} evaluations):\n")
    r.append("| figure | target (paper) | achieved | achieved − target |\n|---|---|---|---|")
    for t in cal["targets"]:
        r.append(f"| {t['figure']} | {t['target']:g} | {t['achieved']:.4f} | {t['achieved'] - t['target']:+.1e} |")
    r.append("")
    rs, fs = sm["regular"]["step"], sm["noise_filter"]["step"]
    why_t2 = "a type-2 loop with Table 1's bandwidth must overshoot far more than 5–8 % (model.md)"
    r.append("## Table 2: step response\n")
    r.append("| figure | loop | paper | ours | ours − paper | why they differ |\n|---|---|---|---|---|---|")
    for name, key, unit, fmt, pr, pf, why in (
            ("overshoot", "overshoot_pct", "%", ".1f", 5.0, 8.0, why_t2),
            ("rise time, 0–100 %", "rise_0_100_s", "s", ".2f", 5.0, 5.0,
             "the paper does not say which rise time; 0–100 % is the closest reading"),
            ("rise time, 10–90 %", "rise_10_90_s", "s", ".2f", None, None, "not in the paper"),
            ("time to peak", "time_to_peak_s", "s", ".2f", None, None, "not in the paper"),
            ("settling (±5 %)", "settling_5pct_s", "s", ".2f", 20.0, 25.0,
             "the same loop as the overshoot row: one loop cannot meet Tables 1 and 2 together (model.md)")):
        for loop, st, pv in (("regular", rs, pr), ("filter", fs, pf)):
            paper_txt = "—" if pv is None else f"{pv:g} {unit}"
            r.append(f"| {name} | {loop} | {paper_txt} | {st[key]:{fmt}} {unit} | {diff(pv, st[key], fmt)} | {why} |")
    r.append("")
    r.append("A type-2 loop must overshoot (model.md): 5 % overshoot with a 5 s rise and a 1.1 rad/s bandwidth "
             "describe different loops, so Table 2 is not reproducible together with Table 1.\n")
    r.append("## Turbulence costs (eq 12)\n")
    ratio = sm["turbulence_cost_ratio_filter_over_regular"]
    t = opt["turbulence-filter"]
    n = opt["turbulence-filter-nlopt"]
    r.append(f"- The filter raises the turbulence response: J_turb filter / regular = {ratio:.2f} (paper: \"almost a factor of 2\").")
    r.append(f"- Steepest descent of J_turb over KD, KI with the filter: {t['initial_cost']:.4g} → {t['final_cost']:.4g} m²·s, "
             f"ratio {t['ratio']:.3f} (paper: 401.4 → 210.7, 0.525; ours − paper {t['ratio'] - 210.7 / 401.4:+.3f}), at KD = {t['optimum']['kd']:.2f} s, KI = {t['optimum']['ki']:.2f} s "
             f"(paper, Table 4 case 2: KD 9.24, KI 0.91); stop: {t['stop_reason']}. Absolute costs depend on disturbance "
             "magnitudes the paper does not give: compare ratios.")
    r.append(f"- The same with margins kept (NLopt, GM ≥ 6 dB, PM ≥ 30°, overshoot ≤ 40 %): ratio {n['ratio']:.3f} at "
             f"KD = {n['optimum']['kd']:.2f} s, KI = {n['optimum']['ki']:.2f} s, overshoot {n['overshoot_pct']:.1f} %.\n")
    r.append("## Table 3: step-optimal gains (eq 13)\n")
    sr, sfo = opt["step-regular"], opt["step-filter"]
    r.append("| gain | loop | paper | ours (steepest descent) | ours − paper | stop |\n|---|---|---|---|---|---|")
    for loop, o, pkd, pki in (("regular", sr, 1.45, None), ("filter", sfo, 1.32, 29.52)):
        r.append(f"| KD | {loop} | {pkd:g} s | {o['optimum']['kd']:.2f} s | {diff(pkd, o['optimum']['kd'], '.2f')} | {o['stop_reason']} |")
        paper_ki = "16.?5 s (OCR: a digit lost)" if pki is None else f"{pki:g} s"
        r.append(f"| KI | {loop} | {paper_ki} | {o['optimum']['ki']:.1f} s | {diff(pki, o['optimum']['ki'], '.1f')} | {o['stop_reason']} |")
    r.append("")
    r.append("The step cost keeps falling as KI grows (model.md), so where a descent stops is set by its step rule "
             f"and stopping rule: ours is in `optimize-step-*.json` (\"rule\").\n")
    r.append("## Tables 4–5: the paper's gain cases (noise filter)\n")
    r.append("Each case's KD, KI evaluated here; rank 1 = lowest cost of the eight. The paper grades each "
             "case in words only.\n")
    by_t = sorted(case_costs, key=lambda x: x[6])
    by_s = sorted(case_costs, key=lambda x: x[7])
    r.append("| case | KD [s] | KI [s] | paper: turbulence | J_turb [m²·s] (rank) | paper: step | J_step [m²·s] (rank) |")
    r.append("|---|---|---|---|---|---|---|")
    for c in case_costs:
        rt = by_t.index(c) + 1
        rs_ = by_s.index(c) + 1
        st = "" if c[5] else " (unstable)"
        r.append(f"| {c[0]} | {c[1]:g} | {c[2]:g} | {c[3]} | {c[6]:.4f} ({rt}){st} | {c[4]} | {c[7]:.4f} ({rs_}) |")
    grade = {"very good": 1, "good": 2, "poor": 3, "very poor": 4}
    def agree(col_word, col_cost):
        pairs = ok = 0
        for a in case_costs:
            for b in case_costs:
                if grade[a[col_word]] < grade[b[col_word]]:
                    pairs += 1
                    ok += a[col_cost] < b[col_cost]
        return ok, pairs
    at, pt_ = agree(3, 6)
    as_, ps_ = agree(4, 7)
    r.append(f"\nOf the pairs of cases the paper grades differently, our costs order {at} of {pt_} the same way "
             f"for turbulence and {as_} of {ps_} for the step. The paper's grades come from its own disturbances "
             "and horizon, which it does not give.\n")
    r.append("## Figures\n")
    for f in sorted(os.listdir(out)):
        if f.endswith(".png"):
            r.append(f"- `{f}` (and `.svg`)")
    open(d("reproduction.md"), "w").write("\n".join(r) + "\n")
    progress(f"done: {d('reproduction.md')}")


if __name__ == "__main__":
    main()
