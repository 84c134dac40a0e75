#!/usr/bin/python3
"""Plots a sweep folder's results (teleprog sweep plot DIR; docs/experiments.md).

Reads DIR/results.csv (one row per run, tools/sweep/results.h) and DIR/marks.csv, draws the
figures named by --plots (PNG and SVG) into --figures (default DIR/plots) and writes tables.md
there with the measured times beside the seed's formulas. The theory is always drawn from what the
runs measured (t, the mean time of an elementary motion, and n, the motions per error), never
from nominal values; every figure says so.

  fig1    seed Figure 1 analogue: move-and-wait, total vs task time per delay tau, Eq. 1
  fig3    seed Figure 3 analogue: teleprogramming at one tau, total vs task time per n, Eq. 3
  ratio   T_total / T_task vs tau for both policies on every scenario, with the marked links
  worked  the seed's worked example: measured vs formula, both policies

Needs python3-matplotlib (Debian). Usage: plot_sweep.py DIR --plots fig1,fig3 [--figures OUT]
"""
import argparse
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

THEORY_NOTE = "lines: the seed's formula from the runs' measured t and n; points: measured"


def number(row, key):
    try:
        return float(row[key])
    except (KeyError, ValueError):
        return None


def ok_rows(rows):
    return [r for r in rows if r["status"] == "ok" and number(r, "task_time_s") and number(r, "T_task_s")]


def tau_of(row):
    return number(row, "one_way_delay_s") or 0.0


def short_name(row):
    s = row["grid_scenario"]
    if s.startswith("generated:"):
        return s.split("motions=")[1].split(",")[0] + " motions"
    return os.path.splitext(os.path.basename(s.split("+")[0]))[0]


def pooled(rows):
    """The t and n of a group of runs: t = sum(T_task) / sum(N), n = sum(N) / sum(N / n).

    The runs' own mean of t or n would weigh a 30-motion run like a 240-motion one, and n of a
    run without errors is its N (its end counts as the one intervention), so a plain mean of n
    over runs of different lengths means nothing."""
    N = [number(r, "T_task_s") / number(r, "t_s") for r in rows]
    t = sum(number(r, "T_task_s") for r in rows) / sum(N)
    n = sum(N) / sum(k / number(r, "n") for k, r in zip(N, rows))
    return t, n


def save(fig, out, name):
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=120)
    plt.close(fig)


def eq1(tau, t, T_task):
    return (1 + 2 * tau / t) * T_task


def eq3(tau, t, n, T_task):
    return (1 + 2 * tau / (n * t)) * T_task


def table(title, header, lines):
    text = f"### {title}\n\n| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n"
    for line in lines:
        text += "| " + " | ".join(line) + " |\n"
    return text + "\n"


def off(measured, predicted):
    return f"{100 * (measured - predicted) / predicted:+.1f} %" if predicted else "n/a"


def fig1(rows, out):
    rows = [r for r in ok_rows(rows) if r["grid_policy"] == "move-and-wait"]
    groups = defaultdict(list)
    for r in rows:
        groups[tau_of(r)].append(r)
    fig, ax = plt.subplots(figsize=(7, 5))
    lines = []
    for tau in sorted(groups):
        g = sorted(groups[tau], key=lambda r: number(r, "T_task_s"))
        t, _ = pooled(g)
        xs = [number(r, "T_task_s") / 60 for r in g]
        pts = ax.plot(xs, [number(r, "task_time_s") / 60 for r in g], "o")[0]
        top = max(xs) * 1.05
        ax.plot([0, top], [0, eq1(tau, t, top)], "-", color=pts.get_color(),
                label=f"τ = {tau:g} s (Eq. 1, measured t = {t:.3f} s)")
        for r in g:
            pred = eq1(tau, number(r, "t_s"), number(r, "T_task_s"))
            lines.append([f"{tau:g}", short_name(r), f"{number(r, 'T_task_s'):.1f}", f"{number(r, 't_s'):.3f}",
                          f"{number(r, 'task_time_s'):.1f}", f"{pred:.1f}", off(number(r, "task_time_s"), pred)])
    ax.set_xlabel("task time T_task = N t [min]")
    ax.set_ylabel("total time T_total [min]")
    ax.set_title("Figure 1 analogue: move-and-wait, t ≈ 1 s\n" + THEORY_NOTE, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, out, "fig1")
    return table("Figure 1: move-and-wait, measured vs Eq. 1",
                 ["τ [s]", "task", "T_task [s]", "t [s]", "measured [s]", "Eq. 1 [s]", "off"], lines)


