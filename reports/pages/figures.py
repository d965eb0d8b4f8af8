#!/usr/bin/python3
"""Figures of a perch output folder (perch mc or perch sweep), as PNG and SVG in DIR/figures/.

Usage: figures.py DIR [FIGURES_DIR]

Reads what perch wrote: sweep.json (maps and 50 % boundary), records.csv (every run), traces/ (a
representative success and failure per controller), paper/ (the runs behind the paper's figures).
Writes DIR/figures/<name>.{png,svg} and DIR/figures/figures.json (file, title, caption, section
per figure), which the HTML report reads; with FIGURES_DIR (perch's staging folder, whose files perch
records in DIR/.perch-files and moves into DIR/figures/), the files go there instead. Uses Debian's python3-matplotlib and python3-numpy,
and python3-zstandard for records.csv.zst (perch mc --records csv.zst). Every CSV has its header on the first line.
Exit status 0 on success, 3 when matplotlib or numpy is missing, 1 on any other error.
"""
import csv
import io
import json
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon
    import numpy as np
except ImportError as error:  # the report then says figures are unavailable
    print(f"matplotlib or numpy is missing ({error}); install python3-matplotlib", file=sys.stderr)
    sys.exit(3)

# Deterministic SVG output (no random ids, no date).
matplotlib.rcParams["svg.hashsalt"] = "perch"
matplotlib.rcParams["svg.fonttype"] = "none"
matplotlib.rcParams["figure.dpi"] = 100
matplotlib.rcParams["font.size"] = 9

LABELS = {
    "u0_mps": r"$\Delta U_0$ (m/s)", "w0_mps": r"$\Delta W_0$ (m/s)", "z0_m": r"$\Delta z_0$ (m)",
    "x0_m": r"$\Delta x_0$ (m)", "pitch0_rad": r"$\Delta\theta_0$ (rad)", "q0_radps": r"$\Delta q_0$ (rad/s)",
}
# The same in plain text, for captions (HTML, where mathtext is not rendered).
TEXT_LABELS = {
    "u0_mps": "\u0394U0 (m/s)", "w0_mps": "\u0394W0 (m/s)", "z0_m": "\u0394z0 (m)", "x0_m": "\u0394x0 (m)",
    "pitch0_rad": "\u0394\u03b80 (rad)", "q0_radps": "\u0394q0 (rad/s)",
}


class Figures:
    """Figures named figures/NAME.{png,svg} in figures.json, written into `figures_dir` (by default
    OUT_DIR/figures; perch passes a staging folder and moves them into figures/ itself)."""

    def __init__(self, out_dir, figures_dir=None):
        self.out_dir = out_dir
        self.figures_dir = figures_dir or os.path.join(out_dir, "figures")
        self.entries = []
        os.makedirs(self.figures_dir, exist_ok=True)

    def save(self, fig, name, title, caption, section):
        base = os.path.join("figures", name)
        fig.savefig(os.path.join(self.figures_dir, name + ".png"), dpi=110, bbox_inches="tight",
                    metadata={"Software": None})
        fig.savefig(os.path.join(self.figures_dir, name + ".svg"), bbox_inches="tight", metadata={"Date": None})
        plt.close(fig)
        self.entries.append({"png": base + ".png", "svg": base + ".svg", "title": title,
                             "caption": caption, "section": section})

    def write_index(self):
        with open(os.path.join(self.figures_dir, "figures.json"), "w") as f:
            json.dump(self.entries, f, indent=1)


# One colour per way a run fails, the same in every figure; success is pale, never a warning colour.
FAILURE_COLORS = {
    "min_normal_speed": "#1f77b4", "max_normal_speed": "#ff7f0e", "tangential_speed": "#9467bd",
    "pitch": "#8c564b", "pitch_rate": "#d62728", "height": "#bcbd22", "contact_time": "#17becf",
    "several criteria": "#222222", "no_contact": "#7f7f7f",
}
SUCCESS_COLOR = "#dff0d8"
# Criterion name -> the suffix of its margin column in records.csv (margin_<suffix>).
CRITERIA = {
    "min_normal_speed": "min_normal_speed_mps", "max_normal_speed": "max_normal_speed_mps",
    "tangential_speed": "tangential_speed_mps", "pitch": "pitch_rad", "pitch_rate": "pitch_rate_radps",
    "height": "height_m", "contact_time": "contact_time_s",
}
NOT_RUN_COLOR = "#ffffff"
Z95 = 1.959964
# The effect of a target on success: its runs in DECILES equal-count bins per controller; the binned
# likelihood-ratio (G) test of "the success rate is the same in every bin" screens out noise
# (Bonferroni over every target and controller tested, at SCREEN_ALPHA), and the spread between the
# best and the worst bin's success rate measures it. Both see a U-shaped effect (a mass dispersion
# that fails light and heavy plants alike), which lowest-against-highest decile scores near 0.
DECILES = 10
SCREEN_ALPHA = 0.01


