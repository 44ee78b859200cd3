"""Run hostile cases in a child process with a memory limit and timeouts.

A crash (a signal, such as the C stack overflow of a deep URDF), a hang or an exhausted memory limit
in a case ends the child, not the test session: the parent reports it as that case's outcome.
A case's ``seconds`` is the CPU time it took (the machine may be shared), ``wall`` its wall
time. Each case is a snippet of Python run with ``pinarm`` imported; it may set ``result`` to a value to
report. Its outcome is ``"ok"``, ``"error"`` (a :class:`pinarm.PinarmError`), ``"raw"`` (any other
exception), ``"timeout"`` or ``"crash"``.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

MEMORY_LIMIT = 3 * 2**30
"""The child's address space [bytes] (RLIMIT_AS): enough for pinarm, Pinocchio and a 100-joint arm."""

CASE_TIMEOUT = 30
"""The longest a case may run [s] before it counts as a hang."""

SRC = Path(__file__).resolve().parents[2] / "src"

CHILD = r"""
import json, signal, sys, time, warnings
warnings.simplefilter("ignore")
import pinarm

class Hang(BaseException):
    pass

def alarm(*_):
    raise Hang()

signal.signal(signal.SIGALRM, alarm)
cases, timeout, preload = json.loads(sys.stdin.read())
for module in preload:  # imported before the clock starts
    __import__(module)
for name, code in cases.items():
    print("START " + name, flush=True)
    ns = {"pinarm": pinarm}
    start, wall = time.process_time(), time.perf_counter()
    signal.alarm(timeout)
    try:
        exec(compile(code, name, "exec"), ns)
        out = {"outcome": "ok", "result": repr(ns.get("result"))[:2000]}
    except Hang:
        out = {"outcome": "timeout", "message": f"no result after {timeout} s"}
    except pinarm.PinarmError as err:
        out = {"outcome": "error", "type": type(err).__name__, "message": str(err)}
    except BaseException as err:
        out = {"outcome": "raw", "type": type(err).__name__, "message": str(err)[:2000]}
    finally:
        signal.alarm(0)
    out["seconds"] = time.process_time() - start  # CPU time: other processes do not count
    out["wall"] = time.perf_counter() - wall
    print("RESULT " + json.dumps({name: out}), flush=True)
"""


def _limit_memory(limit: int) -> None:
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def run_cases(
    cases: Mapping[str, str],
    *,
    timeout: int = CASE_TIMEOUT,
    memory: int = MEMORY_LIMIT,
    cwd: str | Path | None = None,
    preload: tuple[str, ...] = (),
) -> dict[str, dict[str, Any]]:
    """Run every case in one child; returns each case's outcome (a dict with ``outcome``,
    ``type``, ``message``, ``result``, ``seconds``); ``preload`` names modules imported before
    the first case. After a crash, the cases left are re-run in a
    new child, so that one crash does not hide the others' outcomes."""
    results: dict[str, dict[str, Any]] = {}
    todo = dict(cases)
    while todo:
        env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MPLBACKEND="Agg")
        env["PYTHONPATH"] = os.pathsep.join([str(SRC), env.get("PYTHONPATH", "")])
        try:
            run = subprocess.run(
                [sys.executable, "-c", CHILD],
                input=json.dumps([todo, timeout, preload]),
                capture_output=True,
                text=True,
                timeout=timeout * len(todo) + 60,
                preexec_fn=lambda: _limit_memory(memory),
                env=env,
                cwd=cwd,
                check=False,
            )
            stdout, code = run.stdout, run.returncode
        except subprocess.TimeoutExpired as err:
            stdout = err.stdout.decode() if isinstance(err.stdout, bytes) else (err.stdout or "")
            code = None
        current = None
        for line in stdout.splitlines():
            if line.startswith("START "):
                current = line[6:]
            elif line.startswith("RESULT "):
                results.update(json.loads(line[7:]))
                current = None
        for name in list(todo):
            if name in results:
                del todo[name]
        if todo:  # the child died in `current` (or before the first case)
            name = current if current in todo else next(iter(todo))
            how = "timeout" if code is None else "crash"
            results[name] = {"outcome": how, "message": f"exit status {code}", "seconds": None}
            del todo[name]
    return results
