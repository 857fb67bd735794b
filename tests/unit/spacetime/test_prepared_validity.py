"""What a kind's `prepare` builds (in the process jobs fork from) includes the rollouts its validity check
re-simulates with: the job itself builds none (issue 19: the validity functions were built in every job)."""

import json
from pathlib import Path

from physanim import cache, tasks

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def test_a_prepared_structure_solves_and_checks_without_building_a_rollout() -> None:
    """The spacetime kind (the jump's `prepare` calls the same `prepare_resimulation`)."""
    spec = tasks.parse_spec(json.loads((EXAMPLES / "spacetime_particle.json").read_text()))
    cache.store("simulation.rollouts").clear()
    tasks.prepare(spec)
    built = cache.sizes()["simulation.rollouts"]
    assert built >= 1
    motion = tasks.solve(spec).motion
    assert any("resimulated" in k for k in motion.validity), motion.validity  # the check ran
    assert cache.sizes()["simulation.rollouts"] == built
