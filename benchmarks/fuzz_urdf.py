"""A mutation fuzz campaign of the URDF loader, each case in a child process with limits.

Mutates the paper's URDF and the robots of example-robot-data (truncations, cut spans, swapped and
repeated lines, hostile values, renamed elements, reserved names, deep chains of fixed links,
duplicated subtrees) and loads every mutant with :func:`pinarm.load_arm` in a child process whose
address space is limited (RLIMIT_AS) and whose every case has a timeout. Prints the counts:

    cases, loaded, refused (PinarmError), crashes (a signal), hangs (timeout), raw exceptions,
    silent wrong loads (loaded, but the model's mass, joint count or mass matrix disagrees with an
    independent reading of the XML), the worst load time (CPU and wall: the machine may be
    shared) and the children's peak memory.

It exits 1 if any crash, hang, raw exception or silent wrong load occurred.

Run: ``.venv/bin/python benchmarks/fuzz_urdf.py [N_CASES] [SEED]`` (default 2000 cases, seed 0;
CI-sized: a few minutes). ``--data-memory`` instead prints the memory of Pinocchio's ``Data`` by
nv (the measurements behind :data:`pinarm.arm.limits`).
"""

from __future__ import annotations

import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

MEMORY_LIMIT = 3 * 2**30
"""Each child's address space [bytes]."""
CASE_TIMEOUT = 20
"""[s] per case before it counts as a hang."""
BATCH = 250
"""Cases per child (a crash ends the batch; the rest run in a new child)."""

WEIRD = ("nan", "inf", "-1", "0", "1e308", "-1e308", "1e-320", "", "abc", "1 2", "0 0 0 0",
         "1" + "0" * 400, "&amp;", "universe", "root_joint")  # fmt: skip
NUMBER = re.compile(r"-?\d+(\.\d+)?(e-?\d+)?")
NAME = re.compile(r'name="([^"]+)"')

CHILD = r"""
import json, resource, signal, sys, time, warnings
import xml.etree.ElementTree as ET
import numpy as np
warnings.simplefilter("ignore")
import pinarm

class Hang(BaseException):
    pass

def alarm(*_):
    raise Hang()

def truth(path):
    # an independent reading of the XML: total mass and moving joints, None if unreadable
    try:
        root = ET.parse(path).getroot()
        masses = [link.find("inertial/mass") for link in root.findall("link")]
        mass = sum(float(m.get("value")) for m in masses if m is not None)
        names = {j.get("name") for j in root.findall("joint")}
        # a mimic joint whose leader exists follows it: no coordinate of its own
        moving = sum(j.get("type") in ("revolute", "continuous", "prismatic")
                     and not (j.find("mimic") is not None and j.find("mimic").get("joint") in names)
                     for j in root.findall("joint"))
        return mass, moving
    except Exception:
        return None

signal.signal(signal.SIGALRM, alarm)
paths, timeout = json.loads(sys.stdin.read())
for path in paths:
    print("START " + path, flush=True)
    start, wall = time.process_time(), time.perf_counter()
    signal.alarm(timeout)
    out = {}
    try:
        arm = pinarm.load_arm(path)
        out["outcome"] = "loaded"
        expected = truth(path)
        # M symmetric, positive semi-definite everywhere and definite somewhere (an arm may be
        # singular at some poses, such as a point mass on a joint's axis at q = 0)
        rng = np.random.default_rng(0)
        eig, wrong = [], False
        for q in [arm.neutral()] + [arm.random_configuration(rng) for _ in range(3)]:
            M = arm.mass_matrix(q)
            wrong |= not (np.isfinite(M).all() and np.allclose(M, M.T))
            eig.append(np.linalg.eigvalsh(M))
        scale = max(float(np.abs(e).max()) for e in eig)
        wrong |= min(e.min() for e in eig) < -1e-9 * scale or max(e.min() for e in eig) <= 0
        if expected is not None:
            mass, moving = expected
            wrong |= abs(arm.total_mass - mass) > 1e-9 * max(1.0, abs(mass))
            wrong |= arm.nv != moving
        if wrong:
            out["outcome"] = "wrong"
    except Hang:
        out["outcome"] = "hang"
    except pinarm.PinarmError as err:
        out["outcome"] = "refused"
        out["long_message"] = len(str(err)) > 2000
    except BaseException as err:
        out["outcome"] = "raw"
        out["error"] = f"{type(err).__name__}: {str(err)[:200]}"
    finally:
        signal.alarm(0)
    out["seconds"] = time.process_time() - start
    out["wall"] = time.perf_counter() - wall
    out["rss"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print("RESULT " + json.dumps([path, out]), flush=True)
"""


