"""Imported models in the job store: added once by name, read back whole, listed by name."""

from pathlib import Path

from physanim.jobs.store import JobStore
from physanim.models import load_model


def test_a_model_is_stored_once_and_read_back(tmp_path: Path) -> None:
    store = JobStore(f"sqlite:///{tmp_path / 'jobs.db'}")
    store.migrate()
    model = load_model("acrobot").model_copy(update={"name": "my_acrobot"})
    assert store.add_model("my_acrobot", "mjcf", model, ["a warning"])
    assert not store.add_model("my_acrobot", "urdf", load_model("pendulum"), [])  # the name is taken
    stored = store.stored_model("my_acrobot")
    assert stored is not None and stored.model == model and stored.warnings == ["a warning"]
    assert stored.format == "mjcf" and stored.created_at.tzinfo is not None
    assert [s.name for s in store.stored_models()] == ["my_acrobot"]
    assert store.stored_model("nobody") is None
    store.close()
