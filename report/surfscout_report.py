#!/usr/bin/python3
"""Renders the HTML report of a surfscout run or sweep (docs/reports.md).

Run by `surfscout report DIR`, which finds the run folders, validates every
file and describes them in a manifest (JSON); this script trusts that
validation. It writes the plots (PNG) and the viewer's data scripts into
ASSETS_DIR and the page into HTML_FILE; the command then moves both into
place. Needs Debian's python3-matplotlib and python3-numpy, hence
/usr/bin/python3 rather than whatever python3 comes first on PATH.

Usage: surfscout_report.py MANIFEST ASSETS_DIR HTML_FILE
Exit codes: 0 written, 2 a file the command's validation does not read
(scene_mesh.ply's faces) is malformed; the message names the file.
"""

import base64
import html
import json
import math
import string
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: no display, no GUI toolkit
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

EXIT_BAD_INPUT = 2
# The page's assets folder, beside report.html.
ASSETS_NAME = "report_files"
PLOT_DPI = 110
# Curves over time: samples on the common time axis of a group's runs.
CURVE_SAMPLES = 200
# The viewer draws the trajectory as a polyline; more vertices add nothing visible.
MAX_TRAJECTORY_VERTICES = 50_000
# (key, title, whether it is 0 at t = 0: nothing is observed before the first
# frame, whereas an average over no points is undefined).
CURVE_METRICS = [
    ("surface_coverage", "surface coverage", True),
    ("explored_free_fraction", "explored free space", True),
    ("avg_confidence", "average confidence", False),
]
RUN_COLUMNS = [
    ("completion_time_s", "time [s]", "{:.0f}"),
    ("path_length_m", "path [m]", "{:.1f}"),
    ("surface_coverage", "surface cov.", "{:.3f}"),
    ("observable_coverage", "observable cov.", "{:.3f}"),
    ("avg_confidence", "avg. confidence", "{:.3f}"),
    ("explored_free_fraction", "explored free", "{:.3f}"),
    ("collisions", "collisions", "{:.0f}"),
    ("accuracy_rms_m", "accuracy RMS [m]", "{:.3f}"),
    ("wall_time_s", "wall time [s]", "{:.1f}"),
]


class InputError(Exception):
    """A malformed input file; the message names the file and the rule."""


# PLY scalar types (PLY 1.0 names and their aliases) as little-endian numpy types.
PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "<i2", "int16": "<i2", "ushort": "<u2", "uint16": "<u2",
    "int": "<i4", "int32": "<i4", "uint": "<u4", "uint32": "<u4",
    "float": "<f4", "float32": "<f4", "double": "<f8", "float64": "<f8",
}