def mutate(text: str, rng: np.random.Generator) -> str:
    """One to three random mutations of a URDF's text."""
    for _ in range(int(rng.integers(1, 4))):
        text = _mutate_once(text, rng)
    return text


def _mutate_once(text: str, rng: np.random.Generator) -> str:
    kind = int(rng.integers(9))
    n = len(text)
    lines = text.splitlines()
    i, j = (int(x) for x in rng.integers(max(len(lines), 1), size=2))
    if kind == 0:
        return text[: int(rng.integers(n))]
    if kind == 1:
        k = int(rng.integers(n))
        return text[:k] + text[k + int(rng.integers(1, 200)) :]
    if kind == 2 and lines:
        lines[i], lines[j] = lines[j], lines[i]
        return "\n".join(lines)
    if kind == 3 and lines:
        lines.insert(i, lines[j])
        return "\n".join(lines)
    if kind == 4:
        numbers = list(NUMBER.finditer(text))
        if numbers:
            m = numbers[int(rng.integers(len(numbers)))]
            return text[: m.start()] + str(rng.choice(WEIRD)) + text[m.end() :]
    if kind == 5:
        names = NAME.findall(text)
        if names:
            old, new = (str(x) for x in rng.choice(names, size=2))
            if rng.random() < 0.3:
                new = str(rng.choice(["universe", "root_joint", "x" * 300, "a&quot;b", " "]))
            return text.replace(f'"{old}"', f'"{new}"', int(rng.integers(1, 3)))
    if kind == 6:  # a deep chain of fixed links hung from some link
        names = re.findall(r'<link name="([^"]+)"', text)
        if names:
            return _with_chain(text, str(rng.choice(names)), int(rng.choice([10, 900, 1200, 5000])))
    if kind == 7:  # many moving joints
        names = re.findall(r'<link name="([^"]+)"', text)
        if names:
            return _with_chain(text, str(rng.choice(names)), int(rng.choice([50, 120])), "revolute")
    return text.replace("</robot>", lines[i] + "\n</robot>") if lines else text


def _with_chain(text: str, parent: str, count: int, kind: str = "fixed") -> str:
    inertial = (
        '<inertial><mass value="0.01"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" '
        'izz="1e-5"/></inertial>'
    )
    limit = '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
    parts, prev = [], parent
    for k in range(count):
        parts.append(f'<link name="fz{k}">{inertial}</link>')
        parts.append(
            f'<joint name="fzj{k}" type="{kind}"><parent link="{prev}"/><child link="fz{k}"/>'
            f'<origin xyz="0.01 0 0"/>{limit if kind != "fixed" else ""}</joint>'
        )
        prev = f"fz{k}"
    return text.replace("</robot>", "\n".join(parts) + "\n</robot>")


def seeds() -> list[tuple[Path, str]]:
    """The URDFs mutated: the paper's arm and example-robot-data's robots that load."""
    import pinarm
    from pinarm.arm.robots import registry_path

    out = [(pinarm.arm.default_urdf(), pinarm.arm.default_urdf().read_text())]
    for name in ("ur5", "panda", "z1"):
        try:
            path, _ = registry_path(name)
            out.append((path, path.read_text()))
        except Exception:
            pass
    return out


