"""The spec form's widgets as a person uses them: a q0 coordinate set by its slider (dragged with
the mouse, one undoable edit on release) and by its number field, undone; a tracking object and a
spacetime constraint added through the list editor's shape picker and removed; a control graph's
preset and its model shown by name. Nothing is solved: picking a kind solves nothing and an edit
of a kind not yet live waits for Solve, so each test is a few seconds."""

import json
from collections.abc import Iterator

import pytest
from playwright.sync_api import Page, expect
from studio_page import commit_field, state, unexpected
from support import LiveServer, start_server


@pytest.fixture(scope="module")
def empty_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    """A server with no jobs, so that picking a kind opens its default as it does for a newcomer (the
    session's server holds earlier tests' results of these kinds, and picking a kind shows the newest)."""
    server = start_server(tmp_path_factory.mktemp("form-widgets"))
    yield server
    server.stop()


def open_kind(page: Page, kind: str, server: LiveServer) -> None:
    page.goto(f"{server.url}/?autosolve=0")
    page.wait_for_function("window.physanim?.state?.ready === true")
    page.get_by_label("task kind").select_option(kind)
    page.wait_for_function(f"physanim.state.spec.kind === '{kind}'")


def json_view(page: Page) -> dict:
    """The spec as the page's JSON tab shows it."""
    page.get_by_role("tab", name="JSON").click()
    spec = json.loads(page.locator(".spec-text").input_value())
    page.get_by_role("tab", name="Form").click()
    return spec


def undo(page: Page) -> None:
    page.locator(".kind-description").click()  # out of any field, which keeps its own Ctrl+Z
    page.keyboard.press("Control+z")


def test_q0_by_slider_and_by_number_field_then_undo(page: Page, empty_server, console_errors, artifacts):
    open_kind(page, "simulate", empty_server)
    assert state(page, "spec.q0") == [1.2, -0.6]  # the kind's example: a list, one per coordinate
    slider = page.get_by_label("q0.shoulder slider")
    expect(slider).to_be_visible()  # rows appear once GET /api/models/double_pendulum answered
    field = page.get_by_label("q0.shoulder", exact=True)
    expect(page.get_by_label("q0.elbow", exact=True)).to_have_value("-0.6")
    page.locator('fieldset[data-field="q0"]').screenshot(path=str(artifacts / "form-q0-rows.png"))

    # Drag the thumb from where it is (1.2 rad on -pi..pi) to the left by 60 px, as a person does.
    box = slider.bounding_box()
    x0 = box["x"] + box["width"] * (1.2 + 3.14159) / (2 * 3.14159)
    y = box["y"] + box["height"] / 2
    page.evaluate("""() => { window.specEdits = 0; const c = physanim.commands; const run = c.execute;
                     c.execute = (cmd) => { window.specEdits += 1; return run.call(c, cmd); }; }""")
    page.mouse.move(x0, y)
    page.mouse.down()
    for k in range(1, 7):
        page.mouse.move(x0 - 10 * k, y)
    moved = float(field.input_value())  # the field previews the value while the thumb moves ...
    assert moved < 1.0
    assert state(page, "spec.q0") == [1.2, -0.6]  # ... and nothing is committed before release
    page.mouse.up()
    page.wait_for_function("physanim.state.spec.q0[0] < 1.0")
    dragged = json_view(page)["q0"]
    assert dragged[1] == -0.6 and abs(dragged[0] - moved) < 0.05, dragged
    assert page.evaluate("window.specEdits") == 1  # the whole drag is one edit
    undo(page)
    page.wait_for_function("physanim.state.spec.q0[0] === 1.2")

    commit_field(page, page.get_by_label("q0.elbow", exact=True), "0.5")
    page.wait_for_function("physanim.state.spec.q0[1] === 0.5")
    assert json_view(page)["q0"] == [1.2, 0.5]
    undo(page)
    page.wait_for_function("physanim.state.spec.q0[1] === -0.6")
    assert json_view(page)["q0"] == [1.2, -0.6]
    assert not unexpected(console_errors)


def test_a_tracking_object_added_and_removed(page: Page, empty_server, console_errors, artifacts):
    open_kind(page, "tracking", empty_server)
    assert len(state(page, "spec.objects")) == 1
    page.get_by_label("type of the new item of objects").select_option("particle")
    page.get_by_role("button", name="add objects").click()
    page.wait_for_function("physanim.state.spec.objects.length === 2")
    added = state(page, "spec.objects[1]")
    assert added["type"] == "particle" and added["name"] == "particle_2", added
    assert added["start"] == [0.0, 0.0, 0.0]  # the item schema's defaults
    item = page.locator('details[data-item="objects.1"]')
    expect(item.locator(".item-summary")).to_have_text("particle · particle_2")
    item.screenshot(path=str(artifacts / "form-tracking-new-particle.png"))
    page.get_by_label("remove item 2 of objects", exact=True).click()
    page.wait_for_function("physanim.state.spec.objects.length === 1")
    assert state(page, "spec.objects[0].name") == "arm"
    assert not unexpected(console_errors)


def test_a_spacetime_constraint_added_and_removed(page: Page, empty_server, console_errors, artifacts):
    open_kind(page, "spacetime", empty_server)
    before = state(page, "spec.constraints")
    page.get_by_label("type of the new item of constraints").select_option("point")
    page.get_by_role("button", name="add constraints").click()
    page.wait_for_function(f"physanim.state.spec.constraints.length === {len(before) + 1}")
    added = state(page, "spec.constraints").pop()
    assert added["type"] == "point" and added["point"] == [0.0, 0.0, 0.0], added
    # the point's places are labelled as the server names them (x, y, z), not 0, 1, 2
    point = page.locator(f'[data-field="constraints.{len(before)}.point"]')
    assert point.locator("label").all_inner_texts()[-3:] == ["x", "y", "z"]
    # The pose constraints' q rows are the pendulum's hinge, with its value.
    expect(page.get_by_label("constraints.1.q.hinge", exact=True)).to_have_value("3.14159")
    shot = artifacts / "form-spacetime-constraints.png"
    page.locator('fieldset[data-field="constraints"]').screenshot(path=str(shot))
    page.get_by_label(f"remove item {len(before) + 1} of constraints", exact=True).click()
    page.wait_for_function(f"physanim.state.spec.constraints.length === {len(before)}")
    assert state(page, "spec.constraints") == before
    # `at` (seconds or an event's name) is one text field: a number typed is a number, a name a name
    at = page.get_by_label("constraints.1.at", exact=True)
    assert at.evaluate("e => e.tagName") == "INPUT"
    expect(at).to_have_value("end")
    commit_field(page, at, "1.5")
    page.wait_for_function("physanim.state.spec.constraints[1].at === 1.5")
    commit_field(page, page.get_by_label("constraints.1.at", exact=True), "end")
    page.wait_for_function("physanim.state.spec.constraints[1].at === 'end'")
    assert not unexpected(console_errors)


def test_the_control_graph_form_names_its_preset_and_model(page: Page, empty_server, console_errors, artifacts):
    open_kind(page, "control_graph", empty_server)
    preset = page.get_by_label("graph preset")
    expect(preset).to_have_value("raibert_hopper")
    expect(page.get_by_label("model", exact=True)).to_contain_text("raibert_hopper (the preset's)")
    expect(page.get_by_label("q0.base_y", exact=True)).to_have_value("0.8")  # the preset's model's rows
    expect(page.get_by_label("q0.hip", exact=True)).to_have_attribute("placeholder", "0")
    page.locator(".side").screenshot(path=str(artifacts / "form-control-graph.png"))
    assert not unexpected(console_errors)