def read_ply(path):
    """Elements of a binary little-endian PLY as {name: numpy structured array}.

    A list property (a face's vertex_indices) must hold the same count in every
    row, as the triangle meshes surfscout writes do; it becomes an (n, count)
    field.
    """
    data = path.read_bytes()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        raise InputError(f"{path}: not a PLY file (no 'ply' ... 'end_header' header)")
    elements = []
    for line in data[:end].decode("ascii", "replace").splitlines()[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format" and words[1:] != ["binary_little_endian", "1.0"]:
            raise InputError(f"{path}: format {' '.join(words[1:])}: expected binary_little_endian 1.0")
        if words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property":
            elements[-1][2].append(words[1:])
    offset = end + len(b"end_header\n")
    result = {}
    for name, count, properties in elements:
        fields = []
        for prop in properties:
            if prop[0] != "list":
                fields.append((prop[1], PLY_TYPES[prop[0]]))
                continue
            count_type, item_type, prop_name = PLY_TYPES[prop[1]], PLY_TYPES[prop[2]], prop[3]
            # Every row's list has the first row's length, checked below.
            first = offset + np.dtype(fields).itemsize
            list_size = int(np.frombuffer(data, count_type, 1, first)[0]) if count else 0
            fields += [(prop_name + "_count", count_type), (prop_name, item_type, (list_size,))]
        dtype = np.dtype(fields)
        if offset + count * dtype.itemsize > len(data):
            raise InputError(f"{path}: element '{name}' is truncated")
        rows = np.frombuffer(data, dtype, count, offset)
        for field in rows.dtype.names:
            if field.endswith("_count") and rows.size and np.any(rows[field] != rows[field][0]):
                raise InputError(f"{path}: element '{name}': lists of different lengths")
        result[name] = rows
        offset += count * dtype.itemsize
    return result


def read_points(path):
    """(n, 3) float32 positions and, when stored, (n,) float32 confidences."""
    vertex = read_ply(path)["vertex"]
    xyz = np.stack([vertex["x"], vertex["y"], vertex["z"]], axis=1).astype(np.float32)
    names = vertex.dtype.names
    confidence = vertex["confidence"].astype(np.float32) if "confidence" in names else None
    return xyz, confidence


def read_mesh(path):
    """(v, 3) float32 vertices and (t, 3) uint32 triangles of scene_mesh.ply."""
    elements = read_ply(path)
    vertex, face = elements.get("vertex"), elements.get("face")
    if vertex is None or face is None or "vertex_indices" not in face.dtype.names:
        raise InputError(f"{path}: expected a 'vertex' and a 'face' element with vertex_indices")
    xyz = np.stack([vertex["x"], vertex["y"], vertex["z"]], axis=1).astype(np.float32)
    triangles = face["vertex_indices"]
    if face.size and triangles.shape[1] != 3:
        raise InputError(f"{path}: faces have {triangles.shape[1]} vertices; expected triangles")
    if face.size and (triangles.min() < 0 or triangles.max() >= len(xyz)):
        raise InputError(f"{path}: a face refers to a vertex outside 0..{len(xyz) - 1}")
    return xyz, triangles.reshape(-1, 3).astype(np.uint32)


def read_trajectory(path):
    """(n, 5) array of t_s, x_m, y_m, z_m, yaw_rad."""
    rows = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return rows.reshape(-1, 5)


class Run:
    def __init__(self, root, entry):
        self.rel = entry["dir"]
        self.dir = root / self.rel
        self.scene = entry["scene"]
        self.group = entry["group"]
        self.seed = entry["seed"]
        self.sectors = entry["sectors"]
        self.has_low_confidence = entry["has_low_confidence"]
        self.has_scene_mesh = entry["has_scene_mesh"]
        self.metrics = json.loads((self.dir / "metrics.json").read_text())
        self.trajectory = read_trajectory(self.dir / "trajectory.csv")
        box = self.metrics["scene"]
        self.box_min = np.array(box["box_min_m"], dtype=float)
        self.box_max = np.array(box["box_max_m"], dtype=float)
        self.label = f"{self.scene} / {self.group}, seed {self.seed}"

    def curve(self, key, zero_at_start, along="t_s"):
        """(along, value) rows of a coverage-curve metric, along time or path
        length; from (0, 0) when zero_at_start."""
        points = [(p[along], p[key]) for p in self.metrics["coverage_curve"] if key in p and along in p]
        if zero_at_start and (not points or points[0][0] > 0):
            points.insert(0, (0.0, 0.0))
        return np.array(points, dtype=float).reshape(-1, 2)


def metric(run, key):
    """A scalar metric as a float; NaN where the run left it undefined (null) or did not write it."""
    value = run.metrics.get(key)
    return float("nan") if value is None else float(value)


def representative(runs):
    """The run whose surface coverage is nearest the group's median (lowest seed on ties)."""
    coverages = np.array([metric(r, "surface_coverage") for r in runs])
    if np.all(np.isnan(coverages)):
        return min(runs, key=lambda r: r.seed)
    distance = np.nan_to_num(np.abs(coverages - np.nanmedian(coverages)), nan=math.inf)
    return min(zip(distance, runs), key=lambda pair: (pair[0], pair[1].seed))[1]


def b64(array, dtype):
    return base64.b64encode(np.ascontiguousarray(array, dtype=dtype).tobytes()).decode("ascii")


def decimate(count, limit, rng):
    """Sorted indices of at most `limit` of `count` items, uniformly at random."""
    if count <= limit:
        return np.arange(count)
    return np.sort(rng.choice(count, size=limit, replace=False))


def write_data_script(path, key, payload):
    """A classic script that files payload under window.SURFSCOUT_DATA[key]."""
    path.write_text(
        "(window.SURFSCOUT_DATA = window.SURFSCOUT_DATA || {})"
        f"[{json.dumps(key)}] = {json.dumps(payload, separators=(',', ':'))};\n"
    )


def save(fig, assets, name):
    fig.savefig(assets / name, dpi=PLOT_DPI)
    plt.close(fig)
    return f"{ASSETS_NAME}/{name}"


def group_colors(groups):
    cmap = plt.get_cmap("tab10")
    return {g: cmap(i % 10) for i, g in enumerate(groups)}


def plot_coverage(scene, groups, assets, name):
    """Coverage metrics over time: per group the mean over seeds and the min-max band.

    A run that stopped keeps its final value, so groups whose runs end at
    different times share one time axis.
    """
    fig, axes = plt.subplots(1, len(CURVE_METRICS), figsize=(13, 3.6), constrained_layout=True)
    colors = group_colors(groups)
    for ax, (key, title, zero_at_start) in zip(axes, CURVE_METRICS):
        for group, runs in groups.items():
            curves = [r.curve(key, zero_at_start) for r in runs]
            if any(len(c) == 0 for c in curves):
                continue
            # From the first time every run has a value to the last run's end.
            t = np.linspace(max(c[0, 0] for c in curves), max(c[-1, 0] for c in curves), CURVE_SAMPLES)
            values = np.array([np.interp(t, c[:, 0], c[:, 1]) for c in curves])
            label = group if len(runs) == 1 else f"{group} (mean of {len(runs)}, min-max)"
            ax.plot(t, values.mean(axis=0), color=colors[group], label=label)
            if len(runs) > 1:
                ax.fill_between(t, values.min(axis=0), values.max(axis=0), color=colors[group], alpha=0.2)
        ax.set_title(f"{scene}: {title}")
        ax.set_xlabel("simulated time [s]")
        ax.set_xlim(left=0)
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="lower right")
    return save(fig, assets, name)


