"""The studio's API client is checked against openapi.yaml: every request the page's code makes (a method and
a path, written as a literal or a template in frontend/src) is an operation of the contract, with only the
query parameters that operation declares. A route renamed or removed on the server fails here, not in a
person's browser."""

import re
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[2]
SOURCES = sorted((REPO / "frontend" / "src").glob("*.js"))
# send('GET', url) / request('POST', `/api/jobs/${id}/cancel`) / fetchFn(`/api/graphs/${name}`) (a GET)
CALL = re.compile(r"""(?:request|send)\(\s*'([A-Z]+)',\s*([`'])(/api/[^`']*)\2"""
                  r"""|(?:fetchFn|fetch)\(\s*([`'])(/api/[^`']*)\4""")
NAMED_URL = re.compile(r"""const (\w+) = `(/api/[^`]*)`;""")
METHOD_OF_NAMED = re.compile(r"""(?:request|send)\(\s*'([A-Z]+)',\s*(\w+)\s*[,)]""")
READ_EVENTS = re.compile(r"""readEvents\(\s*`(/api/[^`]*)`""")


def contract() -> dict[tuple[str, str], set[str]]:
    """(METHOD, path template) -> its query parameters' names."""
    doc = yaml.safe_load((REPO / "openapi.yaml").read_text())
    out = {}
    for path, item in doc["paths"].items():
        for method, op in item.items():
            if method in ("get", "post", "put", "delete", "patch"):
                out[(method.upper(), path)] = {p["name"] for p in op.get("parameters", []) if p["in"] == "query"}
    return out


def calls() -> list[tuple[str, str, str]]:
    """(METHOD, url as written, file) of every request in the client code."""
    found = []
    for source in SOURCES:
        text = source.read_text()
        for m in CALL.finditer(text):
            method, url = (m.group(1), m.group(3)) if m.group(1) else ("GET", m.group(5))
            found.append((method, url, source.name))
        urls = [(m.start(), m.group(1), m.group(2)) for m in NAMED_URL.finditer(text)]
        for m in METHOD_OF_NAMED.finditer(text):  # send('GET', url): the nearest `const url = ...` above it
            above = [u for at, name, u in urls if name == m.group(2) and at < m.start()]
            if above:
                found.append((m.group(1), above[-1], source.name))
        found += [("GET", url, source.name) for url in READ_EVENTS.findall(text)]
    return found


def operation(method: str, url: str, ops: dict[tuple[str, str], set[str]]) -> tuple[str, set[str]] | None:
    path, _, query = url.partition("?")
    for (m, template), params in ops.items():
        pattern = "^" + re.sub(r"\\\{[^/]+?\\\}", r"[^/]+", re.escape(template)) + "$"
        concrete = re.sub(r"\$\{[^}]*\}", "x", path)
        if m == method and re.match(pattern, concrete) and (template.count("{") or concrete == template):
            return template, {k for k in re.findall(r"([A-Za-z_]+)=", query)} - params
    return None


def test_every_request_the_page_makes_is_an_operation_of_the_contract() -> None:
    ops = contract()
    made = calls()
    assert len(made) >= 12, made  # the client's requests were found (submit, job, jobs, result, cancel, ...)
    seen = set()
    for method, url, where in made:
        found = operation(method, url, ops)
        assert found is not None, f"{where}: {method} {url} is not an operation of openapi.yaml"
        template, unknown = found
        assert not unknown, f"{where}: {method} {url} sends query parameters {unknown} that {template} does not take"
        seen.add((method, template))
    # the check can fail: a path the contract lacks, and a query parameter its operation does not take
    assert operation("GET", "/api/jobs/${id}/replay", ops) is None
    assert operation("GET", "/api/jobs?page=${n}", ops) == ("/api/jobs", {"page"})
    for needed in [("POST", "/api/jobs"), ("GET", "/api/jobs/{job_id}/events"), ("GET", "/api/jobs/{job_id}/result"),
                   ("POST", "/api/jobs/{job_id}/cancel"), ("GET", "/api/models/{name}/coordinates")]:
        assert needed in seen, f"the client no longer makes {needed}; the check would not see it drift"