def label(target):
    """The axis label of a perturbation target: the initial errors by symbol, any other target as
    the delta from its nominal value that perch samples; a controller's option (a gain-axis sweep)
    as its absolute value."""
    if target in LABELS:
        return LABELS[target]
    if target.startswith("controllers."):  # controllers.Mod.position_gain_Npm: the variant's option
        return target[len("controllers."):]
    return "delta " + target + " (from nominal)"


def text_label(target):
    """label(target) for a caption: plain text, no mathtext."""
    return TEXT_LABELS.get(target) or label(target)


def wilson(k, m):
    """Rate k/m and its 95 % Wilson interval (lower, upper)."""
    p = k / m
    centre = (p + Z95 * Z95 / (2 * m)) / (1 + Z95 * Z95 / m)
    half = Z95 * math.sqrt(p * (1 - p) / m + Z95 * Z95 / (4 * m * m)) / (1 + Z95 * Z95 / m)
    return p, centre - half, centre + half


def binned_success(x, ok, edges):
    """Per bin of `edges` (bins hold edges[b] <= x < edges[b+1], the last one closed): bin centre,
    success rate and Wilson interval, for the bins that hold a run."""
    bins = len(edges) - 1
    which = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, bins - 1)
    rows = []
    for b in range(bins):
        m = int((which == b).sum())
        if m == 0:
            continue
        rate, low, high = wilson(int(ok[which == b].sum()), m)
        rows.append((0.5 * (edges[b] + edges[b + 1]), rate, low, high))
    return [np.array(c) for c in zip(*rows)] if rows else [np.array([])] * 4


def failure_kind(columns, i):
    """What run i failed on: its one failing criterion, "several criteria", or "no_contact"."""
    if columns["outcome"][i] != "contact":
        return "no_contact"
    failing = [c for c in CRITERIA if float(columns["margin_" + CRITERIA[c]][i]) < 0.0]
    return failing[0] if len(failing) == 1 else "several criteria"


def mark_configured(ax, axes, variant):
    """The point the study configures on a map of `variant`: its own values of the options swept
    (a star where both axes are its options, a dashed line where one is)."""
    mine = [a.get("controller") == variant for a in axes]
    if not any(mine):
        return
    if all(mine):
        x, y = axes[0]["configured_value"], axes[1]["configured_value"]
        ax.plot([x], [y], marker="*", ms=14, color="r", mec="k", ls="none",
                label=f"configured ({axes[0]['option']} {x:g}, {axes[1]['option']} {y:g})")
    elif mine[0]:
        ax.axvline(axes[0]["configured_value"], color="r", ls="--", lw=1.2,
                   label=f"configured {axes[0]['option']} {axes[0]['configured_value']:g}")
    else:
        ax.axhline(axes[1]["configured_value"], color="r", ls="--", lw=1.2,
                   label=f"configured {axes[1]['option']} {axes[1]['configured_value']:g}")
    # Below the panel, under its axis label: inside, a map has no empty corner to hold it.
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16))


def grid_array(values):
    return np.array([[np.nan if v is None else v for v in row] for row in values], dtype=float)


def contour_segments(ax, variant, color="k"):
    for (a, b) in variant.get("contour_50", []):
        ax.plot([a[0], b[0]], [a[1], b[1]], color=color, lw=1.4)