def plot_progress(scene, groups, assets, name):
    """Observable coverage against simulated time and against path length, per
    planner (mean over seeds): which planner models the surface faster, and
    whether it is by flying further or by flying better."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.6), sharey=True, constrained_layout=True)
    colors = group_colors(groups)
    for ax, (along, xlabel, scale) in zip(axes, [("t_s", "simulated time [min]", 1 / 60),
                                                   ("path_length_m", "path length [m]", 1.0)]):
        for group, runs in groups.items():
            curves = [r.curve("observable_coverage", True, along) for r in runs]
            if any(len(c) < 2 for c in curves):
                continue  # written before the curve recorded path lengths
            x = np.linspace(0, max(c[-1, 0] for c in curves), CURVE_SAMPLES)
            values = np.array([np.interp(x, c[:, 0], c[:, 1]) for c in curves])
            ax.plot(x * scale, values.mean(axis=0), color=colors[group], label=group)
        ax.set_xlabel(xlabel)
        ax.set_xlim(left=0)
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("observable coverage")
    axes[0].set_title(f"{scene}: observable coverage per minute")
    axes[1].set_title(f"{scene}: ... and per metre flown")
    axes[0].legend(fontsize=8, loc="lower right")
    return save(fig, assets, name)


def pose_error(run):
    """The largest distance between the robot's estimate and the truth, metres (0 before
    the estimator existed)."""
    return float(run.metrics.get("pose", {}).get("max_position_error_m", 0.0))


def plot_accuracy(scene, groups, assets, name):
    """Reconstruction accuracy and observable coverage against the run's localization
    drift, one marker per run, one colour per planner: a drifting map that still "covers"
    the surface shows as a displaced copy here. None when no run drifted."""
    runs = [r for group_runs in groups.values() for r in group_runs]
    if not any(pose_error(r) > 0 for r in runs):
        return None
    planners = sorted({r.metrics.get("planner", "?") for r in runs})
    colors = group_colors(planners)
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.6), constrained_layout=True)
    for ax, (key, ylabel) in zip(axes, [("accuracy_rms_m", "accuracy RMS [m]"),
                                        ("observable_coverage", "observable coverage")]):
        for planner in planners:
            mine = [r for r in runs if r.metrics.get("planner", "?") == planner]
            ax.scatter([pose_error(r) for r in mine], [metric(r, key) for r in mine],
                       color=colors[planner], label=planner, s=18)
        ax.set_xlabel("largest localization error [m]")
        ax.set_ylabel(ylabel)
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
    axes[0].set_title(f"{scene}: accuracy against drift")
    axes[1].set_title(f"{scene}: coverage against drift")
    axes[0].legend(fontsize=8, loc="upper left")
    return save(fig, assets, name)


MODE_FIGURES = [("time_s", "simulated time [min]", 1 / 60), ("path_m", "path [m]", 1.0),
                ("new_surface_m2", "new reconstructed surface [m²]", 1.0)]


def plot_modes(scene, groups, assets, name):
    """Where the minutes went: per planner mode (metrics.json "modes"), the
    time, metres and new reconstructed surface, mean over seeds."""
    modes = sorted({m for runs in groups.values() for r in runs for m in r.metrics.get("modes", {})})
    if not modes:
        return None
    fig, axes = plt.subplots(1, len(MODE_FIGURES), figsize=(13, 0.9 + 0.35 * len(modes) * max(1, len(groups) / 2)),
                             sharey=True, constrained_layout=True)
    colors = group_colors(groups)
    height = 0.8 / len(groups)
    for ax, (key, xlabel, scale) in zip(axes, MODE_FIGURES):
        for i, (group, runs) in enumerate(groups.items()):
            values = [np.mean([r.metrics.get("modes", {}).get(m, {}).get(key, 0.0) for r in runs]) * scale
                      for m in modes]
            y = np.arange(len(modes)) + (i - (len(groups) - 1) / 2) * height
            ax.barh(y, values, height=height, color=colors[group], label=group)
        ax.set_xlabel(xlabel)
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(np.arange(len(modes)), modes, fontsize=8)
    axes[0].invert_yaxis()
    axes[0].set_title(f"{scene}: where the minutes went")
    axes[0].legend(fontsize=8)
    return save(fig, assets, name)


def plot_histogram(scene, groups, assets, name):
    """Share of reconstructed points per confidence bin (Song & Jo 2018, Fig. 8), mean over seeds."""
    fig, ax = plt.subplots(figsize=(7, 3.6), constrained_layout=True)
    colors = group_colors(groups)
    all_runs = [r for group_runs in groups.values() for r in group_runs]
    bins = len(all_runs[0].metrics["confidence_histogram"])
    for r in all_runs:
        if len(r.metrics["confidence_histogram"]) != bins:
            raise InputError(f"{r.dir / 'metrics.json'}: confidence_histogram has "
                             f"{len(r.metrics['confidence_histogram'])} bins, "
                             f"{all_runs[0].dir / 'metrics.json'} {bins}")
    width = 0.8 / len(groups)
    for i, (group, runs) in enumerate(groups.items()):
        shares = []
        for r in runs:
            counts = np.array(r.metrics["confidence_histogram"], dtype=float)
            shares.append(counts / counts.sum() if counts.sum() > 0 else counts)
        x = np.arange(bins) + (i - (len(groups) - 1) / 2) * width
        ax.bar(x, np.mean(shares, axis=0), width=width, color=colors[group], label=group)
    ax.set_xticks(np.arange(bins), [f"{b / bins:.1f}-{(b + 1) / bins:.1f}" for b in range(bins)], fontsize=7)
    ax.set_xlabel("confidence")
    ax.set_ylabel("share of reconstructed points")
    ax.set_title(f"{scene}: confidence histogram")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    return save(fig, assets, name)


def cpu_split(metrics):
    """(run-loop modules, parts of planning) of cpu_time_s: the planner.* entries
    are parts of 'planning', so they are split off rather than drawn beside it,
    with what they do not account for as 'other'."""
    cpu = metrics["cpu_time_s"]
    modules = {k: v for k, v in cpu.items() if not k.startswith("planner.")}
    parts = {k[len("planner."):]: v for k, v in cpu.items() if k.startswith("planner.")}
    if "planning" in modules:
        # A planner that reports no parts spent all of it in "other".
        parts["other"] = parts.get("other", 0.0) + max(0.0, modules["planning"] - sum(parts.values()))
    return modules, parts


def plot_cpu(scene, groups, assets, name):
    """CPU seconds per run-loop module and, beside them, 'planning' split into
    the planner's parts; means over seeds."""
    split = {g: [cpu_split(r.metrics) for r in runs] for g, runs in groups.items()}
    panels = [("run loop", 0), ("planning, by part", 1)]
    rows = [sorted({m for runs in split.values() for s in runs for m in s[i]}) for _, i in panels]
    shown = [(title, i, names) for (title, i), names in zip(panels, rows) if names]
    if not shown:
        shown = [("run loop (no CPU times recorded)", 0, [])]
    tallest = max(1, max(len(names) for _, _, names in shown))
    fig, axes = plt.subplots(1, len(shown), squeeze=False, constrained_layout=True,
                             figsize=(5.5 * len(shown), 0.7 + 0.32 * tallest * max(1, len(groups) / 2)))
    colors = group_colors(groups)
    height = 0.8 / len(groups)
    for ax, (title, i, names) in zip(axes[0], shown):
        for j, (group, runs) in enumerate(split.items()):
            seconds = [np.mean([s[i].get(m, 0.0) for s in runs]) for m in names]
            y = np.arange(len(names)) + (j - (len(groups) - 1) / 2) * height
            ax.barh(y, seconds, height=height, color=colors[group], label=group)
        ax.set_yticks(np.arange(len(names)), names, fontsize=8)
        ax.invert_yaxis()
        ax.set_xlabel("CPU time [s]")
        ax.set_title(f"{scene}: {title}")
        ax.grid(axis="x", alpha=0.3)
    if any(names for _, _, names in shown):
        axes[0][0].legend(fontsize=8)
    return save(fig, assets, name)


