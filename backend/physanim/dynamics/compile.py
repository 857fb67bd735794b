"""Compile hot casadi.Functions to C with the system compiler, cached on disk by the code's hash.

The key is the SHA-256 of the generated C source plus compiler and flags: the same expression
always finds its shared library again, in any process, and a changed model or algorithm gets a
new one. Without a compiler (or with PHYSANIM_NO_COMPILE=1) the Function is returned as is and
runs in CasADi's virtual machine: slower, same numbers.

Compilation is bounded in time (PHYSANIM_COMPILE_TIMEOUT_S, 120 s): a compiler still running then is
killed with everything it started, the Function runs interpreted, and a marker beside the library
says so, so no later process waits for that source again (an inline 64-body model once held a job
slot for 234 s compiling).
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca

from physanim import cache
from physanim.lifetime import kill_tree

log = logging.getLogger(__name__)

CACHE_ENV = "PHYSANIM_CACHE_DIR"
NO_COMPILE_ENV = "PHYSANIM_NO_COMPILE"
TIMEOUT_ENV = "PHYSANIM_COMPILE_TIMEOUT_S"
DEFAULT_TIMEOUT_S = 120.0
DEFAULT_FLAGS = ("-O2", "-fno-math-errno")  # errno-free sqrt/sin keep the code vectorizable and short
LOADED = 512  # compiled functions kept loaded per process


def cache_dir() -> Path:
    """Where compiled functions live: $PHYSANIM_CACHE_DIR, else $XDG_CACHE_HOME/physanim, else ~/.cache/physanim."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "physanim" / "casadi"


def compiler() -> str | None:
    """Path of the C compiler ($CC, gcc or cc), or None when there is none or compilation is switched off."""
    if os.environ.get(NO_COMPILE_ENV, "") not in ("", "0"):
        return None
    for name in (os.environ.get("CC"), "gcc", "cc"):
        if name and (path := shutil.which(name)):
            return path
    return None


def compile_function(
    f: ca.Function, *, flags: tuple[str, ...] = DEFAULT_FLAGS, directory: Path | None = None
) -> ca.Function:
    """f as compiled C (an external Function with the same inputs and outputs), or f itself without a compiler."""
    cc = compiler()
    if cc is None:
        return f
    name = f.name()
    generator = ca.CodeGenerator(f"{name}.c", {"with_header": False})
    generator.add(f)
    source = generator.dump()
    key = hashlib.sha256("\0".join([source, cc, *flags, ca.__version__]).encode()).hexdigest()[:24]
    library = (directory or cache_dir()) / f"{name}_{key}.so"
    # loaded once per process (a failure too: the interpreter serves, gcc is not retried every call)
    return cache.memo("dynamics.compiled", str(library), lambda: _load(f, cc, flags, source, library),
                      size=LOADED)


def compile_timeout_s() -> float:
    """How long one compilation may take before the interpreter serves instead ($PHYSANIM_COMPILE_TIMEOUT_S)."""
    try:
        value = float(os.environ.get(TIMEOUT_ENV, DEFAULT_TIMEOUT_S))
    except ValueError:
        return DEFAULT_TIMEOUT_S
    return value if value > 0 else DEFAULT_TIMEOUT_S


def too_slow_marker(library: Path) -> Path:
    """Written when compiling `library` ran out of time: later processes use the interpreter at once."""
    return library.with_name(library.name + ".too-slow")


def _load(f: ca.Function, cc: str, flags: tuple[str, ...], source: str, library: Path) -> ca.Function:
    """The library built if it is not on disk yet, and loaded; f itself when either fails."""
    name = f.name()
    if not library.exists():
        if too_slow_marker(library).exists():
            return f
        try:
            _build(cc, flags, source, library)
        except subprocess.TimeoutExpired:
            log.warning("compiling %s took over %g s; it runs interpreted (slower, the same numbers)", name,
                        compile_timeout_s())
            with contextlib.suppress(OSError):
                too_slow_marker(library).write_text(f"compiling took over {compile_timeout_s():g} s\n")
            return f
        except (OSError, subprocess.CalledProcessError) as error:
            detail = getattr(error, "stderr", "") or error
            log.warning("compiling %s failed, using the interpreter: %s", name, detail)
            return f
    try:
        compiled = ca.external(name, str(library))
    except RuntimeError as error:  # e.g. a library truncated by a full disk: drop it, build it next time
        log.warning("loading %s failed, using the interpreter: %s", library, error)
        library.unlink(missing_ok=True)
        return f
    return compiled


def _build(cc: str, flags: tuple[str, ...], source: str, library: Path) -> None:
    library.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=library.parent) as tmp:
        c_file, so_file = Path(tmp) / "f.c", Path(tmp) / library.name
        c_file.write_text(source)
        process = subprocess.Popen([cc, *flags, "-shared", "-fPIC", "-o", str(so_file), str(c_file), "-lm"],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            out, err = process.communicate(timeout=compile_timeout_s())
        except subprocess.TimeoutExpired:
            kill_tree(process.pid)  # the compiler and what it runs (cc1, as), which would compile on
            process.communicate()
            raise
        if process.returncode != 0:
            raise subprocess.CalledProcessError(process.returncode, cc, out, err)
        os.replace(so_file, library)  # atomic: a concurrent job sees no library or a whole one