def sweep_figures(figs, sweep):
    axes = sweep["axes"]
    variants = sweep["variants"]
    section = "Sweep maps"
    if len(axes) == 2:
        x = np.array(axes[0]["values"])
        y = np.array(axes[1]["values"])
        for v in variants:
            rate = grid_array(v["success_rate"])
            fig, ax = plt.subplots(figsize=(5.2, 4.2))
            mesh = ax.pcolormesh(x, y, rate.T, shading="nearest", cmap="viridis", vmin=0, vmax=1)
            contour_segments(ax, v, "w")
            mark_configured(ax, axes, v["name"])
            fig.colorbar(mesh, ax=ax, label="success rate")
            ax.set_xlabel(label(axes[0]["target"]))
            ax.set_ylabel(label(axes[1]["target"]))
            ax.set_title(f"{v['name']}: success rate (white: 50 % boundary)")
            marked = " The red star (line) is the study's own value of the swept options." \
                if any(a.get("controller") == v["name"] for a in axes) else ""
            figs.save(fig, f"map_{v['name']}", f"{v['name']} success-rate map",
                      "Success rate per grid point; the white line is the 50 % contour (marching squares)." + marked,
                      section)
            for field, name, unit in (("median_u_mps", "median contact U", "m/s"),
                                      ("p95_u_mps", "95th percentile contact U", "m/s"),
                                      ("median_abs_w_mps", "median contact |W|", "m/s")):
                data = grid_array(v[field])
                fig, ax = plt.subplots(figsize=(5.2, 4.2))
                mesh = ax.pcolormesh(x, y, data.T, shading="nearest", cmap="magma")
                contour_segments(ax, v, "c")
                fig.colorbar(mesh, ax=ax, label=f"{name} ({unit})")
                ax.set_xlabel(label(axes[0]["target"]))
                ax.set_ylabel(label(axes[1]["target"]))
                ax.set_title(f"{v['name']}: {name}")
                figs.save(fig, f"map_{v['name']}_{field}", f"{v['name']} {name}",
                          "Per grid point; cyan: the 50 % success boundary.", section)
            # Most-failing criterion as categories.
            # null: a point that did not run (an interrupted sweep); shown as its own category.
            # Each criterion in its colour of every figure; "none" (every run succeeds) pale green.
            fails = [["not run" if f is None else f for f in row] for row in v["most_failing"]]
            names = sorted({f for row in fails for f in row})
            index = {n: i for i, n in enumerate(names)}
            data = np.array([[index[f] for f in row] for row in fails], dtype=float)
            fig, ax = plt.subplots(figsize=(5.6, 4.2))
            colors = [SUCCESS_COLOR if n == "none" else NOT_RUN_COLOR if n == "not run"
                      else FAILURE_COLORS.get(n, "#e377c2") for n in names]
            cmap = matplotlib.colors.ListedColormap(colors or ["#ffffff"])
            mesh = ax.pcolormesh(x, y, data.T, shading="nearest", cmap=cmap, vmin=-0.5, vmax=len(names) - 0.5)
            bar = fig.colorbar(mesh, ax=ax, ticks=range(len(names)))
            bar.ax.set_yticklabels(names)
            contour_segments(ax, v, "k")
            ax.set_xlabel(label(axes[0]["target"]))
            ax.set_ylabel(label(axes[1]["target"]))
            ax.set_title(f"{v['name']}: criterion failing most")
            figs.save(fig, f"map_{v['name']}_most_failing", f"{v['name']} most-failing criterion",
                      "The criterion that fails in most runs at each point (none, pale green: every run succeeds).", section)
        names = [v["name"] for v in variants]
        # Difference maps against the paper's baseline GTC: Mod (the paper's claim) and, when the
        # study has it, the time-indexed TVLQR.
        for other in ("Mod", "LQR"):
            if "GTC" not in names or other not in names:
                continue
            gtc = variants[names.index("GTC")]
            var = variants[names.index(other)]
            diff = grid_array(var["success_rate"]) - grid_array(gtc["success_rate"])
            fig, ax = plt.subplots(figsize=(5.2, 4.2))
            mesh = ax.pcolormesh(x, y, diff.T, shading="nearest", cmap="RdBu", vmin=-1, vmax=1)
            contour_segments(ax, gtc, "k")
            for (a, b) in var.get("contour_50", []):
                ax.plot([a[0], b[0]], [a[1], b[1]], color="k", lw=1.4, ls="--")
            fig.colorbar(mesh, ax=ax, label=f"{other} - GTC success rate")
            ax.set_xlabel(label(axes[0]["target"]))
            ax.set_ylabel(label(axes[1]["target"]))
            ax.set_title(f"{other} - GTC (solid: GTC 50 %, dashed: {other} 50 %)")
            figs.save(fig, f"map_difference_{other}_minus_GTC", f"Difference map {other} - GTC",
                      f"Blue: {other} succeeds more often; red: GTC does. Lines: each controller's 50 % boundary.",
                      section)
    # Contact speed against the first swept error, one panel per controller (overlapping translucent
    # bands of several controllers blend into one colour): quantile bands over the other axis (2-D)
    # or the inner samples' median and p95 (1-D).
    x = np.array(axes[0]["values"])
    crit = sweep.get("success", {})
    fig, panels = plt.subplots(1, len(variants), figsize=(3.3 * len(variants) + 0.6, 3.4), sharey=True,
                               squeeze=False)
    for ax, v in zip(panels[0], variants):
        med = np.array(v["median_u_mps"], dtype=float) if len(axes) == 1 else grid_array(v["median_u_mps"])
        if len(axes) == 2:
            bands = np.array([[np.nan] * 5 if np.all(np.isnan(row)) else np.nanpercentile(row, [5, 25, 50, 75, 95])
                              for row in med])
            ax.fill_between(x, bands[:, 0], bands[:, 4], color="C0", alpha=0.2, lw=0, label="5-95 %")
            ax.fill_between(x, bands[:, 1], bands[:, 3], color="C0", alpha=0.45, lw=0, label="25-75 %")
            ax.plot(x, bands[:, 2], color="C0", label="median")
        else:
            ax.plot(x, med, color="C0", label="median")
            ax.plot(x, np.array(v["p95_u_mps"], dtype=float), color="C0", ls=":", label="95th percentile")
        for key, text in (("min_normal_speed_mps", "U_min"), ("max_normal_speed_mps", "U_max")):
            if key in crit:
                ax.axhline(crit[key], color="r", ls="--", lw=1)
                ax.text(x[0], crit[key], f" {text}", color="r", va="bottom", fontsize=7)
        ax.set_title(v["name"])
        ax.set_xlabel(label(axes[0]["target"]))
    panels[0][0].set_ylabel("contact speed U (m/s)")
    fig.tight_layout()
    panels[0][-1].legend(fontsize=6, loc="center left", bbox_to_anchor=(1.02, 0.5))  # off the data
    over = f"quantiles over {text_label(axes[1]['target'])} of the per-point median" if len(axes) == 2 else \
        "median and 95th percentile of the inner samples"
    figs.save(fig, "contact_speed_vs_error", "Contact speed against the swept error",
              f"One panel per controller: {over} contact speed; dashed red: the success limits U_min and U_max.",
              section)


