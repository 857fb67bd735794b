"""The 3D humanoid's control graph in the studio, as the planar ones: the humanoid_walk preset solved in real
Chromium shows its four SIMBICON states and an arrow per transition, the active state follows the playhead as
motion.graph.state_index says, and the walking figure plays with no console error."""

from playwright.sync_api import Page, expect
from studio_page import solve_in_page, state, unexpected

RUN_MS = 240_000  # the humanoid's graph step compiles once (tens of seconds on a busy machine)
SPEC = {"kind": "control_graph", "graph": "humanoid_walk", "duration": 3.0}


def test_the_humanoid_walk_graph_is_drawn_and_follows_the_playhead(page: Page, physanim_server, console_errors,
                                                                   artifacts) -> None:
    _, motion = solve_in_page(page, SPEC, "s.motion?.graph", timeout=RUN_MS)
    graph = motion["graph"]
    assert len(graph["states"]) == 4 and len(graph["switches"]) >= 4  # it stepped: both legs, twice
    panel = page.locator("#graph")
    expect(panel).to_be_visible()
    expect(panel.locator(".graph-node")).to_have_count(4)
    assert panel.locator(".graph-node text").all_text_contents() == graph["states"]
    expect(panel.locator(".graph-edge")).to_have_count(len(graph["edges"]))
    for t in (0.2, 1.1, 2.4):  # the lit state is the Motion's at that time
        page.evaluate(f"physanim.seek({t})")
        times, index = motion["times"], graph["state_index"]
        i = max(k for k, s in enumerate(times) if s <= t + 1e-12)
        page.wait_for_function(f"document.querySelector('#graph').dataset.active === {graph['states'][index[i]]!r}")
    pelvis = [p[0] for p in motion["bodies"]["pelvis"]["position"]]
    assert pelvis[-1] - pelvis[0] > 0.5  # it walked forward (about 0.6 m/s)
    assert state(page, "motion.model.name") == "humanoid"
    page.screenshot(path=str(artifacts / "humanoid-walk-graph.png"))
    assert unexpected(console_errors) == []