def plot_views(run, mesh, assets, name):
    """Top-down (x-y) and side (x-z, y-z) views: the mesh, the box, the sectors, the path by time."""
    views = [("top view", 0, 1), ("side view (looking along +y)", 0, 2), ("side view (looking along -x)", 1, 2)]
    spans = run.box_max - run.box_min
    ratios = [spans[a] for _, a, _ in views]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2), width_ratios=ratios, constrained_layout=True)
    t = run.trajectory[:, 0]
    for ax, (title, a, b) in zip(axes, views):
        if mesh is not None:
            xyz, triangles = mesh
            ax.add_collection(PolyCollection(xyz[triangles][:, :, [a, b]], facecolors="0.55",
                                             edgecolors="none", alpha=0.25, rasterized=True))
        for s in run.sectors:
            ax.add_patch(Rectangle((s[a], s[b]), s[a + 3] - s[a], s[b + 3] - s[b], fill=False,
                                   edgecolor="#4a6fa5", linewidth=0.6, linestyle=":"))
        ax.add_patch(Rectangle((run.box_min[a], run.box_min[b]), spans[a], spans[b], fill=False,
                               edgecolor="black", linewidth=1.2))
        path = run.trajectory[:, [1 + a, 1 + b]]
        if len(path) > 1:
            segments = LineCollection(np.stack([path[:-1], path[1:]], axis=1), cmap="plasma", linewidth=1.4)
            segments.set_array(t[1:])
            ax.add_collection(segments)
        if len(path):
            ax.plot(*path[0], marker="o", color="green", markersize=6)
        margin = 0.03 * spans.max()
        ax.set_xlim(run.box_min[a] - margin, run.box_max[a] + margin)
        ax.set_ylim(run.box_min[b] - margin, run.box_max[b] + margin)
        ax.set_aspect("equal")
        ax.set_xlabel("xyz"[a] + " [m]")
        ax.set_ylabel("xyz"[b] + " [m]")
        ax.set_title(title, fontsize=9)
    if len(t) > 1:
        fig.colorbar(segments, ax=axes, label="simulated time [s]", shrink=0.8)
    fig.suptitle(f"{run.label}: trajectory", fontsize=10)
    return save(fig, assets, name)


