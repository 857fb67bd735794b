"""Control-graph structure edits in the studio, in real Chromium against a live server, with the mouse and
keyboard: on the Raibert hopper (a preset, expanded into its data by the first edit) a person is refused
removing the initial state in words, adds a state `hold` (with a law) and a transition flight -> hold, and the
new run enters it where the condition says and never leaves it; removes the transition compression -> thrust and
thrust is never entered; undo brings that spec and motion back; a rename is followed by the transition into the
state. Short runs (1.2 s simulated)."""

import pytest
from playwright.sync_api import Page, expect
from studio_page import commit_field, get_json, solve_in_page, state, unexpected, wait_for_new_motion

RUN_MS = 60_000
SPEC = {"kind": "control_graph", "graph": "raibert_hopper", "q0": {"base_y": 0.8}, "duration": 1.2}


@pytest.fixture
def control_graph_kind(physanim_server) -> None:
    kinds = [t["kind"] for t in get_json(f"{physanim_server.url}/api/tasks")]
    if "control_graph" not in kinds:
        pytest.skip("the server has no `control_graph` task kind")


def entered(graph: dict) -> list[str]:
    """The states a run passes through, in order, from its Motion's `graph` (its own state index, not the page's
    code)."""
    states, index = graph["states"], graph["state_index"]
    out = [states[index[0]]]
    for i in index[1:]:
        if states[i] != out[-1]:
            out.append(states[i])
    return out


