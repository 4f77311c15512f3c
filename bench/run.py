#!/usr/bin/env python3
"""Runs the whole bench: the paper's Table 1 (bench/table1), nrplanar against Pinocchio and MuJoCo (bench/compare)
and instruction counts per joint (callgrind), then writes bench/results/<date>-<cpu>.{md,json,png} and prints the
Markdown.

    python3 bench/run.py                 # everything: venv with pin + mujoco, build, run, report
    python3 bench/run.py --quick         # short timings (a smoke test, ~1 min of running)
    python3 bench/run.py --no-compare    # only nrplanar (no venv, no downloads)

Pinocchio and MuJoCo come from their PyPI wheels (pin ships Pinocchio's C++ headers under
site-packages/cmeel.prefix, mujoco ships libmujoco.so and its headers), installed into a separate venv
(build/bench-venv by default), which also provides matplotlib for the plot. Needs cmake >= 3.21, ninja, a C++17
compiler, Eigen 3.4 and Google Benchmark (Debian: libeigen3-dev libbenchmark-dev); valgrind is optional.
"""
import argparse
import datetime
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(ROOT, "bench", "results")


def log(*a):
    print("[bench]", *a, file=sys.stderr, flush=True)


def run(cmd, **kw):
    log("$", " ".join(cmd))
    return subprocess.run(cmd, check=True, **kw)


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def slug(s):
    s = re.sub(r"\((R|TM|tm|r)\)", "", s)
    s = re.sub(r"\b(CPU|Processor|processor)\b", "", s)
    s = re.sub(r"[^A-Za-z0-9.]+", "-", s).strip("-").lower()
    return s or "cpu"


def venv_python(venv):
    return os.path.join(venv, "bin", "python")


def setup_venv(venv, packages):
    """Creates `venv` (if needed) and pip-installs `packages` into it; returns its site-packages."""
    py = venv_python(venv)
    if not os.path.exists(py):
        run([sys.executable, "-m", "venv", venv])
    probe = "import importlib.util as u, sys; sys.exit(0 if all(u.find_spec(m) for m in %r) else 1)" % (
        ["pinocchio", "mujoco", "matplotlib"],)
    if subprocess.run([py, "-c", probe]).returncode != 0:
        run([py, "-m", "pip", "install", "--quiet", *packages])
    out = subprocess.run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], check=True,
                         capture_output=True, text=True)
    return out.stdout.strip()


def configure_and_build(args, site):
    build = os.path.join(ROOT, args.build_dir)
    cmd = ["cmake", "-S", ROOT, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
           "-DNRPLANAR_BUILD_TESTS=OFF", "-DNRPLANAR_BUILD_EXAMPLES=OFF", "-DNRPLANAR_BUILD_PYTHON=OFF",
           "-DNRPLANAR_BUILD_BENCH=ON", "-DNRPLANAR_NATIVE=" + ("ON" if args.native else "OFF")]
    if site:
        cmd += ["-DNRPLANAR_PINOCCHIO_PREFIX=" + os.path.join(site, "cmeel.prefix"),
                "-DNRPLANAR_MUJOCO_DIR=" + os.path.join(site, "mujoco")]
    else:
        cmd += ["-DNRPLANAR_PINOCCHIO_PREFIX=", "-DNRPLANAR_MUJOCO_DIR="]
    run(cmd, stdout=subprocess.DEVNULL)
    targets = ["table1", "callgrind_driver"] + (["compare"] if site else [])
    run(["cmake", "--build", build, "-j", str(args.jobs), "--target", *targets])
    return os.path.join(build, "bench")


def gbench_flags(args):
    return ["--benchmark_min_time=%g" % args.min_time, "--benchmark_repetitions=%d" % args.repetitions,
            "--benchmark_report_aggregates_only=false", "--benchmark_color=false"] + (
        ["--benchmark_filter=" + args.filter] if args.filter else [])


