"""A child process that dies with its parent: no process of a job outlives the process that ran it.

Linux's PR_SET_PDEATHSIG has the kernel send SIGKILL to this process when the thread that forked it
ends, however it ends (a SIGKILL of the server included, which no handler sees). The job processes the
zygote forks, the zygote itself, a tune job's rollout workers and an rq work-horse each ask for it, so
killing the server (or the rq worker) kills the whole tree below it. Elsewhere it does nothing.

A job process also leads a process group of its own (lead_process_group), and a cancel or a timeout kills
the group (kill_group): the C compiler a job runs while it builds a solver (gcc and its cc1, which ask the
kernel for nothing) dies with the job instead of compiling on for minutes. When the server itself is killed
the kernel kills the job, but not the compiler: that one finishes its file and exits (the cache keeps it).
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys

PR_SET_PDEATHSIG = 1


def die_with_parent(parent_pid: int | None = None) -> None:
    """From now on, this process is killed when its parent dies. `parent_pid`: the parent it was forked from,
    so that a parent that died before this call (a race with the kernel's bookkeeping) is noticed too."""
    if not sys.platform.startswith("linux"):
        return
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        return
    if parent_pid is not None and os.getppid() != parent_pid:
        os._exit(1)  # orphaned already: adopted by init before the request took effect


def lead_process_group() -> None:
    """This process leads a process group of its own: its children (a compiler) are killed with it."""
    try:
        os.setpgid(0, 0)
    except OSError:  # already a group or session leader
        pass


def kill_group(pid: int) -> bool:
    """SIGKILL to the process group `pid` led (what is left of it, even once the leader is gone), or to `pid`
    alone if it led none; False if nothing was there to kill."""
    try:
        os.killpg(pid, signal.SIGKILL)
        return True
    except ProcessLookupError:  # no such group: the job never made one
        pass
    try:
        os.kill(pid, signal.SIGKILL)
        return True
    except ProcessLookupError:
        return False


def kill_tree(pid: int) -> None:
    """SIGKILL to `pid` and every process below it (read off /proc: a compiler's cc1 and as, which stay in the
    job's process group so that a cancel of the job still reaches them)."""
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc") if os.path.isdir("/proc") else ():
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", "rb") as f:
                stat = f.read()
        except OSError:  # gone meanwhile
            continue
        fields = stat[stat.rfind(b")") + 2:].split()  # after "pid (comm) ": state, ppid, ...
        children.setdefault(int(fields[1]), []).append(int(entry))
    tree, k = [pid], 0
    while k < len(tree):
        tree += children.get(tree[k], [])
        k += 1
    for p in tree:
        try:
            os.kill(p, signal.SIGKILL)
        except ProcessLookupError:
            pass
