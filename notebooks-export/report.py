#!/usr/bin/python3
"""The evaluation report: plots and a Markdown page from stripe-eval and Google Benchmark JSON.

    /usr/bin/python3 notebooks-export/report.py --eval EVAL.json --sweep SWEEP.csv ... \
        --bench BENCH.json ... --out notebooks-export/report

Every input is optional; each plot is drawn from what is given. Writes OUT/report.md and its
PNG images. Uses Debian's python3-matplotlib and python3-numpy only.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"report.py: {path}: {e}")


def sweep_heatmap(rows, matcher, out):
    """F1 over the weight simplex (alpha_x, alpha_y; alpha_length = 1 - both), paper's marked."""
    pts = [(float(r["alpha_x"]), float(r["alpha_y"]), float(r["f1"])) for r in rows
           if r["matcher"] == matcher]
    if not pts:
        return None
    ax_, ay_, f1 = (np.array(v) for v in zip(*pts))
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    sc = ax.scatter(ax_, ay_, c=f1, cmap="viridis", s=140, marker="s")
    fig.colorbar(sc, ax=ax, label="pair F1")
    best = int(np.argmax(f1))
    ax.plot([0.3], [0.3], "r*", ms=16, label="paper (0.3, 0.3, 0.4)")
    ax.plot([ax_[best]], [ay_[best]], "wo", ms=10, mec="k",
            label=f"best ({ax_[best]:.2f}, {ay_[best]:.2f}, {1 - ax_[best] - ay_[best]:.2f}): "
                  f"F1 {f1[best]:.4f}")
    ax.set_xlabel("alpha x position")
    ax.set_ylabel("alpha y position  (alpha length = 1 - both)")
    ax.set_title(f"{matcher}: F1 over the weight simplex")
    ax.legend(loc="upper right", fontsize=8)
    name = f"sweep-{matcher}.png"
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)
    plt.close(fig)
    return name, (ax_[best], ay_[best], f1[best]), len(pts)


def precision_recall(evals, out):
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    for label, data in evals:
        for r in data["results"]:
            ax.plot(r["recall"], r["precision"], "o", ms=8)
            right = r["recall"] > 0.6  # labels of points near the right edge go to their left
            ax.annotate(f"{r['matcher']} ({label})", (r["recall"], r["precision"]),
                        fontsize=8, xytext=(-6 if right else 6, 4), textcoords="offset points",
                        ha="right" if right else "left")
    ax.axhline(0.98, color="grey", lw=0.8, ls="--")
    ax.axvline(0.95, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("pair recall")
    ax.set_ylabel("pair precision")
    ax.set_title("matchers against truth (goal: the dashed corner)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "precision-recall.png"), dpi=110)
    plt.close(fig)
    return "precision-recall.png"


def frame_time(evals, out):
    """The whole frame's time (extraction + each stage) per scene against its segment count."""
    fig, ax = plt.subplots(figsize=(5.5, 4))
    drawn = False
    for label, data in evals:
        per = data.get("per_scene", [])
        if not per:
            continue
        for k, r0 in enumerate(per[0]["results"]):
            xs, ys = [], []
            for scene in per:
                r = scene["results"][k]
                t = r["timing_ms"]
                xs.append(scene["segments"])
                ys.append(scene["extraction_ms"] + t["matching"] + t["triangulation"] +
                          t["segmentation"])
            ax.plot(xs, ys, "o", ms=4, alpha=0.7, label=f"{r0['matcher']} ({label})")
            drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("stripe segments in the frame (left + right)")
    ax.set_ylabel("ms per frame (one core, in stripe-eval)")
    ax.set_title("time per frame against segment count")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "frame-time.png"), dpi=110)
    plt.close(fig)
    return "frame-time.png"


def medians(bench):
    """name -> median real time in microseconds (aggregates when present, else the runs)."""
    out = {}
    for b in bench.get("benchmarks", []):
        unit = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b.get("time_unit", "ns")]
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = b.get("run_name", b["name"])
        out[name] = b["real_time"] * unit
    return out


def bench_plots(benches, out):
    times = {}
    for b in benches:
        times.update(medians(b))
    pictures, table = [], []
    frame = {k: v for k, v in times.items() if k.startswith("BM_PerceptionFrame")}
    cv_bm, cv_sgbm = times.get("BM_OpenCvStereoBM"), times.get("BM_OpenCvStereoSGBM")
    if frame and cv_bm:
        labels = {"0": "paper", "1": "assignment", "2": "ordered"}
        names = [f"frame ({labels.get(k.split('/')[-1], k)})" for k in frame]
        values = list(frame.values())
        if cv_bm:
            names.append("OpenCV StereoBM")
            values.append(cv_bm)
        if cv_sgbm:
            names.append("OpenCV StereoSGBM")
            values.append(cv_sgbm)
        fig, ax = plt.subplots(figsize=(6.5, 3.5))
        ax.barh(names, [v / 1000 for v in values], color=["C0"] * len(frame) + ["C3", "C1"])
        ax.set_xscale("log")
        ax.set_xlabel("ms per 640x486 stereo pair, one core (median)")
        for i, v in enumerate(values):
            ax.text(v / 1000, i, f" {v / 1000:.2f}", va="center", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "frame-vs-opencv.png"), dpi=110)
        plt.close(fig)
        pictures.append("frame-vs-opencv.png")
        for k, v in frame.items():
            row = [labels.get(k.split("/")[-1], k), f"{v / 1000:.2f}"]
            row.append(f"{cv_bm / v:.1f}x" if cv_bm else "")
            row.append(f"{cv_sgbm / v:.1f}x" if cv_sgbm else "")
            table.append(row)
    scaling = {}
    for k, v in times.items():
        if k.startswith("BM_Scaling_Realistic_WorkingVolume/"):
            parts = dict(p.split(":") for p in k.split("/")[1:])
            scaling.setdefault(int(parts["matcher"]), []).append((int(parts["n"]), v))
    if scaling:
        fig, ax = plt.subplots(figsize=(5.5, 4))
        for m, pts in sorted(scaling.items()):
            pts.sort()
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-",
                      label=["paper", "assignment", "ordered"][m])
        ax.set_xlabel("segments per image (S = T)")
        ax.set_ylabel("matching time, microseconds")
        ax.set_title("matching time against segment count")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, "scaling.png"), dpi=110)
        plt.close(fig)
        pictures.append("scaling.png")
    return pictures, table, times