def run_table1(bindir, tmp, args):
    md, js = os.path.join(tmp, "table1.md"), os.path.join(tmp, "table1.json")
    run([os.path.join(bindir, "table1"), "--table_md=" + md, "--table_json=" + js] + gbench_flags(args),
        stdout=subprocess.DEVNULL if not args.verbose else None)
    with open(md) as f, open(js) as g:
        return f.read(), json.load(g)


def run_compare(bindir, tmp, args):
    exe = os.path.join(bindir, "compare")
    if not os.path.exists(exe):
        return None, None
    md, js = os.path.join(tmp, "compare.md"), os.path.join(tmp, "compare.json")
    p = subprocess.run([exe, "--compare_md=" + md, "--compare_json=" + js] + gbench_flags(args),
                       stdout=None if args.verbose else subprocess.PIPE, text=True)
    if p.returncode != 0:
        if p.stdout:
            print(p.stdout)
        raise SystemExit("bench: compare failed (rc %d): the libraries disagree or a run broke" % p.returncode)
    with open(md) as f, open(js) as g:
        return f.read(), json.load(g)


def instructions_per_joint(bindir, algorithms, n=100, k1=20, k2=220):
    """Instructions per call and per joint from callgrind: (Ir(K2) - Ir(K1)) / (K2 - K1) / n."""
    valgrind = shutil.which("valgrind")
    if not valgrind:
        return None, "valgrind not found (apt-get install -y valgrind); skipped"
    exe = os.path.join(bindir, "callgrind_driver")
    out = {}
    for algo in algorithms:
        ir = []
        for k in (k1, k2):
            p = subprocess.run([valgrind, "--tool=callgrind", "--callgrind-out-file=/dev/null", exe, algo, str(n),
                                str(k)], capture_output=True, text=True)
            m = re.search(r"Collected\s*:\s*(\d+)", p.stderr)
            if p.returncode != 0 or not m or "checksum" not in p.stdout:
                return None, "callgrind failed for %s: %s" % (algo, p.stderr.strip().splitlines()[-1:] or p.returncode)
            ir.append(int(m.group(1)))
        per_call = (ir[1] - ir[0]) / (k2 - k1)
        out[algo] = {"n": n, "instructions_per_call": per_call, "instructions_per_joint": per_call / n}
    return out, None


