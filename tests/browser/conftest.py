"""Browser tests: a live physanim server in a subprocess and Debian's Chromium.

The server runs exactly as a user starts it (uvicorn + the app factory), on a free loopback
port, with its SQLite store in a throwaway directory, and is stopped by its pid at teardown.
"""

from collections.abc import Iterator
from pathlib import Path

import pytest
from support import LiveServer, start_server

ARTIFACTS = Path(__file__).resolve().parent / "artifacts"
CHROMIUM = "/usr/bin/chromium"


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    if not Path(CHROMIUM).exists():
        pytest.fail(f"{CHROMIUM} is missing: `make test` installs Debian's chromium")
    return {**browser_type_launch_args, "executable_path": CHROMIUM,
            "args": ["--no-sandbox", "--disable-gpu", "--use-gl=angle", "--use-angle=swiftshader",
                     "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run",
                     "--disable-background-networking", "--disable-component-update",
                     "--disable-sync"]}


@pytest.fixture(scope="session")
def browser_context_args(browser_context_args):
    # Wide enough for the side panel, viewport, timeline and plots at their intended sizes.
    return {**browser_context_args, "viewport": {"width": 1440, "height": 900}}


@pytest.fixture(scope="session")
def physanim_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    server = start_server(tmp_path_factory.mktemp("physanim-data"))
    yield server
    server.stop()


@pytest.fixture(scope="session")
def base_url(physanim_server) -> str:
    # pytest-playwright passes this to every page, so page.goto("/") opens the studio.
    return physanim_server.url


@pytest.fixture
def console_errors(page):
    """Console errors and uncaught exceptions of the page, collected while the test runs. Chromium
    logs every refused request too ("Failed to load resource"); those carry their URL, so a test
    can allow the ones it provokes on purpose (a 422 for an invalid spec) and nothing else."""
    errors: list[str] = []

    def on_console(m):
        if m.type == "error":
            url = (m.location or {}).get("url", "")
            errors.append(f"console: {m.text}" + (f" [{url}]" if url else ""))

    page.on("console", on_console)
    page.on("pageerror", lambda e: errors.append(f"pageerror: {e} {getattr(e, 'stack', '')}"))
    return errors


@pytest.fixture(scope="session")
def artifacts() -> Path:
    ARTIFACTS.mkdir(exist_ok=True)
    return ARTIFACTS