def read_json(path):
    """The JSON document at path, or None when there is no such file."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def open_records(out_dir):
    """records.csv, else records.csv.zst (one zstd frame per chunk, read as one stream), as text;
    None when the folder has neither (--records failures or none) or zstandard is missing."""
    path = os.path.join(out_dir, "records.csv")
    if os.path.exists(path):
        return open(path, newline="")
    path += ".zst"
    if not os.path.exists(path):
        return None
    try:
        import zstandard
    except ImportError:
        print("records.csv.zst needs python3-zstandard; record figures skipped", file=sys.stderr)
        return None
    raw = open(path, "rb")
    return io.TextIOWrapper(zstandard.ZstdDecompressor().stream_reader(raw, read_across_frames=True),
                            encoding="utf-8", newline="")


def read_record_columns(out_dir):
    """records.csv (or .zst) as columns: name -> numpy array (float, or str for the text columns);
    None without records."""
    f = open_records(out_dir)
    if f is None:
        return None
    with f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None:
            return None
        data = list(zip(*reader))
    if not data:
        return None
    columns = {}
    for name, values in zip(header, data):
        if name in ("controller", "outcome", "message"):
            columns[name] = np.array(values, dtype=object)
        else:
            columns[name] = np.array([float(v) if v != "" else np.nan for v in values])
    return columns


def controllers_of(columns):
    return list(dict.fromkeys(columns["controller"]))


def histogram_figures(figs, columns, criteria):
    if columns is None:
        return
    contact = columns["outcome"] == "contact"
    for col, name, unit in (("u_mps", "U", "m/s"), ("w_mps", "W", "m/s"), ("pitch_rad", "theta", "rad")):
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        for controller in controllers_of(columns):
            values = columns[col][contact & (columns["controller"] == controller)]
            ax.hist(values, bins=60, histtype="step", lw=1.3, label=f"{controller} ({len(values)} contacts)")
        if col == "u_mps":
            for key in ("min_normal_speed_mps", "max_normal_speed_mps"):
                if key in criteria:
                    ax.axvline(criteria[key], color="r", ls="--", lw=1)
        if col == "pitch_rad":
            ax.axvline(math.pi / 2, color="r", ls="--", lw=1)
        ax.set_xlabel(f"contact {name} ({unit})")
        ax.set_ylabel("runs")
        ax.legend(fontsize=7)
        figs.save(fig, f"hist_contact_{name}", f"Contact {name}",
                  f"Histogram of {name} at contact over every run that reached the wall.", "Contact distributions")


def varying_targets(columns, targets, bins):
    """The targets of `targets` whose d_ column holds more than `bins` distinct values."""
    return [t for t in targets if "d_" + t in columns and len(np.unique(columns["d_" + t])) > bins]


def success_panel(ax, columns, target, controller, bins, band):
    """Success rate of `controller` in `bins` equal-count bins of target's delta, with 95 % Wilson
    intervals as error bars or (band=True) a shaded band."""
    mine = columns["controller"] == controller
    x = columns["d_" + target][mine]
    valid = columns["outcome"][mine] != "invalid_sample"
    edges = np.quantile(x[valid], np.linspace(0.0, 1.0, bins + 1))
    centres, rates, low, high = binned_success(x[valid], columns["success"][mine][valid] == 1, edges)
    if band:
        ax.fill_between(centres, low, high, color="C0", alpha=0.3, lw=0)
        ax.plot(centres, rates, color="C0", marker="o", ms=2.5, lw=1)
    else:
        # At a rate of 0 or 1 the Wilson bound lies on the rate but for rounding, which matplotlib
        # refuses as a negative error bar: clipped at 0.
        ax.errorbar(centres, rates, yerr=[np.maximum(rates - low, 0.0), np.maximum(high - rates, 0.0)], marker="o",
                    ms=3, lw=1, capsize=2,
                    label=controller)


def disturbance_figures(figs, summary, columns, bins=8):
    """Success rate of each controller against each sampled disturbance (the plant and wind targets
    summary.json lists), in equal-count bins of records.csv."""
    if summary is None or columns is None:
        return
    targets = varying_targets(columns, [d["target"] for d in summary.get("disturbances", [])], bins)
    if not targets:
        return
    n = len(targets)
    ncols = min(3, n)
    nrows = (n + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 3.2 * nrows), squeeze=False)
    for i, target in enumerate(targets):
        ax = axes[i // ncols][i % ncols]
        for controller in controllers_of(columns):
            success_panel(ax, columns, target, controller, bins, band=False)
        ax.set_xlabel(label(target))
        ax.set_ylabel("success rate")
        ax.set_ylim(-0.02, 1.02)
    for j in range(n, nrows * ncols):
        axes[j // ncols][j % ncols].axis("off")
    axes[0][0].legend(fontsize=6)
    fig.tight_layout()
    figs.save(fig, "success_vs_disturbance", "Success against each disturbance",
              f"Success rate of each controller in {bins} equal-count bins of each sampled plant or wind "
              "parameter's delta from its nominal value (records.csv), with 95 % Wilson intervals; the other "
              "errors vary within each bin.", "Disturbances")


HEADLINE = "Headline"


def forest_figure(figs, summary):
    """Each controller's success rate with its 95 % Wilson interval, invalid samples noted."""
    variants = summary["variants"]
    fig, ax = plt.subplots(figsize=(4.2, 0.45 * len(variants) + 0.9))
    for i, v in enumerate(variants):
        low, high = v["wilson_95"]
        if v["success_rate"] is None:  # no valid sample: no rate to draw (summary.json writes null)
            ax.text(0.02, i, "no valid sample", va="center", fontsize=8)
            continue
        ax.errorbar([v["success_rate"]], [i], xerr=[[v["success_rate"] - low], [high - v["success_rate"]]],
                    fmt="o", color="C0", capsize=3)
        ax.text(min(high + 0.03, 0.80), i, f"{v['success_rate']:.3f}", va="center", fontsize=8)
    ax.set_yticks(range(len(variants)))
    ax.set_yticklabels([v["name"] for v in variants])
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xlabel("success rate (95 % Wilson interval)")
    invalid = summary.get("invalid_samples", 0)
    ax.set_title(f"{summary.get('valid_samples', 0)} valid samples"
                 + (f", {invalid} invalid (in no rate)" if invalid else ", none invalid"), fontsize=8)
    ax.grid(axis="x", color="0.9")
    fig.tight_layout()
    figs.save(fig, "headline_success_rates", "Success rate per controller",
              "Each controller's success rate over the valid samples, with its 95 % Wilson interval; invalid "
              "samples (a dispersed plant or wind that is not physical) are counted in the title and in no rate.",
              HEADLINE)


