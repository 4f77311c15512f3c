"""Run files with a world: [limits], [[obstacle]], [contact] and [force_sensor] read, checked (errors naming the file, line, table
and key), written back to an equal run, built into the objects of nrplanar.simulate, obstacle fields of controllers
and criteria filled with the run's obstacles; the embedded obstacle and wiping runs against their examples."""
import importlib.util
import pathlib

import numpy as np
import pytest

import nrplanar as nr
from nrplanar import build, catalog, runfile, schema, study
from nrplanar.schema import RunFileError

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples"

# one valid obstacle per kind of the catalog (test data; the test below fails when a kind is added without one)
SAMPLES = {
    "circle": {"center": [0.45, 0.99], "radius": 0.08},
    "segment": {"a": [0.7, -1.0], "b": [0.7, 1.0]},
    "polygon": {"vertices": [[-0.3, 0.9], [-0.1, 0.9], [-0.2, 1.1]]},
}

WORLD = """
[arm]
n = 3
length = 0.4

[task]
kind = "line"
x1 = [0.6, 0.5]

[controller]
kind = "task_priority"
activation = 0.1

[limits]
tau_max = [50.0, 40.0, 30.0]
q_min = [-2.0, -2.5, -2.5]
q_max = [2.0, 2.5, 2.5]
qd_max = [5.0, 5.0, 5.0]
stop = "impact"
restitution = 0.3

[[obstacle]]
kind = "circle"
center = [0.45, 0.99]
radius = 0.08

[[obstacle]]
kind = "segment"
a = [0.7, -1.0]
b = [0.7, 1.0]

[[obstacle]]
kind = "polygon"
vertices = [[-0.3, 0.9], [-0.1, 0.9], [-0.2, 1.1]]

[contact]
stiffness = 2e4
friction = 0.5
links = true

[solver]
t_end = 0.5
"""


def load_example(name):
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_section_is_checked_and_round_trips():
    run = runfile.loads(WORLD, "world.toml")
    assert run.limits == {**catalog.check("limits", "limits", {}, 3), "tau_max": [50.0, 40.0, 30.0],
                          "q_min": [-2.0, -2.5, -2.5], "q_max": [2.0, 2.5, 2.5], "qd_max": [5.0] * 3,
                          "stop": "impact", "restitution": 0.3}
    assert run.obstacle == [{"kind": k, **v} for k, v in SAMPLES.items()]
    assert run.contact == {**catalog.entry("contact", "contact").defaults, "stiffness": 2e4, "friction": 0.5,
                           "links": True}
    assert "obstacles" not in run.controller  # left out: the run's obstacles when built
    assert run.solver["method"] == "bdf"  # a contact run that names no method, as simulate() chooses
    again = runfile.loads(runfile.dumps(run), "again.toml")
    assert again.as_dict() == run.as_dict()
    assert [o["kind"] for o in run.obstacle] == catalog.names("obstacle") == list(SAMPLES)


def test_a_run_without_a_world_has_none_and_writes_none():
    run = runfile.example("line5r")
    assert run.limits is None and run.contact is None and run.obstacle == []
    text = runfile.dumps(run)
    assert "[limits]" not in text and "[contact]" not in text and "obstacle" not in text
    objects = build.objects(run)
    assert objects.limits is None and objects.contact is None and objects.obstacles == []


@pytest.mark.parametrize("kind", list(SAMPLES))
def test_every_obstacle_kind_round_trips_and_builds(kind):
    text = WORLD.split("[[obstacle]]")[0] + f'[[obstacle]]\nkind = "{kind}"\n' + "".join(
        f"{k} = {runfile._toml_value(v)}\n" for k, v in SAMPLES[kind].items()) + "\n[solver]\nt_end = 0.5\n"
    run = runfile.loads(text, "one.toml")
    assert runfile.loads(runfile.dumps(run)).as_dict() == run.as_dict()
    built = build.objects(run).obstacles
    assert [(o.kind, o.params) for o in built] == [(kind, SAMPLES[kind])]


def test_obstacle_fields_left_out_get_the_runs_obstacles():
    run = runfile.loads(WORLD, "world.toml")
    objects = build.objects(run)
    assert objects.controller.params["obstacles"] == run.obstacle
    assert objects.limits.to_dict() == run.limits and objects.contact.to_dict() == run.contact
    # given in the controller, they stay its own; a criterion by name or as a table gets the run's
    own = [{"kind": "circle", "center": [9.0, 9.0], "radius": 1.0}]
    text = WORLD.replace("activation = 0.1", f"activation = 0.1\nobstacles = {runfile._toml_value(own)}")
    assert build.objects(runfile.loads(text)).controller.params["obstacles"] == own
    for criterion in ('"obstacle_clearance"', '{kind = "obstacle_clearance", activation = 0.2}'):
        text = WORLD.replace('kind = "task_priority"\nactivation = 0.1',
                             f'kind = "pseudoinverse"\ncriterion = {criterion}\ncriterion_gain = 10.0')
        checked = runfile.loads(text)
        assert "obstacles" not in checked.controller["criterion"]
        assert runfile.loads(runfile.dumps(checked)).as_dict() == checked.as_dict()
        assert build.objects(checked).controller.params["criterion"]["obstacles"] == checked.obstacle