def viewer_payload(run, max_points):
    rng = np.random.default_rng(0)  # the same points of a run on every report
    xyz, confidence = read_points(run.dir / "surface.ply")
    keep = decimate(len(xyz), max_points, rng)
    low = np.zeros((0, 3), np.float32)
    if run.has_low_confidence:
        low, _ = read_points(run.dir / "low_confidence.ply")
    path = run.trajectory[:, 1:4]
    path = path[decimate(len(path), MAX_TRAJECTORY_VERTICES, rng)]
    if confidence is None:
        confidence = np.full(len(xyz), np.nan, np.float32)
    payload = {
        "box_min": run.box_min.tolist(),
        "box_max": run.box_max.tolist(),
        "sectors": run.sectors,
        "trajectory": b64(path, "<f4"),
        "surface_xyz": b64(xyz[keep], "<f4"),
        "surface_confidence": b64(confidence[keep], "<f4"),
        "low_confidence_xyz": b64(low, "<f4"),
    }
    shown = "" if len(keep) == len(xyz) else f" ({len(keep):,} shown)"
    caption = (f"{run.label}: {len(xyz):,} surface points{shown}, {len(low):,} low-confidence targets, "
               f"{len(run.trajectory):,} trajectory samples")
    return payload, caption


def fmt(value, pattern):
    return pattern.format(value) if math.isfinite(value) else "n/a"


