"""Every kind whose spec needs more than its kind, and every kind whose bare spec would show nothing, opens
in the studio on its schema's example: a person picks the kind from the list (which solves nothing, and may
show that kind's last result from the jobs list), puts back its default (JSON tab, Default), presses Solve,
and the page plays a motion in which some body moves at least 5 cm, with no 422 and no console errors."""

import math

import pytest
from playwright.sync_api import Page
from studio_page import get_json, state, unexpected

SOLVE_MS = 240_000  # a control graph's first build takes ~10 s, more on a busy machine


def kinds_with_examples(base: str) -> list[str]:
    return [t["kind"] for t in get_json(f"{base}/api/tasks") if t["spec_schema"].get("examples")]


@pytest.mark.parametrize("kind", ["simulate", "inverse", "hybrid", "tracking", "locomotion", "control_graph",
                                  "spacetime", "san", "fish", "fish_behaviour"])
def test_a_kind_opens_on_a_spec_the_server_accepts(page: Page, physanim_server, console_errors, kind: str) -> None:
    assert kind in kinds_with_examples(physanim_server.url)
    page.goto("/?autosolve=0")
    page.wait_for_function("window.physanim?.state?.ready === true")
    page.get_by_label("task kind").select_option(kind)
    page.wait_for_function(f"physanim.state.spec.kind === '{kind}'")
    page.get_by_role("tab", name="JSON").click()
    page.get_by_role("button", name="Default").click()
    page.get_by_role("button", name="Solve", exact=True).click()
    page.wait_for_function(f"""() => {{ const s = physanim.state;
        return s.job && ['succeeded', 'failed', 'infeasible', 'cancelled'].includes(s.job.status)
               && s.job.kind === '{kind}' && s.motion?.kind === '{kind}'; }}""", timeout=SOLVE_MS)
    job = state(page, "job")
    assert job["status"] == "succeeded", job
    motion = state(page, "motion")
    assert motion["times"], "a motion to play"
    moved = max(max(math.dist(p, track["position"][0]) for p in track["position"])
                for track in motion["bodies"].values())
    assert moved >= 0.05, f"no body moves 5 cm ({moved:.3f} m): a default should show a motion"
    assert unexpected(console_errors) == []