def _limit() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def run_batch(paths: list[str]) -> dict[str, dict[str, object]]:
    """Load every path in children; a child that dies marks its current case a crash (or a
    hang when killed by the timeout) and the rest continue in a new child."""
    results: dict[str, dict[str, object]] = {}
    todo = list(paths)
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    while todo:
        try:
            run = subprocess.run(
                [sys.executable, "-c", CHILD],
                input=json.dumps([todo, CASE_TIMEOUT]),
                capture_output=True, text=True, preexec_fn=_limit, env=env, check=False,
                timeout=CASE_TIMEOUT * len(todo) + 60,
            )  # fmt: skip
            stdout, status = run.stdout, run.returncode
        except subprocess.TimeoutExpired as err:
            stdout = err.stdout.decode() if isinstance(err.stdout, bytes) else (err.stdout or "")
            status = None
        current = None
        for line in stdout.splitlines():
            if line.startswith("START "):
                current = line[6:]
            elif line.startswith("RESULT "):
                path, out = json.loads(line[7:])
                results[path] = out
        todo = [p for p in todo if p not in results]
        if todo:
            dead = current if current in todo else todo[0]
            kind = "hang" if status is None else "crash"
            results[dead] = {"outcome": kind, "seconds": 0.0, "rss": 0, "status": status}
            todo.remove(dead)
    return results


def campaign(n_cases: int, seed: int) -> int:
    rng = np.random.default_rng(seed)
    sources = seeds()
    counts = dict.fromkeys(("loaded", "refused", "crash", "hang", "raw", "wrong"), 0)
    worst_time, worst_wall, worst_rss, long_messages = 0.0, 0.0, 0, 0
    examples: dict[str, str] = {}
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        paths = []
        for k in range(n_cases):
            source, text = sources[int(rng.integers(len(sources)))]
            target = Path(tmp) / f"{k}_{source.stem}.urdf"  # package:// meshes still resolve
            target.write_text(mutate(text, rng), encoding="utf-8")
            paths.append(str(target))
        for b in range(0, len(paths), BATCH):
            for path, out in run_batch(paths[b : b + BATCH]).items():
                outcome = str(out["outcome"])
                counts[outcome] += 1
                if outcome in ("crash", "hang", "raw", "wrong") and outcome not in examples:
                    kept = Path(tempfile.gettempdir()) / f"pinarm_fuzz_{outcome}_{Path(path).name}"
                    kept.write_bytes(Path(path).read_bytes())
                    examples[outcome] = f"{kept}: {out.get('error', '')}"
                if outcome in ("loaded", "refused"):
                    worst_time = max(worst_time, float(out["seconds"]))  # type: ignore[arg-type]
                    worst_wall = max(worst_wall, float(out["wall"]))  # type: ignore[arg-type]
                worst_rss = max(worst_rss, int(out["rss"]))  # type: ignore[call-overload]
                long_messages += bool(out.get("long_message"))
    print(
        f"cases={n_cases} loaded={counts['loaded']} refused={counts['refused']} "
        f"crashes={counts['crash']} hangs={counts['hang']} raw_exceptions={counts['raw']} "
        f"silent_wrong_loads={counts['wrong']} messages_over_2000_chars={long_messages} "
        f"worst_load_cpu_s={worst_time:.3f} worst_load_wall_s={worst_wall:.3f} peak_child_rss_MiB={worst_rss / 2**20:.0f} "
        f"wall_s={time.perf_counter() - start:.0f}"
    )
    for outcome, example in examples.items():
        print(f"first {outcome}: {example}")
    return 1 if any(counts[k] for k in ("crash", "hang", "raw", "wrong")) else 0


def data_memory() -> None:
    """Print the memory of Pinocchio's Data by nv (one child per size)."""
    code = (
        "import sys, psutil, pinocchio as pin\n"
        f"sys.path.insert(0, {str(Path(__file__).parent)!r})\nfrom fuzz_urdf import _with_chain\n"
        "n = int(sys.argv[1])\n"
        "xml = _with_chain('<robot name=\"c\"><link name=\"b\"/></robot>', 'b', n, 'revolute')\n"
        "m = pin.buildModelFromXML(xml); p = psutil.Process(); r0 = p.memory_info().rss\n"
        "d = m.createData(); print(n, (p.memory_info().rss - r0) / 2**20)\n"
    )
    for nv in (25, 50, 100, 150, 200):
        run = subprocess.run(
            [sys.executable, "-c", code, str(nv)], capture_output=True, text=True, check=False
        )
        print(f"nv={nv}: Data takes {float(run.stdout.split()[1]):.1f} MiB")


if __name__ == "__main__":
    if "--data-memory" in sys.argv:
        data_memory()
        sys.exit(0)
    args = [a for a in sys.argv[1:] if not a.startswith("-")]
    sys.exit(campaign(int(args[0]) if args else 2000, int(args[1]) if len(args) > 1 else 0))
