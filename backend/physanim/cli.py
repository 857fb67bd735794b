"""physanim serve | solve SPEC.json [-o MOTION.json|.csv|.bvh|...] | worker | migrate | keys create|list|revoke |
import-model FILE | openapi [-o openapi.yaml]"""

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import ValidationError

if TYPE_CHECKING:
    from physanim.models.schema import Model


SHUTDOWN_GRACE_S = 2  # s a stop of `physanim serve` waits for open responses


LOOPBACK = ("127.0.0.1", "localhost", "::1")


def _serve(args: argparse.Namespace) -> int:
    import uvicorn

    from physanim.settings import get_settings

    if args.host not in LOOPBACK and not get_settings().require_keys and not args.open:
        print(f"physanim: refusing to serve {args.host} open (any client would see and cancel every job): set "
              "PHYSANIM_REQUIRE_KEYS=1 and create keys (physanim keys create --owner NAME), or pass --open",
              file=sys.stderr)
        return 2

    # an event stream of a running job would otherwise hold the server up until the job ends
    uvicorn.run("physanim.api.app:create_app", factory=True, host=args.host, port=args.port, log_level="info",
                timeout_graceful_shutdown=SHUTDOWN_GRACE_S)
    return 0


def _solve(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from physanim import tasks
    from physanim.jobs.outcome import job_outcome
    from physanim.motion.export import NotExportable
    from physanim.progress import Progress

    _use_stored_models()
    try:
        data = json.loads(Path(args.spec).read_text())
        spec = tasks.parse_spec(data)
    except (OSError, json.JSONDecodeError) as err:
        print(f"physanim: cannot read {args.spec}: {err}", file=sys.stderr)
        return 2
    except ValidationError as err:
        for e in err.errors():
            path = ".".join(str(p) for p in e["loc"]) or "spec"
            print(f"physanim: {args.spec}: {path}: {e['msg']}", file=sys.stderr)
        return 2
    try:
        form = _output_format(args.output)
    except ValueError as err:
        print(f"physanim: {err}", file=sys.stderr)
        return 2
    bar = tqdm(desc=f"{spec.kind}", unit="it", file=sys.stderr)

    def report(progress: Progress) -> None:
        bar.update(1)
        bar.set_postfix(objective=progress.objective, violation=progress.constraint_violation, refresh=False)

    motion = tasks.solve(spec, report=report).motion
    bar.close()
    status, error = job_outcome(motion)
    if args.output:
        try:
            Path(args.output).write_bytes(_written(motion, spec, form))
        except NotExportable as err:
            print(f"physanim: cannot write {args.output}: {err}", file=sys.stderr)
            return 2
    else:
        sys.stdout.write(motion.model_dump_json() + "\n")
    s = motion.solver
    figures = [] if s.objective is None else [f"objective {s.objective:.6g}"]  # a simulation has none
    figures += [] if s.constraint_violation is None else [f"constraint violation {s.constraint_violation:.2e}"]
    print(f"physanim: {status} ({s.return_status}) in {s.iterations} iterations, "
          + ", ".join([*figures, f"{s.wall_time_s * 1000:.1f} ms"]), file=sys.stderr)
    if error:
        print(f"physanim: {error['message']}", file=sys.stderr)
    return 0 if status == "succeeded" else 1


def _use_stored_models() -> None:
    """A spec may name an imported model: it is looked up, when a name is not a built-in's, in the job
    store this machine's server keeps (its settings' database). No store (never served here, or its
    database away): only built-in and inline models, and the spec's error says so."""
    from physanim.api.stored_models import stored_lookup
    from physanim.jobs.store import JobStore
    from physanim.models.library import use_stored_models
    from physanim.settings import get_settings

    def lookup(name: str) -> "Model | None":
        url = get_settings().database_url or ""
        if url.startswith("sqlite:///") and not Path(url.removeprefix("sqlite:///")).exists():
            return None  # opening it would create an empty store
        try:
            store = JobStore(url)
            try:
                return stored_lookup(store)(name)
            finally:
                store.close()
        except Exception:  # noqa: BLE001 (a store without the models table, or a database away)
            return None

    use_stored_models(lookup)


def _output_format(output: str | None) -> str | None:
    """The export format an output file's suffix names; None for .json (the Motion itself). An unknown
    suffix is refused before solving, in words."""
    from physanim.motion.export import FORMATS

    suffix = Path(output).suffix.lower() if output else ".json"
    if suffix == ".json":
        return None
    by_suffix = {f.suffix: f.name for f in FORMATS.values()}
    if suffix not in by_suffix:
        raise ValueError(f"cannot write {output}: the output's suffix picks the format, one of "
                         f"{', '.join(['.json', *by_suffix])}")
    return by_suffix[suffix]


def _written(motion: Any, spec: Any, form: str | None) -> bytes:
    """The Motion as its JSON (form None) or in the export format `form`, with the spec's model."""
    from physanim.motion.export import FORMATS
    from physanim.tasks import model_of

    return motion.model_dump_json().encode() if form is None else FORMATS[form].write(motion, model_of(spec))


def _worker(args: argparse.Namespace) -> int:
    from physanim.jobs.rq_worker import run_worker, worker_alive

    if args.check:
        alive = worker_alive()
        print(f"physanim: {'a' if alive else 'no'} worker of this host is heartbeating on the queue", file=sys.stderr)
        return 0 if alive else 1
    run_worker(burst=args.burst, name=args.name, interactive_only=args.interactive_only)
    return 0


def _migrate(args: argparse.Namespace) -> int:
    from physanim.jobs.store import JobStore
    from physanim.settings import get_settings

    store = JobStore(get_settings().database_url or "")
    store.migrate()
    store.close()
    print("physanim: the job store is at the newest migration", file=sys.stderr)
    return 0


def _import_model(args: argparse.Namespace) -> int:
    from physanim.api.errors import DomainError
    from physanim.api.stored_models import import_and_store
    from physanim.jobs.store import JobStore
    from physanim.settings import get_settings

    path = Path(args.file)
    store = JobStore(get_settings().database_url or "")
    store.migrate()
    try:  # the file's path lets MuJoCo and yourdfpy find what it includes (meshes, <include> files)
        model, warnings = import_and_store(store, args.format or ("urdf" if path.suffix == ".urdf" else "mjcf"),
                                           path.read_text(), name=args.name, path=path)
    except DomainError as error:
        print(f"physanim: {args.file}: {error.message}", file=sys.stderr)
        return 2
    finally:
        store.close()
    for warning in warnings:
        print(f"physanim: warning: {warning}", file=sys.stderr)
    print(f"physanim: stored '{model.name}' ({len(model.bodies)} bodies, {model.nv} DOFs, {model.nu} actuators)",
          file=sys.stderr)
    return 0


def _keys(args: argparse.Namespace) -> int:
    """API keys in the job store of this machine's settings (PHYSANIM_DATABASE_URL)."""
    from physanim.jobs.store import JobStore
    from physanim.settings import get_settings

    store = JobStore(get_settings().database_url or "")
    store.migrate()
    try:
        if args.action == "create":
            key, secret = store.add_key(args.owner, admin=args.admin)
            print(f"physanim: key {key.id} for owner '{key.owner}'{' (admin)' if key.admin else ''}; its secret, "
                  "shown this once:", file=sys.stderr)
            print(secret)
        elif args.action == "list":
            for key in store.keys():
                state = "revoked" if key.revoked else "live"
                print(f"{key.id}  {key.owner}  {'admin' if key.admin else 'user'}  {state}  "
                      f"{key.created_at.isoformat(timespec='seconds')}")
        elif not store.revoke_key(args.id):
            print(f"physanim: no live key {args.id}", file=sys.stderr)
            return 2
    finally:
        store.close()
    return 0


def _openapi(args: argparse.Namespace) -> int:
    from physanim.api.openapi import openapi_yaml

    text = openapi_yaml()
    if args.output:
        Path(args.output).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="physanim", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    serve = sub.add_parser("serve", help="run the API and the studio page")
    serve.add_argument("--host", default="127.0.0.1")
    serve.add_argument("--port", type=int, default=8000)
    serve.add_argument("--open", action="store_true", help="serve a non-loopback host without requiring API keys")
    serve.set_defaults(run=_serve)
    solve = sub.add_parser("solve", help="solve a task spec without the server")
    solve.add_argument("spec", help="task spec (JSON file)")
    solve.add_argument("-o", "--output", help="write the Motion here (default: standard output as JSON); the suffix "
                       "picks the format: .json, or an export format's (.csv, .bvh, ...)")
    solve.set_defaults(run=_solve)
    worker = sub.add_parser("worker", help="run an RQ worker (engine rq; PHYSANIM_REDIS_URL, PHYSANIM_DATABASE_URL)")
    worker.add_argument("--burst", action="store_true", help="stop when the queue is empty")
    worker.add_argument("--name", help="worker name (default: physanim-HOST-PID)")
    worker.add_argument("--interactive-only", action="store_true", help="take interactive jobs only (a slot kept "
                        "for short jobs a person waits for; every worker takes them first)")
    worker.add_argument("--check", action="store_true", help="exit 0 if a worker of this host is heartbeating on "
                        "the queue, else 1 (a health check); starts no worker")
    worker.set_defaults(run=_worker)
    migrate = sub.add_parser("migrate", help="apply the job store's migrations")
    migrate.set_defaults(run=_migrate)
    imports = sub.add_parser("import-model", help="import an MJCF or URDF file into the job store (docs/models.md)")
    imports.add_argument("file", help="the .xml (MJCF) or .urdf file")
    imports.add_argument("--name", help="store it under this name (default: the file's model name)")
    imports.add_argument("--format", choices=["mjcf", "urdf"], help="default: urdf for .urdf, else mjcf")
    imports.set_defaults(run=_import_model)
    keys = sub.add_parser("keys", help="API keys: create (prints the secret once), list, revoke")
    actions = keys.add_subparsers(dest="action", required=True)
    create = actions.add_parser("create", help="a new key for an owner")
    create.add_argument("--owner", required=True, help="who the key's jobs belong to (up to 64 characters)")
    create.add_argument("--admin", action="store_true", help="the key sees and cancels every owner's jobs")
    actions.add_parser("list", help="every key: id, owner, role, live or revoked, created")
    revoke = actions.add_parser("revoke", help="revoke a key by its id")
    revoke.add_argument("id")
    keys.set_defaults(run=_keys)
    openapi = sub.add_parser("openapi", help="print the OpenAPI contract as YAML")
    openapi.add_argument("-o", "--output")
    openapi.set_defaults(run=_openapi)
    args = parser.parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
