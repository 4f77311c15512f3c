"""The HTML viewer, study page and notebook repr, opened in a real headless browser (Debian's chromium, driven by
playwright with the system browser). The browser tests skip, saying why, where no chromium or no playwright can be
found; with NRPLANAR_REQUIRE_BROWSER=1 (CI) they fail instead. NRPLANAR_VIEWER_SCREENSHOT=PATH keeps the
screenshot (docs/viewer.png is made so)."""
import base64
import dataclasses
import html
import json
import os
import pathlib
import re
import shutil
import tempfile
import time

import numpy as np
import pytest

import nrplanar
import nrplanar.viewer as viewer
from nrplanar import runfile, study

CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"]
VIEWPORT = {"width": 1280, "height": 820}


# Runs to look at ---------------------------------------------------------------------------------------------------
def readme_run(t_end=2.5, dt=0.01):
    """The README's Python example: a 5-R arm along a line under the pseudoinverse control (16)."""
    arm = nrplanar.Model.uniform(5, length=0.4)
    q = np.array([1.4, -0.5, -0.6, -0.5, -0.4])
    x = nrplanar.kinmodel(arm, q, np.zeros(5))[0]
    return nrplanar.simulate(arm, nrplanar.PseudoinverseControl(arm, Kp=400, Kv=40),
                             nrplanar.LineTask(x, [0.8, 0.5], T=2.0), t_end=t_end, q0=q, dt=dt)


@pytest.fixture(scope="module")
def line5r():
    return study.simulate_run(runfile.example("line5r"))


CIRCLE = {"kind": "circle", "center": [0.55, 0.75], "radius": 0.12}
SEGMENT = {"kind": "segment", "a": [-0.4, -0.05], "b": [1.2, -0.05]}
POLYGON = {"kind": "polygon", "vertices": [[-0.5, 0.9], [-0.3, 0.9], [-0.4, 1.1]]}


@pytest.fixture(scope="module")
def extras():
    """A real run with the optional fields of the limits and contact issues made by hand: a circle across the
    middle of the line, the tip's clearance to it and a penalty force pushing the tip out; torque limits on joints
    1 and 2 (tau_applied is tau clipped to them; joint 1 saturates at the middle sample, joint 2 does not); joint
    limits on joint 1; a segment, a polygon and task points."""
    r = readme_run()
    mid = len(r.t) // 2
    circle = dict(CIRCLE, center=(r.x[mid] + 0.05).tolist())
    tau_max = [0.98 * abs(r.tau[mid, 0]), 1.02 * abs(r.tau[mid, 1]), None, None, None]
    bound = np.array([np.inf if v is None else v for v in tau_max])
    away = r.x - circle["center"]
    distance = np.linalg.norm(away, axis=1)
    clearance = distance - circle["radius"]
    force = np.where(clearance[:, None] < 0, -2e4 * clearance[:, None] * away / distance[:, None], 0.0)
    meta = dict(r.meta, obstacles=[circle, SEGMENT, POLYGON],
                limits={"q_min": [0.5, None, None, None, None], "q_max": [2.2, None, None, None, None],
                        "tau_max": tau_max},
                run={"task": {"kind": "path", "points": [[0.2, 1.0], [0.8, 0.5]]}, "output": {"name": "extras"}})
    return dataclasses.replace(r, tau_applied=np.clip(r.tau, -bound, bound), clearance=clearance, contact_force=force,
                               meta=meta)


def decoded(spec, name):
    """A series of a page's data as the viewer decodes it (little-endian float32 in base64)."""
    offset, rows, cols = spec["series"][name]
    a = np.frombuffer(base64.b64decode(spec["data"]), dtype="<f4")[offset:offset + rows * cols]
    return a.reshape(rows, cols) if cols > 1 or name in ("q", "tau") else a


def page_spec(text, ident="nrv-data-0"):
    m = re.search(rf'<script type="application/json" id="{ident}">(.*?)</script>', text, flags=re.S)
    return json.loads(m.group(1))