def robustness(items, out):
    """Pair F1 and 3D RMS against each swept parameter, one line per matcher."""
    by_param = {}
    for item in items:
        param, value, path = item.split("=", 2)
        by_param.setdefault(param, []).append((float(value), load_json(path)))
    pictures = []
    for param, runs in by_param.items():
        runs.sort(key=lambda r: r[0])
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.5))
        matchers = sorted({r["matcher"] for _, d in runs for r in d["results"]})
        for m in matchers:
            xs, f1, rms = [], [], []
            for value, d in runs:
                for r in d["results"]:
                    if r["matcher"] == m:
                        xs.append(value)
                        f1.append(r["f1"])
                        rms.append(1000 * r.get("rms_3d_1m_m", r["rms_3d_m"]))
            a1.plot(xs, f1, "o-", label=m)
            a2.plot(xs, rms, "o-", label=m)
        a1.set_xlabel(param)
        a1.set_ylabel("pair F1")
        a2.set_xlabel(param)
        a2.set_ylabel("3D RMS about 1 m, mm")
        a1.legend()
        fig.suptitle(f"against {param} ({runs[0][1]['scenes']} scenes a level)")
        fig.tight_layout()
        name = f"robust-{param}.png"
        fig.savefig(os.path.join(out, name), dpi=110)
        plt.close(fig)
        pictures.append(name)
    return pictures


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--eval", action="append", default=[], help="stripe-eval JSON (LABEL=FILE)")
    p.add_argument("--sweep", action="append", default=[], help="stripe-eval --sweep CSV")
    p.add_argument("--bench", action="append", default=[], help="benchmark JSON")
    p.add_argument("--robust", action="append", default=[],
                   help="PARAM=VALUE=stripe-eval JSON: one level of a robustness curve")
    p.add_argument("--out", required=True, help="report folder")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    md = ["# Evaluation report", ""]
    evals = []
    for item in a.eval:
        label, _, path = item.rpartition("=")
        evals.append((label or os.path.basename(path), load_json(path)))
    if evals:
        md += ["## Matchers against truth", "",
               "| set | matcher | weights | precision | recall | F1 | points P / R | 3D RMS "
               "(all / ~1 m) | objects whole | scenes whole |",
               "|---|---|---|---|---|---|---|---|---|---|"]
        for label, data in evals:
            for r in data["results"]:
                b = r.get("blobs", {})
                md.append(
                    f"| {label} ({data['scenes']} scenes) | {r['matcher']} | "
                    f"{', '.join(f'{w:.2f}' for w in r['weights'])} | {r['precision']:.4f} | "
                    f"{r['recall']:.4f} | {r['f1']:.4f} | {r['points']['precision']:.3f} / "
                    f"{r['points']['recall']:.3f} | {1000 * r['rms_3d_m']:.2f} / "
                    f"{1000 * r.get('rms_3d_1m_m', 0):.2f} mm | "
                    f"{b.get('whole', '-')} / {b.get('objects', '-')} | "
                    f"{b.get('scenes_whole', '-')} / {b.get('scenes', '-')} |")
        md += ["", f"![precision and recall]({precision_recall(evals, a.out)})", ""]
        picture = frame_time(evals[:1], a.out)
        if picture:
            md += ["Time per frame of each scene (stripe-eval runs scenes on both cores at once, so "
                   "these run slower than the one-core benchmark below):", "",
                   f"![time per frame]({picture})", ""]
    for path in a.sweep:
        try:
            with open(path) as f:
                rows = list(csv.DictReader(f))
        except OSError as e:
            sys.exit(f"report.py: {path}: {e}")
        for matcher in sorted({r["matcher"] for r in rows}):
            got = sweep_heatmap(rows, matcher, a.out)
            if got:
                name, (bx, by, bf), n = got
                md += [f"## Weight sweep: {matcher} ({os.path.basename(path)}, {n} triples)", "",
                       f"Best: ({bx:.2f}, {by:.2f}, {1 - bx - by:.2f}), F1 {bf:.4f}.", "",
                       f"![{matcher} sweep]({name})", ""]
    if a.robust:
        md += ["## Robustness", ""] + [f"![{p}]({p})" for p in robustness(a.robust, a.out)] + [""]
    if a.bench:
        pictures, table, _ = bench_plots([load_json(b) for b in a.bench], a.out)
        md += ["## Speed (one core, medians)", ""]
        if table:
            md += ["| frame | ms | vs StereoBM | vs StereoSGBM |", "|---|---|---|---|"]
            md += ["| " + " | ".join(r) + " |" for r in table]
            md.append("")
        md += [f"![{p}]({p})" for p in pictures] + [""]
    with open(os.path.join(a.out, "report.md.tmp"), "w") as f:
        f.write("\n".join(md) + "\n")
    os.replace(os.path.join(a.out, "report.md.tmp"), os.path.join(a.out, "report.md"))
    print(f"report: {os.path.join(a.out, 'report.md')}")


if __name__ == "__main__":
    main()