def fig3(rows, out):
    rows = ok_rows(rows)
    tp = [r for r in rows if r["grid_policy"] == "teleprogramming"]
    mw = [r for r in rows if r["grid_policy"] == "move-and-wait"]
    groups = defaultdict(list)
    for r in tp:
        groups[r["grid_fault_n"] or "none"].append(r)
    fig, ax = plt.subplots(figsize=(7, 5))
    lines = []
    for key in sorted(groups, key=lambda k: float(k) if k != "none" else 1e9):
        g = sorted(groups[key], key=lambda r: number(r, "T_task_s"))
        tau = tau_of(g[0])
        t, n = pooled(g)
        xs = [number(r, "T_task_s") / 60 for r in g]
        pts = ax.plot(xs, [number(r, "task_time_s") / 60 for r in g], "o")[0]
        ax.plot(xs, [eq3(tau, number(r, "t_s"), number(r, "n"), number(r, "T_task_s")) / 60 for r in g], "_",
                ms=12, color=pts.get_color())
        top = max(xs) * 1.05
        ax.plot([0, top], [0, eq3(tau, t, n, top)], "-", color=pts.get_color(),
                label=f"injected n = {key}: Eq. 3, measured n = {n:.1f}, t = {t:.3f} s (pooled)")
        for r in g:
            pred = eq3(tau, number(r, "t_s"), number(r, "n"), number(r, "T_task_s"))
            lines.append([key, short_name(r), f"{number(r, 'T_task_s'):.1f}", f"{number(r, 'n'):.2f}",
                          r["errors_detected"], f"{number(r, 'task_time_s'):.1f}", f"{pred:.1f}",
                          off(number(r, "task_time_s"), pred)])
    if mw:
        g = sorted(mw, key=lambda r: number(r, "T_task_s"))
        ax.plot([number(r, "T_task_s") / 60 for r in g], [number(r, "task_time_s") / 60 for r in g], "kx",
                label="move-and-wait (measured)")
    ax.set_xlabel("task time T_task = N t [min]")
    ax.set_ylabel("total time T_total [min]")
    taus = sorted({tau_of(r) for r in tp})
    ax.set_title(f"Figure 3 analogue: teleprogramming, τ = {', '.join(f'{x:g}' for x in taus)} s, t ≈ 1 s\n"
                 + THEORY_NOTE + "\n(dashes: Eq. 3 from each run's own t and n)", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, out, "fig3")
    return table("Figure 3: teleprogramming, measured vs Eq. 3",
                 ["injected n", "task", "T_task [s]", "measured n", "errors", "measured [s]", "Eq. 3 [s]", "off"], lines)


def read_marks(folder):
    path = os.path.join(folder, "marks.csv")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [(r["label"], float(r["tau_s"])) for r in csv.DictReader(f)]


def ratio_panel(ax, name, rows, marks, lines):
    for policy, style in (("move-and-wait", "s"), ("teleprogramming", "o")):
        g = sorted([r for r in rows if r["grid_policy"] == policy], key=tau_of)
        if not g:
            continue
        taus = [tau_of(r) for r in g]
        ratio = [number(r, "task_time_s") / number(r, "T_task_s") for r in g]
        pts = ax.plot(taus, ratio, style, label=f"{policy} (measured)")[0]
        t, n = pooled(g)
        top = max(taus)
        xs = [top * i / 50 for i in range(51)]
        theory = [1 + 2 * x / t for x in xs] if policy == "move-and-wait" else [1 + 2 * x / (n * t) for x in xs]
        label = f"Eq. 1, t = {t:.2f} s" if policy == "move-and-wait" else f"Eq. 3, n = {n:.0f}, t = {t:.2f} s"
        ax.plot(xs, theory, "-", color=pts.get_color(), label=label)
        for r, x in zip(g, ratio):
            lines.append([name, policy, f"{tau_of(r):g}", f"{number(r, 't_s'):.3f}", f"{number(r, 'n'):.1f}",
                          f"{x:.2f}"])
    for label, tau in marks:
        ax.axvline(tau, color="grey", lw=0.8, ls=":")
        ax.text(tau, ax.get_ylim()[1] * 0.97, " " + label, rotation=90, va="top", fontsize=6, color="grey")
    ax.set_title(name, fontsize=9)
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=5)


