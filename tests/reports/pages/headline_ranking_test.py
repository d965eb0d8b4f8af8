#!/usr/bin/python3
"""The report's headline ranks every perturbation target by an effect that sees a U-shaped
dependence, screened for noise (issue 26 items 1 and 9).

Usage: headline_ranking_test.py PERCH_BINARY SOURCE_DIR

The issue's study (Mod; z0, pitch0, U0, W0 uniform; a relative mass dispersion whose success rate
by decile is U-shaped) at 1000 samples, seed 42: mass_kg ranks first in the failure map and in the
small multiples, whose captions name the measure. Independent noise passes no screen. With more than
six targets the first figure holds the six strongest and a second the rest. The single-controller
failure map's legend lies off the panel, and so do a
single-controller sweep's legends. A sweep's captions carry no raw mathtext."""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

perch, source_dir = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(source_dir, "reports", "pages"))
import figures  # noqa: E402  (the figure script, as a module)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
from script_checks import fail, finish  # noqa: E402


def check(condition, what):
    if not condition:
        fail(what)


STUDY = """name: mass_u
controllers: [{name: Mod, type: mod}]
monte_carlo:
  samples: 1000
  seed: 42
  perturbations:
    z0_m: !Uniform {min: -0.04, max: 0.04}
    pitch0_rad: !Uniform {min: -0.05, max: 0.05}
    u0_mps: !Uniform {min: -0.2, max: 0.2}
    w0_mps: !Uniform {min: -0.2, max: 0.2}
    mass_kg: !Normal {mean: 0, stddev: 0.05, scale: relative}
"""


def chi_square_tail():
    # Against scipy.stats.chi2.sf (scipy 1.10.1): the series branch, the continued fraction, far tails.
    for x, dof, expected in ((30.0, 9, 0.00043872177097947936), (200.0, 9, 3.312992393909567e-38),
                             (2.0, 9, 0.9914676066288135), (0.5, 1, 0.47950012218695337),
                             (3.841458820694124, 1, 0.05), (16.918977604620448, 9, 0.05)):
        got = figures.chi2_sf(x, dof)
        check(abs(got - expected) <= 1e-9 * expected, f"chi2_sf({x}, {dof}) = {got!r}, expected {expected!r}")


def noise_passes_no_screen():
    rng = np.random.RandomState(1)
    n = 1000
    columns = {"controller": np.array(["A"] * n + ["B"] * n, dtype=object),
               "outcome": np.array(["contact"] * (2 * n), dtype=object),
               "success": (rng.uniform(size=2 * n) < 0.8).astype(float)}
    targets = [f"t{i}" for i in range(5)]
    for t in targets:
        columns["d_" + t] = rng.uniform(-1, 1, size=2 * n)
    effects, tests = figures.ranked_effects(columns, targets, ["A", "B"])
    check(tests == 10, f"tests {tests}, expected 10")
    check(not any(e["significant"] for e in effects), f"noise passed the screen: {effects}")
    # The same runs with a U-shaped dependence on t3 (success unless |t3| > 0.8): t3 first, and alone.
    columns["success"] = (np.abs(columns["d_t3"]) < 0.8).astype(float)
    effects, _ = figures.ranked_effects(columns, targets, ["A", "B"])
    check(effects[0]["target"] == "t3" and effects[0]["significant"], f"U shape not first: {effects[0]}")
    check(effects[0]["spread"] == 1.0, f"U-shape spread {effects[0]['spread']}, expected 1")
    check(sum(e["significant"] for e in effects) == 1, f"more than t3 passed: {effects}")


class Capture(figures.Figures):
    """Keeps each figure's panels and legends before saving."""

    def save(self, fig, name, title, caption, section):
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        self.drawn = getattr(self, "drawn", {})
        self.drawn[name] = ([ax.get_window_extent(renderer) for ax in fig.axes],
                            [legend.get_window_extent(renderer) for legend in fig.legends]
                            + [ax.get_legend().get_window_extent(renderer) for ax in fig.axes if ax.get_legend()],
                            len(fig.axes))
        super().save(fig, name, title, caption, section)


def run_and_draw(command, study, out):
    """perch COMMAND STUDY into OUT, then figures.py on it: figures.json's entries."""
    subprocess.run([perch, command, study, "--quiet", "--no-report", "--out", out], check=True)
    subprocess.run(["/usr/bin/python3", os.path.join(source_dir, "reports", "pages", "figures.py"), out],
                   check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "figures", "figures.json")) as f:
        return json.load(f)


