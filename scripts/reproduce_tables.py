#!/usr/bin/python3
"""The README's study tables, printed from the study results (scripts/reproduce.sh --readme).

    /usr/bin/python3 scripts/reproduce_tables.py apps/studies/results [RUNS]

RUNS: a folder with the thesis table's runs (setpoint, circle, eight, gust1..3: the metrics.json
of `quadsim run` as scripts/reproduce.sh flies them); their quadsim column is printed as
"cell: " lines, which must appear in README.md's table as cells.

Each table is computed from the shipped results files named above it, with the formatting
README.md uses; `scripts/reproduce.sh --check` fails when a printed table row is not in
README.md verbatim (a stale number there), and regenerating the results then re-running this
prints the rows to paste.
"""
import csv
import os
import sys

import json

res = sys.argv[1] if len(sys.argv) > 1 else "apps/studies/results"
runs_dir = sys.argv[2] if len(sys.argv) > 2 else None


def rows(name):
    with open(os.path.join(res, name), newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def pct(d):
    """A signed difference in per cent as README writes it: +0.1, 0.0, \u22121.1."""
    s = f"{d:+.1f}"
    if s in ("+0.0", "-0.0"):
        return "0.0"
    return s.replace("-", "\u2212")


def rates_tables():
    runs = rows("rates/rates_runs.csv")
    labels = []
    for r in runs:
        if r["controller"] not in labels:
            labels.append(r["controller"])
    rates = []
    for r in runs:
        if r["control_rate"] not in rates:
            rates.append(r["control_rate"])
    print("<!-- quadsim sweep apps/studies/rates/rates.yaml: results/rates/rates_runs.csv -->")
    for sensor, title in (("perfect", "true state"), ("mocap_imu", "mocap_imu sensor")):
        print(f"| {title} | " + " | ".join(f"{c} Hz" for c in rates) + " |")
        print("|---" * (len(rates) + 1) + "|")
        for label in labels:
            cells = []
            for c in rates:
                r = next(x for x in runs if x["controller"] == label and x["control_rate"] == c
                         and x["sensors"] == sensor)
                if r["status"] == "ok":
                    cells.append(f"{float(r['iae_total']):.3f} / "
                                 f"{float(r['chattering_tau_phi']):.1f}")
                else:
                    cells.append(f"{r['status']} {float(r['status_time']):.2f} s")
            print(f"| {label} | " + " | ".join(cells) + " |")
        print()


def rates_montecarlo():
    print("<!-- quadsim sweep apps/studies/rates/montecarlo.yaml: results/rates/montecarlo.csv -->")
    print("| law | flights ok | IAE total median (p5\u2013p95) of those | "
          "\u03c4\u03c6 chattering mean [N\u00b7m/s] |")
    print("|---|---|---|---|")
    for r in rows("rates/montecarlo.csv"):
        ch = float(r["chattering_tau_phi_mean"])
        print(f"| {r['controller']} | {round(100 * float(r['ok_fraction']))} % | "
              f"{float(r['iae_total_median']):.3f} ({float(r['iae_total_p5']):.3f}\u2013"
              f"{float(r['iae_total_p95']):.3f}) | {ch:.2f} |" if ch < 1 else
              f"| {r['controller']} | {round(100 * float(r['ok_fraction']))} % | "
              f"{float(r['iae_total_median']):.3f} ({float(r['iae_total_p5']):.3f}\u2013"
              f"{float(r['iae_total_p95']):.3f}) | {ch:.1f} |")
    print()


def estimators_table():
    """Issue 22 item 5: the rates study's laws on raw sensors through the EKF, beside the true
    state (results/rates/estimators*.csv: the four jobs of scripts/reproduce.sh)."""
    cells, runs = [], []
    for name in ("estimators", "estimators_sta", "estimators_truth", "estimators_sta_truth"):
        cells += rows(f"rates/{name}.csv")
        runs += rows(f"rates/{name}_runs.csv")
    laws = ["BSMC", "SMC", "BSC", "sta", "BSMC hand-set", "SMC hand-set", "BSC hand-set"]
    names = {"sta": "STA (untuned defaults)"}
    rigs = (("perfect", "true state"), ("pose_imu", "pose_imu + ekf"), ("gnss_imu", "gnss_imu + ekf"))
    rates = ["1000", "500", "250", "100"]
    print("<!-- quadsim sweep apps/studies/rates/estimators.yaml (and its --set for the true state "
          "and the STA, scripts/reproduce.sh --list): results/rates/estimators*.csv -->")
    print("| law, rig | " + " | ".join(f"{c} Hz" for c in rates) + " |")
    print("|---" * (len(rates) + 1) + "|")
    for law in laws:
        for sensor, rig in rigs:
            out = []
            for c in rates:
                cell = next(x for x in cells if x["controller"] == law
                            and x["control_rate"] == c and x["sensors"] == sensor)
                flown = [x for x in runs if x["controller"] == law
                         and x["control_rate"] == c and x["sensors"] == sensor]
                failed = [x for x in flown if x["status"] != "ok"]
                status = failed[0]["status"] if failed and all(
                    x["status"] == failed[0]["status"] for x in failed) else "failed"
                if sensor == "perfect":  # one flight: the seed moves nothing on the true state
                    r = flown[0]
                    out.append(f"ok, {float(r['iae_total']):.3f}" if r["status"] == "ok" else
                               f"{r['status']} at {float(r['status_time']):.2f} s")
                elif int(cell["ok"]) == 0:
                    t = sorted(float(x["status_time"]) for x in failed)
                    n = len(t)
                    med = t[n // 2] if n % 2 else (t[n // 2 - 1] + t[n // 2]) / 2
                    out.append(f"0 % ({status}, median t = {med:.2f} s)")
                else:
                    out.append(f"{round(100 * float(cell['ok_fraction']))} %, "
                               f"{float(cell['iae_total_median']):.3f} "
                               f"({float(cell['iae_total_p95']):.3f})")
            print(f"| {names.get(law, law)}, {rig} | " + " | ".join(out) + " |")
    print()


def held_fmt(v):
    """3 significant digits (717, 307), 2 below 1 (0.046)."""
    return f"{v:.3g}" if v >= 1 else f"{v:.2g}"


def compare_table():
    runs = {r["controller"]: r for r in rows("compare.csv")}
    names = {"BSMC": "BSMC (thesis Table 5-2)", "SMC": "SMC (hand-set)", "BSC": "BSC (hand-set)"}
    print("<!-- quadsim compare: results/compare.csv (the STA row: quadsim compare --law "
          "build/apps/laws/super_twisting/libquadsim_sta.so) -->")
    print("| law | IAE X | IAE Y | IAE Z | IAE \u03c6 | IAE \u03b8 | IAE \u03c8 | IAE total | "
          "thesis total | \u03c4\u03c6 chattering, held [N\u00b7m/s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for key, name in names.items():
        r, thesis, held = runs[key], runs["thesis " + key.lower()], runs[key + " (hold)"]
        iae = " | ".join(f"{float(r['iae_' + c]):.4f}"
                         for c in ("x", "y", "z", "phi", "theta", "psi"))
        print(f"| {name} | {iae} | {float(r['iae_total']):.3f} | "
              f"{float(thesis['iae_total']):.3f} | {held_fmt(float(held['chattering_tau_phi']))} |")
    print()


def mass_row():
    thesis = {0.5: 1.9333, 10: 2.3905, 15: 3.3416, 18: 6.7203}
    runs = {float(r["mass"]): float(r["iae_z"]) for r in rows("mass_runs.csv")}
    ours = [runs[m] for m in thesis]
    print("<!-- quadsim sweep apps/studies/mass.yaml: results/mass_runs.csv -->")
    print("| circle, Table 5-3 | Z IAE at 0.5 / 10 / 15 / 18 kg | "
          + " / ".join(f"{v:.4f}" for v in ours) + " | "
          + " / ".join(f"{v:.4f}" for v in thesis.values()) + " | "
          + " / ".join(pct(100 * (o / t - 1)) for o, t in zip(ours, thesis.values())) + " % |")
    print()


def thesis_cells():
    def m(name):
        with open(os.path.join(runs_dir, name, "metrics.json"), encoding="utf-8") as f:
            return json.load(f)
    print("<!-- the thesis table's quadsim column: quadsim run (scripts/reproduce.sh) -->")
    sp = m("setpoint")
    iae = lambda j, cs, f=".4f": " / ".join(format(j["iae"][c], f) for c in cs)
    print("cell: " + iae(sp, "xyz"))
    print("cell: " + " / ".join(f"{sp['rise_time'][c]:.3f}" for c in "xyz"))
    print("cell: " + " / ".join(f"{sp['settling_time'][c]:.3f}" for c in "xyz"))
    print(f"cell: {sp['overshoot']['z']:.4f} m")
    print("cell: " + iae(m("circle"), "xyz"))
    print("cell: " + iae(m("eight"), "xz"))
    print("cell: " + " / ".join(f"{m(g)['iae']['x']:.4f}" for g in ("gust1", "gust2", "gust3")))
    print("cell: " + " / ".join(f"{m(g)['iae']['z']:.4f}" for g in ("gust1", "gust2", "gust3")))
    print()


rates_tables()
rates_montecarlo()
estimators_table()
compare_table()
mass_row()
if runs_dir:
    thesis_cells()
