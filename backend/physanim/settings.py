"""One validated Settings, read once from the environment (PHYSANIM_*)."""

import os
from functools import lru_cache
from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

REPO_ROOT = Path(__file__).resolve().parents[2]


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="PHYSANIM_", extra="ignore")

    engine: Literal["embedded", "rq"] = Field(default="embedded", description="job engine")
    redis_url: str = Field(default="redis://127.0.0.1:6379/0", description="rq engine: the queue's Redis")
    queue_name: str = Field(default="physanim", description="rq engine: the RQ queue jobs go to")
    heartbeat_s: float = Field(default=5.0, gt=0, description="rq engine: a worker silent for 3 heartbeats is dead")
    job_timeout_s: float = Field(default=3600.0, gt=0, description="a job running longer fails as timed out")
    data_dir: Path = Field(default=REPO_ROOT / "var", description="where the embedded store lives")
    database_url: str | None = Field(default=None, description="SQLAlchemy URL; default SQLite under data_dir")
    frontend_dir: Path = Field(default=REPO_ROOT / "frontend")
    max_parallel_jobs: int = Field(
        default_factory=lambda: max(1, (os.cpu_count() or 2) - 1), ge=1, description="embedded engine: jobs at once"
    )
    cancel_grace_s: float = Field(default=2.0, ge=0, description="seconds between the stop flag and the kill")
    # Priority classes (jobs/scheduling.py): a short job a person waits for is not queued behind long ones
    interactive_slots: int = Field(default=1, ge=0, description="embedded engine: job slots beside "
                                   "max_parallel_jobs that only interactive jobs take")
    interactive_timeout_s: float = Field(default=120.0, gt=0, description="an interactive job running longer "
                                         "fails as timed out (it was not short: submit it as batch)")
    max_body_bytes: int = Field(default=32 * 2**20, ge=1024, description="request bodies over this many bytes are "
                                                                        "refused with 413 before they are read")
    # Accounts and limits (README, "Keys and limits")
    require_keys: bool = Field(default=False, description="every /api/jobs request needs an API key "
                               "(Authorization: Bearer <key>); off, a request without one is the open server's "
                               "single user, who sees every job")
    admin_key: str | None = Field(default=None, min_length=16, description="a key to create at start-up for "
                                  "owner 'admin' (sees every job), if it is not there yet: how a deployment gets "
                                  "its first key from a secret")
    submit_rate_per_minute: int = Field(default=120, ge=1, description="POST /api/jobs per owner per minute "
                                        "(a burst of as many, refilled evenly); over it: 429 with Retry-After")
    max_unfinished_jobs: int = Field(default=50, ge=1, description="queued and running jobs per owner; over it: 429")
    max_event_streams: int = Field(default=20, ge=1, description="event streams one owner may hold open in one API "
                                   "process; over it: 429 (the studio holds one per job it follows)")
    # Task limits, enforced at validation so a request never starts a job it cannot finish.
    max_steps: int = Field(default=200_000, ge=3, description="time samples per task")
    max_duration_s: float = Field(default=600.0, gt=0, description="simulated seconds per task")
    max_result_numbers: int = Field(default=5_000_000, ge=1000, description="numbers a result may carry (about "
                                    "20 bytes each as JSON): a spec whose output_every would keep more is a 422")

    @model_validator(mode="after")
    def _default_database(self) -> "Settings":
        if self.database_url is None:
            self.database_url = f"sqlite:///{self.data_dir / 'physanim.sqlite3'}"
        return self


@lru_cache
def get_settings() -> Settings:
    return Settings()