def issue_study(work):
    study = os.path.join(work, "mass.yaml")
    with open(study, "w") as f:
        f.write(STUDY)
    out = os.path.join(work, "mc")
    entries = {os.path.basename(e["png"])[:-4]: e for e in run_and_draw("mc", study, out)}
    failure_map = entries.get("headline_failure_map", {}).get("caption", "")
    check(failure_map.startswith("Failures over the two perturbation targets with the strongest effect on "
                                 "success (mass_kg: "), "failure map not over mass_kg first: " + failure_map)
    check("G-test" in failure_map and "best and the worst of 10 equal-count bins" in failure_map,
          "failure map caption does not name the measure: " + failure_map)
    small = entries.get("headline_success_vs_perturbation", {}).get("caption", "")
    check("Strongest first: mass_kg: " in small, "small multiples not led by mass_kg: " + small)
    check("headline_success_vs_perturbation_more" not in entries, "five targets need no second figure")
    check("headline_success_vs_initial_error" not in entries, "the initial-error-only figure is still drawn")

    # The single-controller failure map's legend lies off its panel.
    figs = Capture(out, os.path.join(work, "capture"))
    columns = figures.read_record_columns(out)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    figures.headline_figures(figs, summary, columns)
    legends_off_the_data(figs, "headline_failure_map")
    return summary, columns


def more_than_six_targets(work, summary, columns):
    """Eight targets: the six strongest in the headline figure, two in the second."""
    rng = np.random.RandomState(3)
    extra = dict(columns)
    names = [f"extra{i}" for i in range(3)]
    for name in names:
        extra["d_" + name] = rng.uniform(-1, 1, size=len(columns["success"]))
    more = dict(summary)
    more["disturbances"] = summary["disturbances"] + [{"target": n, "distribution": "Uniform"} for n in names]
    figs = Capture(work, os.path.join(work, "capture8"))
    figures.headline_figures(figs, more, extra)
    check(figs.drawn["headline_success_vs_perturbation"][2] == 6,
          f"first figure has {figs.drawn['headline_success_vs_perturbation'][2]} panels, expected 6")
    check(figs.drawn.get("headline_success_vs_perturbation_more", (0, 0, 0))[2] == 2, "second figure is not 2 panels")


def sweep_caption(work):
    study = os.path.join(work, "sweep.yaml")
    with open(os.path.join(source_dir, "configs", "sweep_u0_w0.yaml")) as f:
        text = f.read().replace("points: 33", "points: 9").replace("inner_samples: 16", "inner_samples: 2")
    with open(study, "w") as f:
        f.write(text)
    entries = run_and_draw("sweep", study, os.path.join(work, "sweep"))
    for e in entries:
        check("$" not in e["caption"] and "\\" not in e["caption"], "raw mathtext in a caption: " + e["caption"])
    speed = [e["caption"] for e in entries if e["png"].endswith("contact_speed_vs_error.png")]
    check(speed and "quantiles over \u0394W0 (m/s)" in speed[0], f"contact speed caption: {speed}")


def legends_off_the_data(figs, name):
    panels, legends, _ = figs.drawn[name]
    check(legends, f"{name} has no legend")
    for legend in legends:
        for panel in panels:
            check(not legend.overlaps(panel), f"{name}: the legend {legend} overlaps the panel {panel}")


def single_controller_sweep(work):
    """A gain-axis sweep of Mod alone: the configured-point legend and the contact speed legend lie
    off every panel."""
    study = os.path.join(work, "gains.yaml")
    with open(os.path.join(source_dir, "configs", "sweep_gains_mod.yaml")) as f:
        text = f.read().replace("points: 33", "points: 9")
    with open(study, "w") as f:
        f.write(re.sub(r"inner_samples: [0-9]+", "inner_samples: 2", text))
    out = os.path.join(work, "gains")
    subprocess.run([perch, "sweep", study, "--quiet", "--no-report", "--out", out], check=True)
    with open(os.path.join(out, "sweep.json")) as f:
        sweep = json.load(f)
    check(len(sweep["variants"]) == 1, "the gain sweep has one controller")
    figs = Capture(out, os.path.join(work, "capture_gains"))
    figures.sweep_figures(figs, sweep)
    legends_off_the_data(figs, "map_Mod")
    legends_off_the_data(figs, "contact_speed_vs_error")


def every_run_succeeds():
    """A bin where every run succeeds: its Wilson upper bound rounds below 1, and the error bar must
    still draw (configs/wind_noise.yaml at 1000 samples drew no figure at all)."""
    rounded = [m for m in range(1, 2000) if figures.wilson(m, m)[2] < 1.0]
    check(rounded, "no count whose Wilson upper bound rounds below 1: the check below tests nothing")
    n = rounded[0] * 10
    columns = {"controller": np.array(["A"] * n, dtype=object), "outcome": np.array(["contact"] * n, dtype=object),
               "success": np.ones(n), "d_t": np.linspace(-1, 1, n)}
    fig, ax = figures.plt.subplots()
    try:
        figures.success_panel(ax, columns, "t", "A", 10, band=False)
    except ValueError as error:
        check(False, f"success_panel at rate 1 in bins of {rounded[0]}: {error}")
    figures.plt.close(fig)


def main():
    every_run_succeeds()
    chi_square_tail()
    noise_passes_no_screen()
    with tempfile.TemporaryDirectory() as work:
        summary, columns = issue_study(work)
        more_than_six_targets(work, summary, columns)
        sweep_caption(work)
        single_controller_sweep(work)
    return finish("headline ranking: every check passed")


if __name__ == "__main__":
    sys.exit(main())