FIRST_SCREEN_TARGETS = 6  # the columns of the headline's small multiples; the rest go below the first screen


def success_vs_target_figure(figs, columns, effects, name, title, caption, bins=DECILES):
    """Small multiples: a row per controller, a column per target of `effects` (strongest first)."""
    controllers = controllers_of(columns)
    fig, axes = plt.subplots(len(controllers), len(effects), figsize=(2.1 * len(effects) + 0.7,
                                                                      1.25 * len(controllers) + 0.9),
                             sharex="col", sharey=True, squeeze=False)
    for r, controller in enumerate(controllers):
        for c, effect in enumerate(effects):
            ax = axes[r][c]
            success_panel(ax, columns, effect["target"], controller, bins, band=True)
            ax.set_ylim(-0.02, 1.02)
            ax.set_yticks([0, 0.5, 1])
            ax.grid(color="0.92")
            if r == 0:
                ax.set_title(f"spread {effect['spread']:.2f}" + ("" if effect["significant"] else " (n.s.)"),
                             fontsize=7)
            if c == 0:
                ax.set_ylabel(controller, fontsize=8)
            if r == len(controllers) - 1:
                ax.set_xlabel(label(effect["target"]), fontsize=8)
    fig.suptitle(title.lower().replace("success", "success rate", 1), fontsize=9)
    fig.tight_layout()
    figs.save(fig, name, title, caption, HEADLINE)


def success_vs_perturbation_figures(figs, columns, effects, tests, bins=DECILES):
    """The strongest FIRST_SCREEN_TARGETS targets in the headline; the others in a second figure
    below the first screen."""
    first, rest = effects[:FIRST_SCREEN_TARGETS], effects[FIRST_SCREEN_TARGETS:]
    how = (f"A row per controller: the success rate in {bins} equal-count bins of each sampled target (initial "
           "errors, plant dispersions, wind), with its 95 % Wilson band; the other targets vary within each bin. "
           "Above each column: the spread between its best and worst bin; " + effect_measure(bins, tests) + ".")
    success_vs_target_figure(figs, columns, first, "headline_success_vs_perturbation",
                             "Success against the strongest perturbation targets",
                             how + " Strongest first: " + ", ".join(effect_text(e) for e in first)
                             + (f"; {len(rest)} more below." if rest else "."), bins)
    if rest:
        success_vs_target_figure(figs, columns, rest, "headline_success_vs_perturbation_more",
                                 "Success against the other perturbation targets",
                                 how + " Continued: " + ", ".join(effect_text(e) for e in rest) + ".", bins)