@pytest.mark.parametrize("change, message, section, key, entry", [
    (("radius = 0.08", "radius = -0.08"), r"world.toml:25: \[\[obstacle\]\] 1: radius: must be > 0, got -0.08",
     "obstacle", "radius", 0),
    (('kind = "segment"', 'kind = "wall"'), r"world.toml:28: \[\[obstacle\]\] 2: kind: got 'wall'; allowed values: "
     r"circle, segment, polygon", "obstacle", "kind", 1),
    (("b = [0.7, 1.0]", "b = [0.7, 1.0]\nc = 1.0"), r"world.toml:31: \[\[obstacle\]\] 2: c: unknown key; allowed "
     r"keys: kind, a, b", "obstacle", "c", 1),
    (("vertices = [[-0.3, 0.9], [-0.1, 0.9], [-0.2, 1.1]]", "vertices = [[-0.3, 0.9], [-0.1, 0.9], [-0.2, 0.9]]"),
     r"world.toml:34: \[\[obstacle\]\] 3: vertices", "obstacle", "vertices", 2),
    (('kind = "polygon"\n', ''), r"world.toml:32: \[\[obstacle\]\] 3: kind: needed", "obstacle", None, 2),
    (("q_max = [2.0, 2.5, 2.5]", "q_max = [2.0, -2.6, 2.5]"), r"world.toml:17: \[limits\] q_max\[1\]: must exceed "
     r"q_min\[1\]", "limits", "q_max", None),
    (("tau_max = [50.0, 40.0, 30.0]", "tau_max = [50.0, 40.0]"), r"world.toml:15: \[limits\] tau_max: expected "
     r"shape \(3,\)", "limits", "tau_max", None),
    (('stop = "impact"', 'stop = "wall"'), r"world.toml:19: \[limits\] stop", "limits", "stop", None),
    (("stiffness = 2e4", "stiffness = -2e4"), r"world.toml:37: \[contact\] stiffness: must be > 0, got -20000",
     "contact", "stiffness", None),
    (("friction = 0.5", "friction = nan"), r"world.toml:38: \[contact\] friction", "contact", "friction", None),
    (("links = true", "link = true"), r"world.toml:39: \[contact\] link: unknown key; allowed keys: stiffness",
     "contact", "link", None),
])
def test_bad_world_names_the_line_table_and_key(change, message, section, key, entry):
    with pytest.raises(RunFileError, match=message) as info:
        runfile.loads(WORLD.replace(*change), "world.toml")
    assert (info.value.section, info.value.key, info.value.entry) == (section, key, entry)


def test_obstacle_must_be_an_array_of_tables():
    with pytest.raises(RunFileError, match=r"obstacle must be tables \[\[obstacle\]\]"):
        runfile.loads(WORLD.split("[[obstacle]]")[0] + '[obstacle]\nkind = "circle"\n', "w")


def test_obstacles7r_run_is_the_examples_sns_run_and_keeps_clear():
    ex = load_example("obstacles7r")
    run = runfile.example("obstacles7r")
    r = study.simulate_run(run, progress=False)
    model = ex.arm()
    q_min, q_max = np.array(run.limits["q_min"]), np.array(run.limits["q_max"])
    control = nr.SnsControl(model, **ex.GAINS, null_damping=2.0, criterion_gain=400.0, q_min=q_min, q_max=q_max,
                            qd_max=np.full(ex.N, 3.0),
                            criterion=nr.ObstacleClearance(model, obstacles=ex.OBSTACLES, activation=ex.ACTIVATION))
    reference, hit = ex.run(model, control, ex.line(model), nr.Limits(q_min=q_min, q_max=q_max))
    assert hit is None
    assert np.array_equal(r.q, reference.q) and np.array_equal(r.clearance, reference.clearance)
    assert r.clearance.min() > 0.05  # the README's 0.053 m for the clearance criterion
    assert np.all((r.q >= q_min) & (r.q <= q_max))
    # the same scene under task priority (its obstacles from the world) passes; plain (16) collides
    for kind, keys, passes in (("task_priority", {"activation": 0.15}, True), ("pseudoinverse", {}, False)):
        variant = runfile.loads(runfile.dumps({**run.as_dict(), "limits": None, "controller": {
            "kind": kind, "Kp": 400.0, "Kv": 40.0, "null_damping": 2.0, **keys}}))
        if passes:
            assert study.simulate_run(variant, progress=False).clearance.min() > 0.1  # README: 0.124 m
        else:
            with pytest.raises(nr.CollisionError) as info:
                study.simulate_run(variant, progress=False)
            assert info.value.partial_result.meta["run"]["obstacle"] == run.obstacle
            assert (info.value.link, info.value.obstacle) == (1, 1) and abs(info.value.time - 1.027) < 1e-3


