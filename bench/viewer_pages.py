"""Size and load time of the HTML viewer's pages in headless Chromium (Debian's chromium, driven by playwright):
a 10 s run at 100 Hz, the paper's two examples, a 10 s 1 kHz run of a 20-R arm (thinned to 5000 samples) and a
study page of 16 runs. Load time: the navigation's loadEventEnd (parse, decode the data, lay out and draw; the
viewer mounts before the load event), median of several loads after a warm-up, from a file:// address.

    python bench/viewer_pages.py [--out DIR] [--repeat 5]
"""

import argparse
import os
import statistics
import tempfile

import numpy as np

import nrplanar
import nrplanar.viewer as viewer
from nrplanar import runfile

ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"]


def line5r(t_end, dt):
    run = runfile.example("line5r")
    run.solver.update(t_end=t_end, dt=dt)
    return run


def pages(out):
    """(label, path, samples) of each page written."""
    ten = runfile.simulate_run(line5r(10.0, 0.01))
    yield "line5r, 10 s at 100 Hz", ten.to_html(os.path.join(out, "ten.html")), len(ten.t)
    for name in ("line5r", "path4r"):
        r = runfile.simulate_run(runfile.example(name))
        yield f"{name} (paper example)", r.to_html(os.path.join(out, f"{name}.html")), len(r.t)
    arm = nrplanar.Model.uniform(20, length=0.1)
    big = nrplanar.simulate(arm, nrplanar.PdGravityControl(arm, np.full(20, 0.1)), None, 10.0, np.zeros(20),
                            dt=0.001)
    yield "20-R, 10 s at 1 kHz (thinned)", big.to_html(os.path.join(out, "big.html")), len(big.t)
    runs = []
    for Kp in np.geomspace(25, 1600, 16):
        run = line5r(3.0, 0.005)
        run.controller.update(Kp=float(Kp), Kv=float(2 * np.sqrt(Kp)))
        run.output["name"] = f"Kp {Kp:.0f}"
        runs.append(run)
    results = nrplanar.simulate_many(runs, workers=2)
    yield "study page, 16 line5r runs", viewer.report(results, os.path.join(out, "study.html")), \
        sum(len(r.t) for r in results)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=tempfile.mkdtemp(prefix="nrplanar-pages-"))
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--chromium", default="/usr/bin/chromium")
    args = parser.parse_args(argv)
    from playwright.sync_api import sync_playwright

    written = list(pages(args.out))
    print(f"| page | samples | size (kB) | load (ms, median of {args.repeat}) |\n|---|---:|---:|---:|")
    with sync_playwright() as p:
        context = p.chromium.launch_persistent_context(tempfile.mkdtemp(), executable_path=args.chromium,
                                                       headless=True, args=ARGS,
                                                       viewport={"width": 1280, "height": 820})
        page = context.new_page()
        page.goto("file://" + os.path.abspath(written[0][1]))  # warm up the browser
        for label, path, samples in written:
            times = []
            for _ in range(args.repeat):
                page.goto("file://" + os.path.abspath(path))
                assert page.evaluate("window.nrplanarViewers.length") >= 1
                times.append(page.evaluate("performance.getEntriesByType('navigation')[0].loadEventEnd"))
            print(f"| {label} | {samples} | {os.path.getsize(path) / 1e3:.0f} | {statistics.median(times):.0f} |")
        context.close()
    print(f"pages in {args.out}")


if __name__ == "__main__":
    main()