# Without a browser -------------------------------------------------------------------------------------------------
def test_page_carries_the_arrays_to_float32_precision(tmp_path, line5r):
    path = line5r.to_html(tmp_path / "line5r.html")
    assert path == str(tmp_path / "line5r.html")
    spec = page_spec(pathlib.Path(path).read_text(encoding="utf-8"))
    for name in ("t", "q", "tau", "x", "x_ref", "error"):
        a = np.asarray(getattr(line5r, name), dtype=float).reshape(decoded(spec, name).shape)
        np.testing.assert_array_equal(decoded(spec, name), a.astype(np.float32))
    np.testing.assert_array_equal(decoded(spec, "speed"), np.linalg.norm(line5r.xd, axis=1).astype(np.float32))
    np.testing.assert_array_equal(spec["L"], line5r.meta["model"]["L"])
    assert spec["title"] == "line5r" and spec["obstacles"] == [] and spec["limits"] == {}


def test_page_is_self_contained_and_small(tmp_path):
    """10 s at 100 Hz stays far below 2 MB, and the page names no address to fetch."""
    run = runfile.example("line5r")
    run.solver.update(t_end=10.0, dt=0.01)
    r = study.simulate_run(run)
    assert len(r.t) == 1001
    text = pathlib.Path(r.to_html(tmp_path / "ten.html")).read_text(encoding="utf-8")
    assert len(text.encode()) < 200_000
    text = text.replace("http-equiv", "").replace('"http://www.w3.org/2000/svg"', "")  # a name, not an address
    assert not re.search(r"(https?:|\bsrc=|@import|url\()", text, flags=re.I)
    assert "default-src 'none'" in text


def test_long_runs_are_thinned_to_max_samples(tmp_path, line5r):
    spec = page_spec(viewer.page(line5r, max_samples=100).html)
    t = decoded(spec, "t")
    stride = int(np.ceil(len(line5r.t) / 100))
    np.testing.assert_array_equal(t, line5r.t[np.r_[0:len(line5r.t):stride, len(line5r.t) - 1]].astype(np.float32))
    assert spec["notes"] == [f"showing {len(t)} of {len(line5r.t)} samples (one in {stride})"]


def test_bad_input_is_named(line5r):
    bare = dataclasses.replace(line5r, meta={})
    with pytest.raises(ValueError, match=r"no model in its metadata.*model="):
        bare.to_html("never.html")
    assert bare._repr_html_() is None  # the text repr shows instead
    bad = dataclasses.replace(line5r, meta=dict(line5r.meta, obstacles=[CIRCLE, {"kind": "circle", "center": [0, 0],
                                                                                 "radius": -1}]))
    with pytest.raises(ValueError, match=r'meta\["obstacles"\]\[1\]\["radius"\]: expected a finite number > 0'):
        viewer.page(bad)
    bad = dataclasses.replace(line5r, meta=dict(line5r.meta, limits={"q_min": [0.0, 1.0]}))
    with pytest.raises(ValueError, match=r'meta\["limits"\]\["q_min"\]: expected 5 numbers or None'):
        viewer.page(bad)
    with pytest.raises(ValueError, match=r"result.tau: expected shape \(601, 5\), got \(601, 4\)"):
        viewer.page(dataclasses.replace(line5r, tau=line5r.tau[:, :4]))
    with pytest.raises(ValueError, match=r"q: expected finite joint angles of shape \(n,\) or \(k, n\) with n = 5"):
        viewer.show(line5r.model(), [0.1, 0.2])
    with pytest.raises(TypeError, match=r"results\[1\]: expected a nrplanar.Result"):
        viewer.report([line5r, "nope"], "never.html")
    with pytest.raises(ValueError, match=r"params\['Kp'\]: expected 1 values"):
        viewer.report([line5r], "never.html", params={"Kp": [1, 2]})


def test_an_unknown_obstacle_kind_is_noted_not_drawn(line5r):
    r = dataclasses.replace(line5r, meta=dict(line5r.meta, obstacles=[CIRCLE, {"kind": "ellipse", "axes": [1, 2]}]))
    spec = page_spec(viewer.page(r).html)
    assert [o["kind"] for o in spec["obstacles"]] == ["circle"]
    assert spec["notes"] == ["not drawn: obstacles of kind ellipse (this viewer draws circle, segment, polygon)"]