def chi2_sf(x, dof):
    """P(chi-square with `dof` degrees of freedom > x): the regularised upper incomplete gamma
    Q(dof/2, x/2), by its series below a + 1 and its continued fraction above (Numerical Recipes
    6.2), so that the figures need numpy alone."""
    a, z = 0.5 * dof, 0.5 * x
    if z <= 0.0:
        return 1.0
    log_front = a * math.log(z) - z - math.lgamma(a)
    if z < a + 1.0:
        term = total = 1.0 / a
        n = a
        while abs(term) > abs(total) * 1e-15:
            n += 1.0
            term *= z / n
            total += term
        return max(0.0, 1.0 - math.exp(log_front) * total)
    b, c, d = z + 1.0 - a, 1.0 / 1e-300, 1.0 / (z + 1.0 - a)
    h = d
    for i in range(1, 10000):
        an = -i * (i - a)
        b += 2.0
        d = an * d + b
        d = 1e-300 if abs(d) < 1e-300 else d
        c = b + an / c
        c = 1e-300 if abs(c) < 1e-300 else c
        d = 1.0 / d
        h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            break
    return math.exp(log_front) * h


def binned_effect(x, ok, bins=DECILES):
    """(G, degrees of freedom, p, spread) of success `ok` over `bins` equal-count bins of `x`: the
    likelihood-ratio statistic of one rate in every bin against a rate per bin, its chi-square p, and
    the best bin's success rate minus the worst's. Tied values share a bin (a target of few values
    has fewer bins)."""
    edges = np.unique(np.quantile(x, np.linspace(0.0, 1.0, bins + 1)))
    if len(x) == 0 or len(edges) < 3:
        return 0.0, 0, 1.0, 0.0
    which = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, len(edges) - 2)
    n = np.bincount(which, minlength=len(edges) - 1).astype(float)
    k = np.bincount(which, weights=ok.astype(float), minlength=len(edges) - 1)
    k, n = k[n > 0], n[n > 0]
    overall = k.sum() / n.sum()
    g = 0.0
    for observed, expected in ((k, n * overall), (n - k, n * (1.0 - overall))):
        seen = observed > 0
        g += 2.0 * float((observed[seen] * np.log(observed[seen] / expected[seen])).sum())
    rates = k / n
    return g, len(n) - 1, chi2_sf(g, len(n) - 1), float(rates.max() - rates.min())


def ranked_effects(columns, targets, controllers, bins=DECILES):
    """Every target with its effect, strongest first: the targets that pass the screen (a G-test p
    below SCREEN_ALPHA over the number of tests, for some controller) by their largest best-minus-
    worst bin spread over those controllers, then the rest by spread. Each entry: target, spread,
    p (the smallest over the controllers), controller (whose spread it is), significant."""
    tests = max(1, len(targets) * len(controllers))
    effects = []
    for target in targets:
        best = {"target": target, "spread": 0.0, "p": 1.0, "controller": None, "significant": False}
        for controller in controllers:
            mine = (columns["controller"] == controller) & (columns["outcome"] != "invalid_sample")
            _, _, p, spread = binned_effect(columns["d_" + target][mine], columns["success"][mine] == 1, bins)
            significant = p < SCREEN_ALPHA / tests
            best["p"] = min(best["p"], p)
            if (significant, spread) > (best["significant"], best["spread"]):
                best.update(spread=spread, controller=controller, significant=significant)
        effects.append(best)
    effects.sort(key=lambda e: (not e["significant"], -e["spread"], e["p"]))
    return effects, tests


def effect_measure(bins, tests):
    """The caption's sentence on how the targets are ranked."""
    return (f"targets ranked by the spread between the success rates of the best and the worst of {bins} "
            f"equal-count bins of the target (the largest over the controllers), among those whose binned "
            f"likelihood-ratio G-test says success depends on them (p < {SCREEN_ALPHA:g} / {tests} tests, "
            "Bonferroni), then the others (n.s.)")


def effect_text(effect):
    return f"{effect['target']}: {effect['spread']:.2f}" + ("" if effect["significant"] else " (n.s.)")


def perturbation_targets(summary, columns, bins):
    """Every sampled target that varies: the initial errors, the plant dispersions and the wind."""
    return varying_targets(columns, [e["target"] for e in summary.get("initial_errors", [])]
                           + [d["target"] for d in summary.get("disturbances", [])], bins)


def failure_scatter_figure(figs, columns, effects, tests):
    """Failures over the two targets with the strongest effect, coloured by what each run failed on."""
    if len(effects) < 2:
        return
    controllers = controllers_of(columns)
    tx, ty = effects[0]["target"], effects[1]["target"]
    fig, axes = plt.subplots(1, len(controllers), figsize=(2.9 * len(controllers) + 0.4, 3.1), sharex=True,
                             sharey=True, squeeze=False)
    seen = {}
    for ax, controller in zip(axes[0], controllers):
        idx = np.nonzero((columns["controller"] == controller) & (columns["outcome"] != "invalid_sample"))[0]
        ok = columns["success"][idx] == 1
        ax.scatter(columns["d_" + tx][idx[ok]], columns["d_" + ty][idx[ok]], s=2, color=SUCCESS_COLOR,
                   rasterized=True)
        kinds = np.array([failure_kind(columns, i) for i in idx[~ok]], dtype=object)
        for kind in FAILURE_COLORS:
            pick = idx[~ok][kinds == kind]
            if len(pick):
                seen[kind] = ax.scatter(columns["d_" + tx][pick], columns["d_" + ty][pick], s=3,
                                        color=FAILURE_COLORS[kind], rasterized=True)
        ax.set_title(f"{controller}: {int((~ok).sum())} failures", fontsize=8)
        ax.set_xlabel(label(tx), fontsize=8)
    axes[0][0].set_ylabel(label(ty), fontsize=8)
    fig.tight_layout()
    order = [k for k in FAILURE_COLORS if k in seen]
    if order:
        # Outside the panels, to the right of the last (the saved figure's tight box takes it in):
        # a legend in a fixed share of the figure overlaps the data when there is one panel.
        fig.legend([seen[k] for k in order], [k.replace("_", " ") for k in order], loc="center left",
                   bbox_to_anchor=(1.0, 0.5), bbox_transform=axes[0][-1].transAxes, fontsize=7, markerscale=3,
                   title="failed on", title_fontsize=7)
    figs.save(fig, "headline_failure_map", "Where each controller fails",
              f"Failures over the two perturbation targets with the strongest effect on success ("
              f"{effect_text(effects[0])}, {effect_text(effects[1])}; {effect_measure(DECILES, tests)}), coloured "
              "by the one criterion a run failed (or several criteria, or no contact); pale green: successes.",
              HEADLINE)