def test_wipe4r_run_presses_with_the_set_force():
    ex = load_example("wipe4r")
    run = runfile.example("wipe4r")
    r = study.simulate_run(run, progress=False)
    Fn = -r.contact_force[:, 0]
    task = run.task
    moving = (r.t > task["t0"] + 0.2 * task["T"]) & (r.t < task["t0"] + 0.8 * task["T"])
    slip = r.contact_state[moving, 0] == 2
    assert slip.all()
    assert np.max(np.abs(Fn[moving] - run.controller["force"])) < 0.007 * run.controller["force"]  # README: 0.7 %
    # the example's own construction of the same stroke: the same run
    model = nr.Model.uniform(4, length=0.3, mass=1.0, friction=0.1)
    contact = nr.Contact(stiffness=1e4, damping=1e5, friction=0.3, radius=0.01)
    q0 = build.initial_configuration(model, run.initial)
    x0 = nr.kinmodel(model, q0, np.zeros(4))[0]
    assert np.allclose(x0, [ex.X_WALL - contact.radius - 0.001, -0.2], atol=1e-13, rtol=0)
    assert np.allclose(run.task["x0"], x0, atol=1e-13, rtol=0)
    up = nr.LineTask(run.task["x0"], [0.689, 0.2], 2.5, 1.0)
    hybrid = nr.HybridForceControl(model, normal=[-1, 0], force=10.0, force_gain=1.0, Kp=100, Kv=20, null_damping=10)
    reference = nr.simulate(model, hybrid, up, 4.5, q0, obstacles=[{"kind": "segment", "a": [ex.X_WALL, -1.0],
                            "b": [ex.X_WALL, 1.0]}], contact=contact, method="bdf", rtol=1e-9, atol=1e-11, dt=0.005,
                            max_steps=1000000)
    assert np.array_equal(r.contact_force, reference.contact_force) and np.array_equal(r.q, reference.q)


def test_the_command_line_writes_the_world_figure(tmp_path, capsys):
    from nrplanar import cli

    assert cli.main(["run", "--example", "wipe4r", "--out", str(tmp_path)]) == 0
    r = study.simulate_run(runfile.example("wipe4r"))
    printed = capsys.readouterr().out
    assert f"min clearance {r.clearance.min():.4g} m" in printed
    assert f"contact force up to {np.linalg.norm(r.contact_force, axis=1).max():.4g} N" in printed
    assert sorted(p.name for p in tmp_path.iterdir()) == ["wipe4r.npz", "wipe4r.png", "wipe4r.world.png"]
    assert (tmp_path / "wipe4r.world.png").stat().st_size > 10_000
    saved = nr.Result.load(tmp_path / "wipe4r.npz")
    assert saved.meta["run"] == runfile.example("wipe4r").as_dict()
    assert np.array_equal(saved.contact_force, r.contact_force)


def _other_value(f, k, n):
    """A valid value of field `f` (the k-th of its table) that is not its default: the next choice, the other
    flag, a number a quarter above the default, or per joint 1 + k / 2 (rising with k, so that a table's q_min
    comes out below its q_max)."""
    if f.type == "choice":
        return next(c for c in f.choices if c != f.default)
    if f.type == "flag":
        return not f.default
    if f.type == "number":
        return f.default + 0.25
    if f.type == "integer":
        return f.default + 3
    return [1.0 + 0.5 * k] * n


@pytest.mark.parametrize("section", schema.OPTIONAL)
def test_every_field_of_an_optional_section_round_trips_and_builds(section):
    e = catalog.entry(section, section)
    given = {f.name: _other_value(f, k, 3) for k, f in enumerate(e.fields)}
    assert all(given[f.name] != f.default for f in e.fields)
    run = runfile.loads(runfile.dumps({**runfile.loads(WORLD).as_dict(), section: given}))
    assert getattr(run, section) == given
    assert runfile.loads(runfile.dumps(run)).as_dict() == run.as_dict()
    assert getattr(build.objects(run), section).to_dict() == given


def test_a_force_sensor_section_reaches_the_run():
    run = runfile.loads(runfile.dumps({**runfile.example("wipe4r").as_dict(),
                                       "force_sensor": {"time_constant": 0.02}}))
    assert run.force_sensor == {**catalog.entry("force_sensor", "force_sensor").defaults, "time_constant": 0.02}
    run.solver["t_end"] = 1.5
    r = study.simulate_run(run, progress=False)
    assert r.meta["force_sensor"] == run.force_sensor
    landed = np.flatnonzero(np.linalg.norm(r.contact_force, axis=1) > 1.0)[0]  # the reading lags the force there
    assert np.linalg.norm(r.measured_force[landed]) < 0.9 * np.linalg.norm(r.contact_force[landed])
    with pytest.raises(RunFileError, match="time_constant"):
        runfile.loads(runfile.dumps({**runfile.example("wipe4r").as_dict(), "force_sensor": {"time_constant": -1.0}}))