def test_repr_html_is_an_iframe_holding_the_page(line5r):
    frame = line5r._repr_html_()
    assert frame.startswith("<iframe srcdoc=")
    inner = html.unescape(re.search(r'srcdoc="([^"]*)"', frame).group(1))
    assert inner == viewer.page(line5r).html


# The browser -------------------------------------------------------------------------------------------------------
def find_chromium():
    for candidate in (os.environ.get("NRPLANAR_CHROMIUM"), "/usr/bin/chromium", shutil.which("chromium")):
        if candidate and os.path.exists(candidate):
            return candidate
    return None


def unavailable(reason):
    if os.environ.get("NRPLANAR_REQUIRE_BROWSER") == "1":
        pytest.fail(f"NRPLANAR_REQUIRE_BROWSER=1 but {reason}")
    pytest.skip(reason)


@pytest.fixture(scope="module")
def browser():
    chromium = find_chromium()
    if chromium is None:
        unavailable("no chromium browser found (apt-get install chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        unavailable("playwright is not installed (pip install playwright; it drives the system chromium)")
    profile = tempfile.mkdtemp(prefix="nrplanar-chromium-")
    with sync_playwright() as p:
        context = p.chromium.launch_persistent_context(profile, executable_path=chromium, headless=True,
                                                       args=CHROMIUM_ARGS, viewport=VIEWPORT)
        yield context
        context.close()
    shutil.rmtree(profile, ignore_errors=True)


class Tab:
    """A page that records its console errors, uncaught exceptions and network requests."""

    def __init__(self, context, path):
        self.page = context.new_page()
        self.url = "file://" + os.path.abspath(path)
        self.errors, self.requests = [], []
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.goto(self.url)
        self.url = self.url.split("#")[0]  # a request's address has no fragment
        self.wait("window.nrplanarViewers && window.nrplanarViewers.length > 0")

    def js(self, script, arg=None):
        return self.page.evaluate(script, arg)

    def wait(self, condition, timeout=10.0, frame=None):
        """Poll a JavaScript condition (playwright's wait_for_function evaluates strings, which the page's CSP
        forbids)."""
        wait_until(lambda: (frame or self.page).evaluate(condition), timeout, condition)

    def state(self, i=0):
        return self.js("""i => { const v = window.nrplanarViewers[i], svg = v.plane, r = svg.getBoundingClientRect();
            const centre = e => {
                const b = e.getBoundingClientRect();
                return [b.left + b.width / 2, b.top + b.height / 2];
            };
            return {index: v.index, time: v.time, playing: v.playing, T: v.T, view: Object.assign({}, v.view),
                    W: v.W, H: v.H, left: r.left + svg.clientLeft, top: r.top + svg.clientTop,
                    tip: centre(svg.querySelector('.nrv-tip')),
                    joints: Array.from(svg.querySelectorAll('.nrv-joint'), centre)}; }""", i)

    def close(self):
        assert self.errors == []
        assert self.requests == [self.url]  # the page itself, nothing else
        self.page.close()


def wait_until(check, timeout, what):
    end = time.monotonic() + timeout
    while not check():
        if time.monotonic() > end:
            raise AssertionError(f"not within {timeout} s: {what}")
        time.sleep(0.02)


def unit(error):
    """The prefixed metre that brings the largest error component into [1, 1000)."""
    peak = np.abs(error).max() * 1.06  # the plot's padding
    return next(p + "m" for p, f in (("", 1), ("m", 1e3), ("µ", 1e6), ("n", 1e9), ("p", 1e12)) if peak * f >= 1)


def pixel(state, xy):
    """Where the viewer's documented transform puts the world point xy [m] on the screen [CSS px]."""
    v = state["view"]
    return np.array([state["left"] + state["W"] / 2 + v["scale"] * (xy[0] - v["cx"]),
                     state["top"] + state["H"] / 2 - v["scale"] * (xy[1] - v["cy"])])


def assert_arm_drawn_at(state, model, q, x):
    """The drawn tip sits on the Result's x, and every drawn joint on joint_positions(q), within a pixel."""
    assert np.abs(np.array(state["tip"]) - pixel(state, x)).max() < 0.5
    P = nrplanar.joint_positions(model, q)
    drawn = np.array(state["joints"])
    assert drawn.shape == (model.n, 2)
    for i in range(model.n):
        assert np.abs(drawn[i] - pixel(state, P[:, i])).max() < 0.5


@pytest.fixture
def tab(browser, tmp_path, line5r):
    t = Tab(browser, line5r.to_html(tmp_path / "line5r.html"))
    yield t
    t.close()


def test_page_loads_with_no_error_and_no_request(tab, line5r):
    s = tab.state()
    assert s["T"] == len(line5r.t) and s["index"] == 0 and not s["playing"]
    assert_arm_drawn_at(s, line5r.model(), line5r.q[0], line5r.x[0])
    titles = tab.js("Array.from(document.querySelectorAll('.nrv-plot-head b'), b => b.textContent)")
    assert titles == ["τ [N m]", "q [rad]", f"task error [{unit(line5r.error)}]", "tip speed |ẋ| [m/s]"]
    assert unit(line5r.error) == "nm"
    assert tab.page.locator(".nrv-obstacle").count() == 0 and tab.page.locator(".nrv-point").count() == 0
    assert tab.page.locator(".nrv-ref").count() == 1  # the reference line


def test_play_advances_and_pause_holds(tab):
    tab.page.click(".nrv-play")
    tab.wait("window.nrplanarViewers[0].index > 10")
    assert tab.page.inner_text(".nrv-play") == "Pause"
    tab.page.click(".nrv-play")
    held = tab.state()["index"]
    tab.page.wait_for_timeout(200)
    assert tab.state()["index"] == held and not tab.state()["playing"]
    assert tab.page.inner_text(".nrv-play") == "Play"


def test_speed_control_sets_the_rate(tab):
    tab.page.select_option(".nrv-speed", "5")
    assert tab.js("window.nrplanarViewers[0].speed") == 5
    tab.page.click(".nrv-play")  # plays to the end at 5x and stops there
    tab.wait("!window.nrplanarViewers[0].playing")
    s = tab.state()
    assert s["index"] == s["T"] - 1


def test_scrubber_moves_the_arm_to_the_sample(tab, line5r):
    model = line5r.model()
    box = tab.page.locator(".nrv-scrub").bounding_box()
    tab.page.mouse.click(box["x"] + 0.6 * box["width"], box["y"] + box["height"] / 2)
    s = tab.state()
    k = s["index"]
    assert abs(k - 0.6 * (len(line5r.t) - 1)) < 0.05 * len(line5r.t)  # where the click was, give or take the thumb
    assert tab.js("+document.querySelector('.nrv-scrub').value") == k
    assert_arm_drawn_at(s, model, line5r.q[k], line5r.x[k])
    tab.page.keyboard.press("ArrowRight")  # the focused slider steps one sample
    s = tab.state()
    assert s["index"] == k + 1
    assert_arm_drawn_at(s, model, line5r.q[k + 1], line5r.x[k + 1])
    assert tab.page.inner_text(".nrv-time") == f"t = {line5r.t[k + 1]:.3f} / {line5r.t[-1]:.3f} s"


def test_a_click_on_a_plot_sets_the_time_of_every_cursor(tab, line5r):
    plot = tab.page.locator(".nrv-plot-svg").first
    box = plot.bounding_box()
    left, right = 50, box["width"] - 10  # the plot margins
    tab.page.mouse.click(box["x"] + left + 0.25 * (right - left), box["y"] + 50)
    k = tab.state()["index"]
    t = line5r.t[0] + 0.25 * (line5r.t[-1] - line5r.t[0])
    assert k == int(np.argmin(np.abs(line5r.t - t)))
    cursors = tab.js("Array.from(document.querySelectorAll('.nrv-cursor'), c => +c.getAttribute('x1'))")
    assert len(cursors) == 4 and np.ptp(cursors) == 0
    assert abs(cursors[0] - (left + 0.25 * (right - left))) < 1.0
    legend = tab.page.locator(".nrv-item").first.inner_text()
    assert legend.startswith("τ1 ") and abs(float(legend.split()[1]) - line5r.tau[k, 0]) < 1e-3 * abs(line5r.tau[k, 0])


def test_wheel_zooms_about_the_mouse_and_drag_pans(tab, line5r):
    model = line5r.model()
    s0 = tab.state()
    mouse = np.round([s0["left"] + 0.3 * s0["W"], s0["top"] + 0.4 * s0["H"]])  # events carry whole pixels
    under = lambda s: (s["view"]["cx"] + (mouse[0] - s["left"] - s["W"] / 2) / s["view"]["scale"],  # noqa: E731
                       s["view"]["cy"] - (mouse[1] - s["top"] - s["H"] / 2) / s["view"]["scale"])
    tab.page.mouse.move(*mouse)
    tab.page.mouse.wheel(0, -300)
    tab.wait(f"window.nrplanarViewers[0].view.scale > {s0['view']['scale'] * 1.01}")
    s1 = tab.state()
    assert s1["view"]["scale"] > 1.5 * s0["view"]["scale"]
    np.testing.assert_allclose(under(s1), under(s0), atol=1e-9)  # the point under the mouse stayed there
    assert_arm_drawn_at(s1, model, line5r.q[0], line5r.x[0])
    tab.page.mouse.down()
    tab.page.mouse.move(mouse[0] + 40, mouse[1] - 25, steps=4)
    tab.page.mouse.up()
    s2 = tab.state()
    np.testing.assert_allclose(np.subtract(s2["tip"], s1["tip"]), [40, -25], atol=0.5)
    assert_arm_drawn_at(s2, model, line5r.q[0], line5r.x[0])
    tab.page.click(".nrv-fit")
    assert tab.state()["view"] == s0["view"]


def test_screenshot_is_not_blank(tab, line5r, tmp_path):
    from PIL import Image

    tab.js("k => window.nrplanarViewers[0].setIndex(k)", int(0.55 * len(line5r.t)))
    out = os.environ.get("NRPLANAR_VIEWER_SCREENSHOT") or str(tmp_path / "viewer.png")
    tab.page.screenshot(path=out, clip={"x": 0, "y": 0, "width": VIEWPORT["width"], "height": 600})
    with Image.open(out) as im:
        rgb = np.asarray(im.convert("RGB"), dtype=float)
    ink = (rgb < 200).any(axis=2).mean()  # darker than the light grid and background
    assert 0.01 < ink < 0.5
    assert rgb.std() > 10 and len(np.unique(rgb.reshape(-1, 3), axis=0)) > 50
    blue = ((np.abs(rgb - [31, 119, 180]) < 8).all(axis=2)).sum()  # the arm's links
    assert blue > 1000


def test_optional_fields_are_drawn(browser, tmp_path, extras):
    r = extras
    t = Tab(browser, r.to_html(tmp_path / "extras.html"))
    titles = t.js("Array.from(document.querySelectorAll('.nrv-plot-head b'), b => b.textContent)")
    assert titles == ["τ applied (dashed: commanded) [N m]", "saturation", "q [rad]", f"task error [{unit(r.error)}]",
                      "tip speed |ẋ| [m/s]", "contact force [N]", "clearance [m]"]
    s = t.state()
    # the circle where the transform puts it, the segment and the polygon through their points
    circle = t.js("""() => { const c = document.querySelector('circle.nrv-obstacle');
        return [+c.getAttribute('cx'), +c.getAttribute('cy'), +c.getAttribute('r')]; }""")
    obstacle = r.meta["obstacles"][0]
    centre = pixel(s, obstacle["center"]) - [s["left"], s["top"]]
    np.testing.assert_allclose(circle, [*centre, obstacle["radius"] * s["view"]["scale"]], atol=0.01)
    for selector, vertices in (("polyline.nrv-obstacle", [SEGMENT["a"], SEGMENT["b"]]),
                               ("polygon.nrv-obstacle", POLYGON["vertices"])):
        drawn = np.array([p.split(",") for p in t.js(f"document.querySelector('{selector}').getAttribute('points')")
                          .split()], dtype=float)
        expected = np.array([pixel(s, v) for v in vertices]) - [s["left"], s["top"]]
        np.testing.assert_allclose(drawn, expected, atol=0.01)
    assert t.page.locator(".nrv-point").count() == 2
    # the joint limits and torque limits as lines: q_min, q_max of joint 1; +-tau_max of joints 1 and 2
    assert t.js("document.querySelectorAll('.nrv-plot')[2].querySelectorAll('.nrv-bound').length") == 2
    assert t.js("document.querySelectorAll('.nrv-plot')[0].querySelectorAll('.nrv-bound').length") == 4
    # at a saturated sample in contact: red joints where tau is clipped, an arrow along the force, the readout
    sat = np.abs(r.tau_applied - r.tau) > 1e-9 * (1 + np.abs(r.tau))
    k = len(r.t) // 2
    assert r.clearance[k] < 0 and sat[k].tolist() == [True, False, False, False, False]
    t.js("k => window.nrplanarViewers[0].setIndex(k)", k)
    s = t.state()
    assert_arm_drawn_at(s, r.model(), r.q[k], r.x[k])
    red = t.js("Array.from(document.querySelectorAll('.nrv-joint'), c => c.classList.contains('nrv-saturated'))")
    assert red == sat[k].tolist()
    arrow = t.js("""() => { const l = document.querySelector('.nrv-force');
        return ['x1', 'y1', 'x2', 'y2'].map(a => +l.getAttribute(a)); }""")
    direction = np.array([arrow[2] - arrow[0], -(arrow[3] - arrow[1])])
    F = r.contact_force[k]
    np.testing.assert_allclose(direction / np.linalg.norm(direction), F / np.linalg.norm(F), atol=1e-3)
    np.testing.assert_allclose(arrow[:2], pixel(s, r.x[k]) - [s["left"], s["top"]], atol=0.5)
    status = t.page.inner_text(".nrv-status")
    assert "(contact)" in status and "saturated: " + ", ".join(f"τ{j + 1}" for j in np.flatnonzero(sat[k])) in status
    clear = float(re.search(r"clearance (\S+) m", status).group(1))
    assert abs(clear - r.clearance[k]) < 1e-3 * abs(r.clearance[k])
    k = int(np.flatnonzero(r.clearance > 0)[0])  # out of contact: no arrow
    t.js("k => window.nrplanarViewers[0].setIndex(k)", k)
    assert t.page.locator(".nrv-force").count() == 0
    t.close()


def test_path_example_draws_its_points(browser, tmp_path):
    r = study.simulate_run(runfile.example("path4r"))
    t = Tab(browser, r.to_html(tmp_path / "path4r.html"))
    s = t.state()
    rects = t.js("""Array.from(document.querySelectorAll('.nrv-point'), e =>
        [+e.getAttribute('x') + 4, +e.getAttribute('y') + 4])""")
    points = r.meta["run"]["task"]["points"]
    expected = np.array([pixel(s, p) for p in points]) - [s["left"], s["top"]]
    np.testing.assert_allclose(rects, expected, atol=0.01)
    titles = t.js("Array.from(document.querySelectorAll('.nrv-plot-head b'), b => b.textContent)")
    assert titles[0] == "q [rad]" and "τ [N m]" not in titles  # a kinematic run has no torques
    k = len(r.t) - 1
    t.js("k => window.nrplanarViewers[0].setIndex(k)", k)
    assert_arm_drawn_at(t.state(), r.model(), r.q[k], r.x[k])
    t.close()


def test_show_draws_an_arm_and_steps_configurations(browser, tmp_path):
    arm = nrplanar.Model.uniform(3, length=0.5)
    Q = np.array([[0.3, 0.2, -0.4], [1.0, -0.5, 0.2]])
    page = viewer.show(arm, Q, obstacles=[CIRCLE])
    t = Tab(browser, page.to_html(tmp_path / "arm.html"))
    tips = nrplanar.kinmodel(arm, Q, np.zeros(3))[0]
    assert_arm_drawn_at(t.state(), arm, Q[0], tips[0])
    assert t.page.locator(".nrv-plot").count() == 0 and t.page.inner_text(".nrv-time") == "configuration 1 / 2"
    t.page.focus(".nrv-scrub")
    t.page.keyboard.press("ArrowRight")
    assert_arm_drawn_at(t.state(), arm, Q[1], tips[1])
    t.close()
    single = viewer.show(arm, Q[0])
    t = Tab(browser, single.to_html(tmp_path / "one.html"))
    assert_arm_drawn_at(t.state(), arm, Q[0], tips[0])
    assert not t.page.locator(".nrv-play").is_visible()
    t.close()


def test_gallery_and_notebook_iframes_hold_independent_viewers(browser, tmp_path, line5r, extras):
    t = Tab(browser, viewer.gallery([line5r, extras], titles=["a", "b"]).to_html(tmp_path / "gallery.html"))
    assert t.js("window.nrplanarViewers.map(v => v.spec.title)") == ["a", "b"]
    t.js("window.nrplanarViewers[1].setIndex(30)")
    assert t.js("window.nrplanarViewers.map(v => v.index)") == [0, 30]
    t.close()
    # two results' reprs on one notebook-like page: each iframe runs its own viewer
    (tmp_path / "notebook.html").write_text("<!DOCTYPE html><meta charset=utf-8><link rel=icon href='data:,'>"
                                            + line5r._repr_html_() + extras._repr_html_(), encoding="utf-8")
    page = browser.new_page()
    errors = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.goto("file://" + str(tmp_path / "notebook.html"))
    frames = [f for f in page.frames if f != page.main_frame]
    assert len(frames) == 2
    for frame, r in zip(frames, (line5r, extras)):
        wait_until(lambda: frame.evaluate("window.nrplanarViewers && window.nrplanarViewers.length === 1"), 10.0,
                   "the iframe's viewer")
        assert frame.evaluate("window.nrplanarViewers[0].T") == len(r.t)
    for frame in frames:  # each iframe fitted to its page: nothing hidden, little blank below
        bottom, height = frame.evaluate("[document.body.getBoundingClientRect().bottom, window.innerHeight]")
        assert height - 40 < bottom <= height
    assert errors == []
    page.close()


def test_report_sorts_and_opens_each_run(browser, tmp_path):
    gains = [100.0, 400.0, 25.0, 900.0]
    runs = []
    for Kp in gains:
        run = runfile.example("line5r")
        run.controller.update(Kp=Kp, Kv=2 * np.sqrt(Kp))
        run.solver.update(t_end=2.5, dt=0.01)
        run.output["name"] = f"Kp {Kp:g}"
        runs.append(run)
    results = nrplanar.simulate_many(runs, workers=2)
    path = viewer.report(results, tmp_path / "study.html")
    t = Tab(browser, path)
    heads = t.js("Array.from(document.querySelectorAll('th'), h => h.textContent)")
    assert heads == ["run", "controller.Kp", "controller.Kv", "max |e| [m]", "max |τ| [N m]", "steps", "t [s]"]
    names = lambda: t.js("Array.from(document.querySelectorAll('tbody tr'), r => r.cells[0].textContent)")  # noqa
    assert names() == [r.meta["run"]["output"]["name"] for r in results]
    assert t.js("window.nrplanarViewers[0].spec.title") == "Kp 100"  # the first run opens with the page
    worst = [np.max(np.linalg.norm(r.error, axis=1)) for r in results]
    t.page.click("th:has-text('max |e|')")
    assert names() == [results[i].meta["run"]["output"]["name"] for i in np.argsort(worst)]
    t.page.click("th:has-text('max |e|')")
    assert names() == [results[i].meta["run"]["output"]["name"] for i in np.argsort(worst)[::-1]]
    t.page.click("th:has-text('controller.Kp')")
    assert names() == [f"Kp {g:g}" for g in sorted(gains)]
    cells = t.js("Array.from(document.querySelectorAll('tbody tr'), r => +r.cells[3].dataset.value)")
    np.testing.assert_array_equal(cells, [worst[gains.index(g)] for g in sorted(gains)])
    t.page.click("tbody tr:has-text('Kp 900')")
    assert t.js("window.nrplanarViewers.length") == 1  # the previous viewer is gone
    assert t.js("window.nrplanarViewers[0].spec.title") == "Kp 900"
    assert t.page.evaluate("location.hash") == "#run-3"
    k = 120
    t.js("k => window.nrplanarViewers[0].setIndex(k)", k)
    assert_arm_drawn_at(t.state(), results[3].model(), results[3].q[k], results[3].x[k])
    t.close()
    # the address of a run opens it
    again = Tab(browser, path + "#run-2")
    assert again.js("window.nrplanarViewers[0].spec.title") == "Kp 25"
    again.close()


def test_report_of_a_failed_run_and_given_params(browser, tmp_path, extras):
    arm = nrplanar.Model.uniform(2)

    def controller(t, q, qd):
        if t > 0.3:
            raise KeyError("boom")
        return np.zeros(2)

    failed = nrplanar.simulate_many([dict(model=arm, controller=controller, t_end=1.0, q0=[0.1, 0.2], dt=0.05)],
                                    return_exceptions=True)[0]
    path = viewer.report([extras, failed], tmp_path / "mixed.html", params=[{"case": "contact"}, {"case": "fails"}])
    t = Tab(browser, path)
    heads = t.js("Array.from(document.querySelectorAll('th'), h => h.textContent)")
    assert heads == ["run", "case", "max |e| [m]", "max |τ| [N m]", "steps", "t [s]", "min clearance [m]",
                     "max |F| [N]", "saturated [%]", "status"]
    rows = t.js("Array.from(document.querySelectorAll('tbody tr'), r => Array.from(r.cells, c => c.textContent))")
    assert rows[1][-1] == "KeyError: 'boom'" and rows[0][-1] == "ok"
    assert float(rows[0][6]) == pytest.approx(extras.clearance.min(), rel=1e-3)
    t.page.click("tbody tr:has-text('fails')")
    assert t.js("window.nrplanarViewers[0].T") == len(failed.partial_result.t)
    t.close()


def test_notebook_shows_the_viewer(browser, tmp_path):
    nbformat = pytest.importorskip("nbformat", reason="nbformat is not installed (pip install nbformat)")
    nbclient = pytest.importorskip("nbclient", reason="nbclient is not installed (pip install nbclient ipykernel)")
    pytest.importorskip("ipykernel", reason="ipykernel is not installed (pip install ipykernel)")
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("import numpy as np, nrplanar, nrplanar.viewer\n"
                                          "from nrplanar import runfile, study\n"
                                          "r = study.simulate_run(runfile.example('line5r'))\nr"),
                nbformat.v4.new_code_cell("nrplanar.viewer.show(r.model(), r.q[-1])")]
    nbclient.NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
                            ).execute()
    for cell, count in zip(nb.cells, (1, 1)):
        outputs = [o for o in cell.outputs if o.output_type == "execute_result"]
        assert len(outputs) == count and "text/html" in outputs[0].data
    results = [[o for o in c.outputs if o.output_type == "execute_result"][0].data for c in nb.cells]
    frames = [re.search(r'srcdoc="([^"]*)"', data["text/html"]).group(1) for data in results]
    assert results[0]["text/plain"].startswith("nrplanar.Result(601 samples")
    for i, frame in enumerate(frames):
        page = tmp_path / f"cell{i}.html"
        page.write_text(html.unescape(frame), encoding="utf-8")
        t = Tab(browser, page)
        assert t.js("window.nrplanarViewers[0].spec.title") == ("line5r" if i == 0 else "5-R arm")
        t.close()