def ratio(rows, out, marks):
    rows = ok_rows(rows)
    by_scenario = defaultdict(list)
    for r in rows:
        by_scenario[short_name(r)].append(r)
    names = sorted(by_scenario)
    cols = 3
    fig, axes = plt.subplots((len(names) + cols - 1) // cols, cols, figsize=(12, 3.2 * ((len(names) + cols - 1) // cols)),
                             squeeze=False)
    lines = []
    for ax, name in zip(axes.flat, names):
        ratio_panel(ax, name, by_scenario[name], marks, lines)
    for ax in list(axes.flat)[len(names):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("one-way delay τ [s]")
    for ax in axes[:, 0]:
        ax.set_ylabel("T_total / T_task")
    fig.suptitle("T_total / T_task vs τ on every shipped scenario (T_task = N t)\n" + THEORY_NOTE, fontsize=10)
    save(fig, out, "ratio")
    return table("T_total / T_task per scenario", ["scenario", "policy", "τ [s]", "t [s]", "n", "T_total / T_task"],
                 lines)


def worked(rows, out):
    rows = ok_rows(rows)
    fig, ax = plt.subplots(figsize=(6, 4))
    lines, labels, measured, predicted = [], [], [], []
    for r in sorted(rows, key=lambda r: r["grid_policy"]):
        tau, t, n, T = tau_of(r), number(r, "t_s"), number(r, "n"), number(r, "T_task_s")
        mw = r["grid_policy"] == "move-and-wait"
        pred = eq1(tau, t, T) if mw else eq3(tau, t, n, T)
        labels.append(r["grid_policy"])
        measured.append(number(r, "task_time_s") / 60)
        predicted.append(pred / 60)
        lines.append([r["grid_policy"], f"{T / 60:.1f}", f"{t:.3f}", f"{n:.1f}", r["errors_detected"],
                      f"{number(r, 'task_time_s') / 60:.1f}", f"{pred / 60:.1f} ({'Eq. 1' if mw else 'Eq. 3'})",
                      off(number(r, "task_time_s"), pred), f"{number(r, 'wall_time_s'):.0f}"])
    xs = range(len(labels))
    for shift, values, label in ((-0.2, measured, "measured"), (0.2, predicted, "Eq. 1 / Eq. 3 from the measured t and n")):
        bars = ax.bar([x + shift for x in xs], values, 0.4, label=label)
        for bar, v in zip(bars, values):
            ax.text(bar.get_x() + bar.get_width() / 2, v * 1.05, f"{v:.1f} min", ha="center", fontsize=7)
    ax.set_xticks(list(xs), labels)
    ax.set_yscale("log")
    ax.set_ylim(bottom=1, top=max(measured + predicted) * 2)
    ax.set_ylabel("total time [min]")
    ax.set_title("The seed's worked example: 20 min of 1 s motions, τ = 10 s\n"
                 "bars: measured, and the seed's formula from the runs' measured t and n", fontsize=9)
    ax.legend(fontsize=8)
    save(fig, out, "worked_example")
    return table("The worked example (seed §2.2, §4.10)",
                 ["policy", "T_task [min]", "t [s]", "n", "errors", "measured [min]", "formula [min]", "off",
                  "wall [s]"], lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--plots", required=True, help="comma-separated: fig1, fig3, ratio, worked")
    ap.add_argument("--figures", help="output folder (default DIR/plots)")
    args = ap.parse_args()
    results = os.path.join(args.dir, "results.csv")
    if not os.path.exists(results):
        sys.exit(f"{results}: no such file (run teleprog sweep first)")
    with open(results) as f:
        rows = list(csv.DictReader(f))
    out = args.figures or os.path.join(args.dir, "plots")
    os.makedirs(out, exist_ok=True)
    tables = ""
    for p in args.plots.split(","):
        if p == "fig1":
            tables += fig1(rows, out)
        elif p == "fig3":
            tables += fig3(rows, out)
        elif p == "ratio":
            tables += ratio(rows, out, read_marks(args.dir))
        elif p == "worked":
            tables += worked(rows, out)
        else:
            sys.exit(f"unknown plot '{p}'")
    with open(os.path.join(out, "tables.md"), "w") as f:
        f.write(tables)
    print(f"plots and tables.md in {out}")


if __name__ == "__main__":
    main()