def table(headers, rows):
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def runs_table(runs, link):
    headers = ["scene", "planner", "seed"] + [h for _, h, _ in RUN_COLUMNS] + ["stopped by"]
    rows = []
    for r in runs:
        seed = f'<a href="{html.escape(r.rel)}/">{r.seed}</a>' if link else str(r.seed)
        rows.append([html.escape(r.scene), html.escape(r.group), seed]
                    + [fmt(metric(r, k), p) for k, _, p in RUN_COLUMNS]
                    + [html.escape(r.metrics["terminated_by"])])
    return table(headers, rows)


def summary_table(by_scene):
    headers = ["scene", "planner", "seeds"] + [h + " (mean ± sd)" for _, h, _ in RUN_COLUMNS]
    rows = []
    for scene, groups in by_scene.items():
        for group, runs in groups.items():
            cells = []
            for key, _, pattern in RUN_COLUMNS:
                values = np.array([metric(r, key) for r in runs])
                # The sample SD, as summary.md's: one run has none.
                sd = values.std(ddof=1) if len(values) > 1 else math.nan
                cells.append(f"{fmt(values.mean(), pattern)} ± {fmt(sd, pattern)}")
            rows.append([html.escape(scene), html.escape(group), str(len(runs))] + cells)
    return table(headers, rows)


def figure(src, caption):
    return f'<figure><img src="{html.escape(src)}" alt="{html.escape(caption)}"><figcaption>{html.escape(caption)}</figcaption></figure>'