def headline_figures(figs, summary, columns):
    if summary is None or not summary.get("variants"):
        return
    forest_figure(figs, summary)
    if columns is None:
        return
    targets = perturbation_targets(summary, columns, DECILES)
    if not targets:
        return
    effects, tests = ranked_effects(columns, targets, controllers_of(columns))
    success_vs_perturbation_figures(figs, columns, effects, tests)
    failure_scatter_figure(figs, columns, effects, tests)


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0].keys()} if rows else None


def draw_body(ax, x, z, pitch, arm=0.075, color="k"):
    # The body as a line through the rotors (the thrust axis is normal to it), drawn at pitch theta
    # in the x-z plane: pitch positive nose-up rotates the body x axis towards +z.
    dx, dz = arm * math.cos(pitch), arm * math.sin(pitch)
    ax.plot([x - dx, x + dx], [z - dz, z + dz], color=color, lw=2)
    nx, nz = -math.sin(pitch) * arm * 0.5, math.cos(pitch) * arm * 0.5
    ax.plot([x, x + nx], [z, z + nz], color=color, lw=0.8)


def trajectory_figure(figs, title, name, traces, section, caption):
    fig = plt.figure(figsize=(10, 6.5))
    grid = fig.add_gridspec(3, 2, width_ratios=[1.3, 1])
    path = fig.add_subplot(grid[:, 0])
    theta = fig.add_subplot(grid[0, 1])
    u = fig.add_subplot(grid[1, 1], sharex=theta)
    w = fig.add_subplot(grid[2, 1], sharex=theta)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for n, (tag, t) in enumerate(traces):
        c = colors[n % len(colors)]
        path.plot(t["x_m"], t["z_m"], color=c, label=tag)
        path.plot(t["ref_x_m"], t["ref_z_m"], color=c, ls=":", lw=0.8)
        step = max(1, len(t["time_s"]) // 8)
        for i in list(range(0, len(t["time_s"]), step)) + [len(t["time_s"]) - 1]:
            draw_body(path, t["x_m"][i], t["z_m"][i], t["pitch_rad"][i], color=c)
        theta.plot(t["time_s"], t["pitch_rad"], color=c)
        theta.plot(t["time_s"], t["ref_pitch_rad"], color=c, ls=":", lw=0.8)
        u.plot(t["time_s"], t["u_mps"], color=c)
        w.plot(t["time_s"], t["w_mps"], color=c)
    path.axvline(0.0, color="0.5", lw=3)
    path.set_aspect("equal", adjustable="datalim")
    path.set_xlabel("x (m)")
    path.set_ylabel("z (m)")
    path.legend(fontsize=7)
    path.set_title(title)
    theta.set_ylabel(r"$\theta$ (rad)")
    u.set_ylabel("U (m/s)")
    w.set_ylabel("W (m/s)")
    w.set_xlabel("t (s)")
    figs.save(fig, name, title, caption, section)


def trace_figures(figs, out_dir):
    index = read_json(os.path.join(out_dir, "traces", "traces.json"))
    if index is None:
        return
    for kind in ("success", "failure"):
        traces = []
        for item in index:
            if item["kind"] != kind:
                continue
            t = read_trace(os.path.join(out_dir, item["file"]))
            if t is None:
                continue
            p = ", ".join(f"{k} {v:+.3g}" for k, v in item["perturbation"].items())
            what = item["result"].get("failed_on") or item["result"]["outcome"]
            if kind == "failure":
                what = "failed on " + what.replace(";", ", ")
            traces.append((f"{item['controller']} sample {item['sample']} ({p}): {what}", t))
        if traces:
            trajectory_figure(figs, f"Representative {kind}", f"trajectory_{kind}", traces, "Representative trajectories",
                              ("The first success" if kind == "success" else
                               "A typical failure (of the controller's most common failure kind, the run nearest "
                               "their mean perturbation)") +
                              " of each controller in records.csv, rerun with its time series: x-z path with the "
                              "body drawn at intervals (dotted: the plan), pitch, U and W against time.")


def paper_figures(figs, out_dir):
    runs = read_json(os.path.join(out_dir, "paper", "runs.json"))
    if runs is None:
        return
    section = "The paper's figures, re-made from perch's runs"
    plan_path = os.path.join(out_dir, "paper", "plan.csv")
    traces = {(r["case"], r["controller"]): read_trace(os.path.join(out_dir, r["file"])) for r in runs}
    with open(plan_path) as f:
        plan = list(csv.DictReader(f))
    pt = np.array([float(r["time_s"]) for r in plan])
    fig, ax = plt.subplots(figsize=(6, 3.8))
    ax.plot(pt, [float(r["pitch_rad"]) for r in plan], "k", label=r"planned $\theta_d$")
    for (case, controller), t in traces.items():
        if case == "Case0" and t is not None:
            ax.plot(t["time_s"], t["pitch_rad"], label=f"{controller}, nominal start")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$\theta$ (rad)")
    ax.legend(fontsize=7)
    ax.set_title("Pitch time history")
    figs.save(fig, "paper_pitch_history", "Pitch time history",
              "The planned pitch profile and the closed loops from the nominal start.", section)
    open_loop = [(f"open loop, {case}", t) for (case, c), t in traces.items() if c == "OpenLoop" and t is not None]
    if open_loop:
        trajectory_figure(figs, "Open-loop response", "paper_open_loop", open_loop, section,
                          "The plan's feedforward alone (GTC with every feedback gain zero) from the nominal start and "
                          "from Cases 1 and 2 (u0 +-0.2 m/s).")
    for case in ("Case1", "Case2"):
        tracking = [(c, t) for (k, c), t in traces.items() if k == case and c != "OpenLoop" and t is not None]
        if tracking:
            trajectory_figure(figs, f"Tracking, {case}", f"paper_tracking_{case}", tracking, section,
                              f"Each controller on {case} ({'+' if case == 'Case1' else '-'}0.2 m/s initial speed "
                              "error); dotted: the reference each law used.")


def tune_figures(figs, tune):
    """perch tune's convergence: per controller, each evaluation's exact training rate and surrogate,
    and the best surrogate so far, with the stage boundaries."""
    for c in tune.get("controllers", []):
        evals = c.get("evaluations", [])
        if not evals:
            continue
        fig, ax = plt.subplots(figsize=(7, 4))
        n = np.arange(len(evals))
        rate = np.array([e["rate"] for e in evals])
        surrogate = np.array([e["surrogate"] for e in evals])
        ax.plot(n, rate, ".", color="0.6", ms=3, label="training rate (exact)")
        ax.plot(n, surrogate, ".", color="tab:blue", ms=2, alpha=0.4, label="surrogate")
        best = np.maximum.accumulate(surrogate)
        ax.plot(n, best, "-", color="tab:blue", label="best surrogate so far")
        best_index = c.get("best_evaluation", int(np.argmax(surrogate)))
        ax.plot([best_index], [rate[best_index]], "*", color="tab:red", ms=12, label="tuned point (training rate)")
        boundary = 1
        for stage in c.get("stages", []):
            ax.axvline(boundary - 0.5, color="k", lw=0.5, ls=":")
            ax.text(boundary, 0.02, stage.get("algorithm", ""), fontsize=8, transform=ax.get_xaxis_transform())
            boundary += stage.get("evaluations", 0)
        ax.set_xlabel("evaluation")
        ax.set_ylabel("success rate / surrogate on the training samples")
        ax.set_ylim(0, 1.02)
        ax.legend(fontsize=8, loc="lower right")
        name = c.get("controller", "controller")
        figs.save(fig, "tune_convergence_" + "".join(ch if ch.isalnum() else "_" for ch in name),
                  f"Tuning {name}: convergence",
                  f"{len(evals)} evaluations on {tune.get('training_samples')} training samples, algorithm "
                  f"{tune.get('algorithm')}; the star is the tuned point (highest surrogate).", "Tuning")


def main():
    if len(sys.argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 1
    out_dir = sys.argv[1]
    figs = Figures(out_dir, sys.argv[2] if len(sys.argv) == 3 else None)
    criteria = read_json(os.path.join(out_dir, "figures", "criteria.json")) or {}
    sweep = read_json(os.path.join(out_dir, "sweep.json"))
    if sweep is not None:
        criteria = criteria or sweep.get("success", {})
        sweep_figures(figs, sweep)
    tune = read_json(os.path.join(out_dir, "tune.json"))
    if tune is not None:
        tune_figures(figs, tune)
    summary = read_json(os.path.join(out_dir, "summary.json"))
    columns = read_record_columns(out_dir)
    headline_figures(figs, summary, columns)
    histogram_figures(figs, columns, criteria)
    disturbance_figures(figs, summary, columns)
    trace_figures(figs, out_dir)
    paper_figures(figs, out_dir)
    figs.write_index()
    print(f"wrote {len(figs.entries)} figures to {figs.figures_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