def _annotate(valgrind, annotate, exe, algo, n, k):
    """{(file, source line or function): instructions} of one callgrind run (self cost)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "cg.out")
        p = subprocess.run([valgrind, "--tool=callgrind", "--callgrind-out-file=" + out, exe, algo, str(n), str(k)],
                           capture_output=True)
        if p.returncode != 0 or not os.path.exists(out):
            return None
        text = subprocess.run([annotate, "--auto=yes", "--inclusive=no", out], capture_output=True,
                              text=True).stdout
    cost, current = {}, None
    for line in text.splitlines():
        m = re.match(r"^-- Auto-annotated source: (.*)$", line)
        if m:
            current = os.path.basename(m.group(1).strip())
            continue
        m = re.match(r"^\s*([\d,]+) \(\s*[\d.]+%\)\s{2,}(.*)$", line)
        if m and current and not m.group(2).startswith("=>") and "events annotated" not in m.group(2):
            key = (current, m.group(2).strip())
            cost[key] = cost.get(key, 0) + int(m.group(1).replace(",", ""))
    # libm's sin and cos are functions without our source lines
    for c, name in re.findall(r"^\s*([\d,]+) \(\s*[\d.]+%\)\s+\S*s_sin\.c:(__\w+)", text, re.M):
        cost[("libm", name)] = cost.get(("libm", name), 0) + int(c.replace(",", ""))
    return cost


def profile(bindir, algo, n=100, k1=20, k2=220, top=8):
    """The hottest source lines of one call of `algo` at size n (callgrind self cost of K2 calls minus K1 calls,
    so the set-up drops out), as text lines, or None."""
    valgrind, annotate = shutil.which("valgrind"), shutil.which("callgrind_annotate")
    if not valgrind or not annotate:
        return None
    exe = os.path.join(bindir, "callgrind_driver")
    a, b = _annotate(valgrind, annotate, exe, algo, n, k1), _annotate(valgrind, annotate, exe, algo, n, k2)
    if not a or not b:
        return None
    diff = sorted(((v - a.get(key, 0)) / (k2 - k1), key) for key, v in b.items())
    diff.reverse()
    total = sum(c for c, _ in diff if c > 0)
    out = ["%s, n = %d: %.0f instructions per call (%.0f per joint), by source line:" % (algo, n, total, total / n)]
    for c, (f, code) in diff[:top]:
        out.append("  %5.1f%%  %6.1f per joint  %-16s %s" % (100.0 * c / total, c / n, f, code[:90]))
    return out


def plot(table1, compare, png, python):
    """Log-log time vs n. Left: every nrplanar algorithm (dynamic N solid, fixed N dotted, same colour). Right: the
    compared operations, one colour per operation, one line style per library."""
    left, right = [], []
    for i, a in enumerate(table1["algorithms"]):
        rows = a["rows"]
        left.append({"label": a["name"], "x": [r["n"] for r in rows], "y": [r["dynamic_ns"] for r in rows],
                     "style": "-", "color": (2 * i) % 20 + (2 * i) // 20})
        fixed = [r for r in rows if r.get("fixed_ns") is not None]
        if fixed:
            left.append({"label": None, "x": [r["n"] for r in fixed], "y": [r["fixed_ns"] for r in fixed],
                         "style": ":", "color": (2 * i) % 20 + (2 * i) // 20})
    if compare:
        pts = {}
        for t in compare["times"]:
            lib, op, n = t["name"].split("/")
            pts.setdefault((lib, op), []).append((int(n), t["ns"]))
        ops = ["rnea", "crba", "aba", "nle", "all", "rnea_derivatives", "aba_derivatives"]
        styles = {"nrplanar": "-", "pinocchio": "--", "mujoco": ":"}
        for (lib, op), p in sorted(pts.items()):
            p.sort()
            right.append({"label": "%s %s" % (lib, op), "x": [q[0] for q in p], "y": [q[1] for q in p],
                          "style": styles.get(lib, "-."), "color": 2 * ops.index(op) if op in ops else 19})
    spec = {"left": left, "right": right, "png": png, "cpu": cpu_name()}
    code = r'''
import json, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
spec = json.loads(sys.stdin.read())
panels = [("nrplanar algorithms (solid: dynamic N, dotted: fixed N)", spec["left"])]
if spec["right"]:
    panels.append(("vs Pinocchio (dashed) and MuJoCo (dotted)", spec["right"]))
fig, axes = plt.subplots(1, len(panels), figsize=(7 * len(panels), 6.5), squeeze=False)
cmap = plt.get_cmap("tab20")
for ax, (title, series) in zip(axes[0], panels):
    for s in series:
        pts = [(a, b) for a, b in zip(s["x"], s["y"]) if b is not None and b > 0]
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], s["style"], marker="o", ms=3,
                      color=cmap(s["color"] % 20), label=s["label"])
    ax.set_xlabel("n (joints)")
    ax.set_ylabel("CPU time per call [ns]")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
fig.suptitle("nrplanar bench, time per call vs n (%s)" % spec["cpu"])
fig.tight_layout()
fig.savefig(spec["png"], dpi=110)
'''
    p = subprocess.run([python, "-c", code], input=json.dumps(spec), text=True, capture_output=True)
    return p.returncode == 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="min_time 0.01 s, 1 repetition")
    ap.add_argument("--min-time", type=float, default=0.1, help="Google Benchmark min time per run [s]")
    ap.add_argument("--repetitions", type=int, default=3, help="repetitions (the minimum is reported)")
    ap.add_argument("--filter", default="", help="--benchmark_filter for both binaries")
    ap.add_argument("--no-compare", action="store_true", help="skip Pinocchio and MuJoCo")
    ap.add_argument("--no-callgrind", action="store_true", help="skip the instruction counts")
    ap.add_argument("--venv", default=os.path.join(ROOT, "build", "bench-venv"), help="venv for pin and mujoco")
    ap.add_argument("--build-dir", default=os.path.join("build", "bench"))
    ap.add_argument("--no-native", dest="native", action="store_false", help="without -march=native")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--no-build", action="store_true", help="use the binaries already built")
    ap.add_argument("--verbose", action="store_true", help="show Google Benchmark's console output")
    ap.add_argument("--out", default=RESULTS, help="results directory")
    args = ap.parse_args()
    if args.quick:
        args.min_time, args.repetitions = 0.01, 1

    site = None
    if not args.no_compare:
        site = setup_venv(args.venv, ["pin", "mujoco", "matplotlib"])
    if args.no_build:
        bindir = os.path.join(ROOT, args.build_dir, "bench")
    else:
        bindir = configure_and_build(args, site)

    with tempfile.TemporaryDirectory() as tmp:
        log("running table1")
        t_md, t_js = run_table1(bindir, tmp, args)
        c_md, c_js = (None, None)
        if site:
            log("running compare")
            c_md, c_js = run_compare(bindir, tmp, args)
    ipj, why, profiles = (None, "skipped (--no-callgrind)", [])
    if not args.no_callgrind:
        log("counting instructions with callgrind")
        ipj, why = instructions_per_joint(bindir, ["rnea", "aba", "crba", "nle", "fast_kinematics"])
        if ipj:
            for algo in ("rnea", "aba"):
                prof = profile(bindir, algo)
                if prof:
                    profiles += prof + [""]

    stamp = datetime.datetime.utcnow()
    base = "%s-%s" % (stamp.strftime("%Y-%m-%d"), slug(cpu_name()))
    os.makedirs(args.out, exist_ok=True)
    md_path, js_path, png_path = (os.path.join(args.out, base + ext) for ext in (".md", ".json", ".png"))

    lines = ["# nrplanar bench, %s UTC, %s" % (stamp.strftime("%Y-%m-%d %H:%M"), cpu_name()), "",
             "Command: `python3 bench/run.py%s` (min_time %g s, %d repetitions; CPU time per call, minimum over "
             "repetitions)." % (" " + " ".join(sys.argv[1:]) if sys.argv[1:] else "", args.min_time,
                                args.repetitions), "", t_md.strip(), ""]
    if c_md:
        lines += [c_md.strip(), ""]
    lines += ["### Instructions per joint (callgrind, n = 100, built with -mno-avx512f)", ""]
    if ipj:
        targets = {"rnea": 150, "aba": 300}
        lines += ["| algorithm | instructions per call | per joint | target |", "|---|---:|---:|---:|"]
        for algo, r in ipj.items():
            t = targets.get(algo)
            mark = "" if t is None else (" (met)" if r["instructions_per_joint"] <= t else " (missed)")
            lines.append("| %s | %.0f | %.1f | %s%s |" % (algo, r["instructions_per_call"], r["instructions_per_joint"],
                                                         t if t else "-", mark))
    else:
        lines.append(why)
    lines.append("")
    if profiles:
        lines += ["Where the instructions go (callgrind self cost by source line, hottest first):", "", "```"]
        lines += profiles + ["```", ""]
    py = venv_python(args.venv) if site else sys.executable
    plotted = plot(t_js, c_js, png_path, py)
    if plotted:
        lines += ["![time vs n](%s)" % os.path.basename(png_path), ""]
    else:
        log("no plot (matplotlib missing in %s)" % py)
    md = "\n".join(lines)

    with open(md_path, "w") as f:
        f.write(md)
    with open(js_path, "w") as f:
        json.dump({"date": stamp.isoformat() + "Z", "cpu": cpu_name(), "command": sys.argv,
                   "min_time": args.min_time, "repetitions": args.repetitions, "table1": t_js, "compare": c_js,
                   "instructions": ipj, "instructions_note": why, "profiles": profiles}, f, indent=1)
    print(md)
    log("wrote", md_path, js_path, *([png_path] if plotted else []))


if __name__ == "__main__":
    main()