def click_state(page: Page, name: str) -> None:
    node = page.locator(f'#graph .graph-node[data-state="{name}"] rect')
    node.scroll_into_view_if_needed()
    box = node.bounding_box()
    page.mouse.click(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    expect(page.locator("#graph .graph-detail-title")).to_contain_text(f"state {name}")


def test_states_transitions_and_laws_added_removed_renamed_and_undone(page: Page, control_graph_kind, console_errors,
                                                                      artifacts):
    job, motion = solve_in_page(page, SPEC, "s.lastSubmittedSpec?.duration === 1.2 && s.motion?.graph", timeout=RUN_MS)
    page.get_by_role("button", name="pause", exact=True).click()  # the figure still: less for a busy machine
    before = entered(motion["graph"])
    assert before[:6] == ["flight", "touchdown", "compression", "thrust", "liftoff", "flight"], before
    panel = page.locator("#graph")
    detail = panel.locator(".graph-detail")
    errors = panel.locator(".graph-errors")
    expect(panel.locator(".graph-node")).to_have_count(5)

    # Refused in words: the state the run starts in cannot go; nothing is sent, the spec stays.
    click_state(page, "flight")
    expect(detail.locator(".graph-badge")).to_have_text("initial")
    detail.get_by_role("button", name="remove state").click()
    expect(errors).to_contain_text("Not sent: flight is the initial state")
    assert state(page, "spec")["graph"] == "raibert_hopper"
    assert state(page, "jobId") == job["id"]
    # A transition to nothing (no state picked) is refused too.
    detail.get_by_label("new transition condition").fill("t >= 0.6")
    detail.get_by_role("button", name="add transition").click()
    expect(errors).to_contain_text("a transition to nothing")
    assert state(page, "jobId") == job["id"]

    # A state added by name: the preset becomes its data with `hold` at the end; the run has it, never entered.
    page.get_by_label("new state name").click()
    page.keyboard.type("hold")
    panel.get_by_role("button", name="add state").click()
    expect(panel.locator(".graph-node")).to_have_count(6)
    expect(errors).to_be_hidden()
    expect(detail.locator(".graph-detail-title")).to_contain_text("state hold")  # the new state is selected
    added = wait_for_new_motion(page, job["id"], timeout=RUN_MS)
    assert added["status"] == "succeeded", added
    spec = state(page, "lastSubmittedSpec")
    assert isinstance(spec["graph"], dict) and spec["model"] == "raibert_hopper" and spec["q0"] == {"base_y": 0.8}
    assert spec["graph"]["states"][-1] == {"name": "hold", "laws": [], "transitions": []}
    m = state(page, "motion.graph")
    assert m["states"][-1] == "hold" and "hold" not in entered(m)
    assert entered(m) == before  # the same run: nothing leads into hold yet

    # A law in hold, of a type the schema offers, with its defaults: pd on a joint the model actuates. (Its run
    # is not waited for: the next edit follows at once, as a person's would, and its run has both.)
    detail.get_by_label("law type").select_option("pd")
    detail.get_by_role("button", name="add law").click()
    expect(detail.locator("fieldset.graph-law legend")).to_contain_text("pd hip")
    expect(detail.get_by_label("kp", exact=True)).to_have_value("300")
    assert state(page, "spec")["graph"]["states"][-1]["laws"] == [
        {"type": "pd", "joint": "hip", "target": 0.0, "kp": 300.0, "kd": 30.0}]

    # A transition flight -> hold when t >= 0.6, typed in the expression language: the run enters hold in the
    # flight after the first hop, at 0.6 s, and stays there (hold has no way out).
    click_state(page, "flight")
    detail.get_by_label("new transition to").select_option("hold")
    commit_field(page, detail.get_by_label("new transition condition"), "t >= 0.6")  # Enter adds it
    expect(panel.locator('.graph-edge[aria-label="transition flight to hold: t >= 0.6"]')).to_have_count(1)
    page.wait_for_function("""() => { const s = physanim.state;
        return s.job && s.motionJobId === s.jobId && s.motion.graph.edges.some((e) => e.target === 'hold'); }""",
                           timeout=RUN_MS)
    into = state(page, "job")
    assert into["status"] == "succeeded", into
    assert state(page, "lastSubmittedSpec")["graph"]["states"][-1]["laws"][0]["joint"] == "hip"
    m_into = state(page, "motion.graph")
    seq = entered(m_into)
    assert seq[-1] == "hold" and seq[:-1] == before[:len(seq) - 1], seq
    switch = [s for s in m_into["switches"] if s["target"] == "hold"]
    assert len(switch) == 1 and switch[0]["source"] == "flight" and 0.6 <= switch[0]["time"] < 0.62, switch
    spec_into = state(page, "spec")

    # The transition compression -> thrust removed (its x in compression's list): thrust is never entered.
    click_state(page, "compression")
    detail.get_by_role("button", name="remove transition compression to thrust").click()
    expect(panel.locator('.graph-edge[aria-label^="transition compression to thrust"]')).to_have_count(0)
    cut = wait_for_new_motion(page, into["id"], timeout=RUN_MS)
    assert cut["status"] == "succeeded", cut
    m_cut = state(page, "motion.graph")
    thrust = m_cut["states"].index("thrust")
    assert thrust not in m_cut["state_index"] and "thrust" not in entered(m_cut), entered(m_cut)
    assert [t["to"] for t in state(page, "spec")["graph"]["states"][2]["transitions"]] == ["flight"]
    page.locator(".app").screenshot(path=str(artifacts / "graph_structure_edit.png"))

    # Undo (focus away from the fields): the spec with the transition, and its motion, come back.
    page.mouse.click(5, 5)
    page.keyboard.press("Control+z")
    undone = wait_for_new_motion(page, cut["id"], timeout=RUN_MS)
    assert undone["status"] == "succeeded", undone
    assert state(page, "spec") == spec_into
    again = state(page, "motion.graph")
    assert again["switches"] == m_into["switches"] and again["state_index"] == m_into["state_index"]
    expect(panel.locator('.graph-edge[aria-label^="transition compression to thrust"]')).to_have_count(1)

    # A rename: hold becomes rest, and flight's transition into it follows; the run enters rest.
    click_state(page, "hold")
    commit_field(page, detail.get_by_label("state name"), "rest")
    expect(panel.locator('.graph-node[data-state="rest"]')).to_have_count(1)
    renamed = wait_for_new_motion(page, undone["id"], timeout=RUN_MS)
    assert renamed["status"] == "succeeded", renamed
    graph = state(page, "spec")["graph"]
    assert [t["to"] for t in graph["states"][0]["transitions"]] == ["touchdown", "rest"]
    assert "hold" not in [s["name"] for s in graph["states"]]
    assert entered(state(page, "motion.graph"))[-1] == "rest"

    assert unexpected(console_errors) == []
