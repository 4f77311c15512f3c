"""The window's form with a world: limits and contact switched on and off, obstacles added, placed, dragged and
removed, their fields checked and mapped back to the field; the run built from the form has them."""
import numpy as np

from nrplanar import build, catalog, runfile, schema
from nrplanar.gui import form as F


def test_every_world_field_is_a_form_field_with_the_tables_default():
    form = F.Form()
    for section in schema.OPTIONAL:
        assert form.values[f"{section}.on"] == "false"
        for f in catalog.entry(section, section).fields:
            assert form.values[f"{section}.{f.name}"] == ("" if f.default is None else F.value_text(f.default))
            assert F.field_info(f"{section}.{f.name}") == f
    for kind in catalog.names("obstacle"):
        index = form.add_obstacle(kind, {})
        assert set(form.obstacle_fields(index)) == {"kind", *(f.name for f in catalog.entry("obstacle", kind).fields)}


def test_switching_limits_and_contact_on_gives_the_run_those_sections():
    form = F.Form.example("line5r")
    assert form.to_run().limits is None and form.to_run().contact is None
    form.values["limits.on"] = "true"
    form.values["limits.tau_max"] = "50, 50, 50, 50, 50"
    form.values["contact.on"] = "true"
    run = form.to_run()
    assert run.limits["tau_max"] == [50.0] * 5 and run.limits["q_min"] is None
    assert run.contact == catalog.check("contact", "contact", {}, 5)
    assert runfile.loads(form.dumps()).as_dict() == run.as_dict()


def test_a_dragged_obstacle_moves_by_the_dragged_distance_and_the_run_has_it():
    form = F.Form.example("obstacles7r")
    before = build.objects(form.to_run()).obstacles[1].params
    assert form.obstacle_at(0.05 + 0.069, 0.58, 0.002) == 2 and form.obstacle_at(0.05 + 0.075, 0.58, 0.002) is None
    form.move_obstacle(2, 0.1, -0.05)
    after = build.objects(form.to_run()).obstacles[1].params
    assert np.allclose(np.subtract(after["center"], before["center"]), [0.1, -0.05], atol=1e-15, rtol=0)
    assert after["radius"] == before["radius"]
    polygon = form.add_obstacle("polygon", {"vertices": [[0.0, 1.2], [0.2, 1.2], [0.1, 1.4]]})
    form.move_obstacle(polygon, -0.3, 0.02)
    assert form.to_run().obstacle[2] == {"kind": "polygon", "vertices": [[-0.3, 1.22], [-0.1, 1.22], [-0.2, 1.42]]}
    # the SNS controller's criterion takes the form's obstacles, moved ones included
    controller = build.objects(form.to_run()).controller
    assert controller.params["criterion"]["obstacles"] == form.to_run().obstacle
    form.remove_obstacle(1)
    assert [o["kind"] for o in form.to_run().obstacle] == ["circle", "polygon"]


def test_a_controllers_own_obstacles_survive_the_form():
    text = runfile.example_text("obstacles7r").replace(
        'activation = 0.15}', 'activation = 0.15, obstacles = [{kind = "circle", center = [9.0, 9.0], radius = 1.0}]}')
    run = runfile.loads(text)
    assert run.controller["criterion"]["obstacles"] == [{"kind": "circle", "center": [9.0, 9.0], "radius": 1.0}]
    form = F.Form()
    form.from_run(run)
    assert form.to_run().as_dict() == run.as_dict()
    tp = runfile.loads(runfile.dumps({**run.as_dict(), "controller": {
        "kind": "task_priority", "obstacles": [{"kind": "segment", "a": [0.0, 2.0], "b": [1.0, 2.0]}]}}))
    form.from_run(tp)
    assert form.to_run().as_dict() == tp.as_dict()
    assert build.objects(form.to_run()).controller.params["obstacles"] == tp.controller["obstacles"]