def main(argv):
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return EXIT_BAD_INPUT
    manifest_file, assets, html_file = Path(argv[1]), Path(argv[2]), Path(argv[3])
    manifest = json.loads(manifest_file.read_text())
    root = Path(manifest["root"])
    runs = [Run(root, entry) for entry in manifest["runs"]]
    by_scene = defaultdict(lambda: defaultdict(list))
    for r in runs:
        by_scene[r.scene][r.group].append(r)
    views, sections = [], []
    mesh_keys = {}
    for s, (scene, groups) in enumerate(by_scene.items()):
        plots = [
            figure(plot_coverage(scene, groups, assets, f"coverage_{s}.png"), f"{scene}: coverage over time"),
            figure(plot_histogram(scene, groups, assets, f"confidence_{s}.png"), f"{scene}: confidence histogram"),
            figure(plot_cpu(scene, groups, assets, f"cpu_{s}.png"),
                   f"{scene}: CPU time per module, and planning by part"),
            figure(plot_progress(scene, groups, assets, f"progress_{s}.png"),
                   f"{scene}: observable coverage against time and path length"),
        ]
        modes_plot = plot_modes(scene, groups, assets, f"modes_{s}.png")
        if modes_plot:
            plots.append(figure(modes_plot, f"{scene}: time, path and new surface per planner mode"))
        accuracy_plot = plot_accuracy(scene, groups, assets, f"accuracy_{s}.png")
        if accuracy_plot:
            plots.append(figure(accuracy_plot, f"{scene}: accuracy and coverage against localization drift"))
        for g, (group, group_runs) in enumerate(groups.items()):
            run = representative(group_runs)
            mesh = read_mesh(run.dir / "scene_mesh.ply") if run.has_scene_mesh else None
            key = f"run_{s}_{g}"
            payload, caption = viewer_payload(run, manifest["max_viewer_points"])
            write_data_script(assets / f"{key}.js", key, payload)
            view = {"key": key, "data": f"{ASSETS_NAME}/{key}.js", "label": run.label, "caption": caption}
            if mesh is not None:
                mesh_key = mesh_keys.setdefault(scene, f"mesh_{s}")
                if not (assets / f"{mesh_key}.js").exists():
                    write_data_script(assets / f"{mesh_key}.js", mesh_key,
                                      {"positions": b64(mesh[0], "<f4"), "indices": b64(mesh[1], "<u4")})
                view.update(mesh_key=mesh_key, mesh=f"{ASSETS_NAME}/{mesh_key}.js")
            views.append(view)
            plots.append(figure(plot_views(run, mesh, assets, f"views_{s}_{g}.png"), f"{run.label}: trajectory"))
        sections.append(f'<h3>{html.escape(scene)}</h3><div class="plots">{"".join(plots)}</div>')

    sweep = manifest["kind"] == "sweep"
    tables = ""
    if sweep:
        links = " ".join(f'<a href="{html.escape(f)}">{html.escape(f)}</a>' for f in manifest["sweep_files"])
        tables += "<h2>Summary per scene and planner</h2>" + summary_table(by_scene)
        if links:
            tables += f"<p>Sweep files: {links}</p>"
    tables += "<h2>Runs</h2>" + runs_table(runs, link=sweep)
    if sweep:
        tables += ("<p>The 3D viewer and the trajectory plots show, per scene and planner, the run whose "
                   "surface coverage is nearest the median of its seeds.</p>")
    revisions = sorted({r.metrics["git_revision"] for r in runs})
    template = string.Template((Path(__file__).with_name("report_template.html")).read_text())
    page = template.substitute(
        title=html.escape(manifest["title"]),
        kind="sweep" if sweep else "run",
        source=html.escape(str(root)),
        runs=len(runs),
        revisions=html.escape(", ".join(revisions)),
        tables=tables,
        plots="".join(sections),
        views=json.dumps(views).replace("</", "<\\/"),
        assets=ASSETS_NAME,
    )
    html_file.write_text(page)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except InputError as error:
        print(f"report: {error}", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)
