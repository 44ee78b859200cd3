"""Does pinarm load the real URDF files Pinocchio loads, and with the same dynamics?

Walks every ``.urdf`` shipped by the installed ``pybullet_data`` and example-robot-data packages
(nothing of theirs is copied into the repository). For each file, raw Pinocchio
(``buildModelFromUrdf``, fixed base, ``mimic=True`` for a file with mimic joints) decides what pinarm should do: a file should load when
Pinocchio loads it, it has a moving joint and no floating or planar joint, and its mass matrix is
regular (some mass moves with every joint, not only point masses on the axes), and it stays
within pinarm's stated size limits (``pinarm.arm.limits``). pinarm then loads
it with ``strict=False``; where both load, M, g and τ = RNEA(q, v, a) are compared with raw
Pinocchio's at random states (seed 0).

Prints the table: files, what Pinocchio loads, what pinarm loads, false refusals, false
acceptances, the correct refusals by reason, the warnings pinarm gave and the largest difference.

Run: ``.venv/bin/python benchmarks/urdf_corpus.py [-v]`` (``-v`` lists every refusal).
"""

from __future__ import annotations

import collections
import sys
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

import pinarm
from pinarm.arm.guard import limits
from pinarm.arm.native import captured_stderr
from pinarm.arm.robots import example_robot_data_share

N_STATES = 3


def corpus_roots() -> dict[str, Path]:
    """The installed packages' folders to walk, by package name (absent packages left out)."""
    roots: dict[str, Path] = {}
    try:
        import pybullet_data

        roots["pybullet_data"] = Path(pybullet_data.getDataPath())
    except ImportError:
        pass
    share = example_robot_data_share()
    if share is not None:
        roots["example-robot-data"] = share / "example-robot-data" / "robots"
    return roots


def corpus_files() -> list[Path]:
    """Every ``.urdf`` file under :func:`corpus_roots`, sorted."""
    return sorted(p for root in corpus_roots().values() for p in root.rglob("*.urdf"))


@dataclass
class Row:
    """What happened to one file.

    Attributes:
        path: the file.
        pinocchio: raw Pinocchio built a model.
        kind: why pinarm should refuse it (``""`` when it should load).
        pinarm: pinarm loaded it.
        reason: pinarm's error message without the file name, or ``""``.
        warnings: the categories of the warnings pinarm gave.
        error: the largest relative difference of M, g, τ from raw Pinocchio's (0 if not compared).
    """

    path: Path
    pinocchio: bool
    kind: str
    pinarm: bool = False
    reason: str = ""
    warnings: list[str] = field(default_factory=list)
    error: float = 0.0

    @property
    def expected(self) -> bool:
        """pinarm should load the file."""
        return self.kind == ""


def _raw_model(path: Path) -> pin.Model | None:
    """Pinocchio's model of the file: with its mimic joints honoured (``mimic=True``) where it
    has some and Pinocchio can build them, as pinarm does."""
    with captured_stderr():
        for mimic in (b"<mimic" in path.read_bytes(), False):
            try:
                return pin.buildModelFromUrdf(str(path), mimic=mimic)
            except (RuntimeError, ValueError):
                continue
    return None


def _states(model: pin.Model, rng: np.random.Generator) -> list[tuple[np.ndarray, ...]]:
    return [
        (
            pin.integrate(model, pin.neutral(model), rng.uniform(-1.0, 1.0, model.nv)),
            rng.uniform(-1.0, 1.0, model.nv),
            rng.uniform(-1.0, 1.0, model.nv),
        )
        for _ in range(N_STATES)
    ]


def _mass_matrix(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    M = pin.crba(model, data, q)
    return np.triu(M) + np.triu(M, 1).T


def _kind(model: pin.Model | None) -> str:
    """Why pinarm should refuse the raw model, or ``""``."""
    if model is None:
        return "Pinocchio refuses it"
    if any(j.shortname() in ("JointModelFreeFlyer", "JointModelPlanar") for j in model.joints):
        return "floating or planar joint"
    if model.nv == 0:
        return "no moving joint"
    if model.njoints - 1 > limits.max_nv:  # a stated limit (pinarm.arm.limits), not a defect
        return f"more than pinarm.arm.limits.max_nv = {limits.max_nv} moving joints"
    subtree = np.array([inertia.mass for inertia in model.inertias])
    for i in range(model.njoints - 1, 0, -1):
        subtree[model.parents[i]] += subtree[i]
    if (subtree[1:] <= 0).any():
        return "a joint moves no mass"
    data = model.createData()
    for q, _, _ in _states(model, np.random.default_rng(0)):
        eig = np.linalg.eigvalsh(_mass_matrix(model, data, q))
        if np.isfinite(eig).all() and eig.min() > 1e-12 * max(eig.max(), 1e-300):
            return ""
    return "singular mass matrix"


def _difference(arm: pinarm.Arm, raw: pin.Model) -> float:
    """The largest relative difference of M, g and τ between pinarm's model and ``raw``."""
    mine, theirs = arm.model.createData(), raw.createData()
    worst = 0.0
    for q, v, a in _states(raw, np.random.default_rng(0)):
        pairs = [
            (_mass_matrix(arm.model, mine, q), _mass_matrix(raw, theirs, q)),
            (
                pin.computeGeneralizedGravity(arm.model, mine, q),
                pin.computeGeneralizedGravity(raw, theirs, q),
            ),
            (pin.rnea(arm.model, mine, q, v, a), pin.rnea(raw, theirs, q, v, a)),
        ]
        for x, y in pairs:
            scale = max(float(np.abs(y).max(initial=0.0)), 1.0)
            worst = max(worst, float(np.abs(x - y).max(initial=0.0)) / scale)
    return worst


def check_file(path: Path) -> Row:
    """Load ``path`` with raw Pinocchio and with pinarm (``strict=False``) and compare."""
    raw = _raw_model(path)
    row = Row(path, raw is not None, _kind(raw))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            arm = pinarm.load_arm(path, strict=False)
        except pinarm.PinarmError as err:
            row.reason = getattr(err, "problem", str(err))
        else:
            row.pinarm = True
            if raw is not None and row.expected:
                row.error = _difference(arm, raw)
    row.warnings = [w.category.__name__ for w in caught]
    return row


def _gist(reason: str) -> str:
    """The first clause of a refusal, without the names of links and joints."""
    return reason.split(";")[0].split(" (")[0][:70]


def table(rows: list[Row], roots: dict[str, Path]) -> str:
    """The corpus table as text."""
    should = [r for r in rows if r.expected]
    false_refusals = [r for r in should if not r.pinarm]
    false_accepts = [r for r in rows if r.pinarm and not r.expected]
    refused = [r for r in rows if not r.expected and not r.pinarm]
    lines = [
        f"corpus: {', '.join(roots)} ({len(rows)} .urdf files)",
        f"  Pinocchio loads                          {sum(r.pinocchio for r in rows):5d}",
        f"  ... fixed base, a moving joint, M regular {len(should):5d}   (pinarm should load; within pinarm.arm.limits)",
        f"  pinarm loads (strict=False)              {sum(r.pinarm for r in rows):5d}",
        f"  false refusals                           {len(false_refusals):5d}",
        f"  false acceptances                        {len(false_accepts):5d}",
        f"  correct refusals                         {len(refused):5d}",
    ]
    for kind, n in collections.Counter(r.kind for r in refused).most_common():
        lines.append(f"    {kind:<39}{n:5d}")
        said = collections.Counter(_gist(r.reason) for r in refused if r.kind == kind)
        lines.extend(f"      pinarm: {gist} ({m})" for gist, m in said.most_common(3))
    counts = collections.Counter(w for r in rows if r.pinarm for w in set(r.warnings))
    loaded_with = ", ".join(f"{n} with a {w}" for w, n in counts.most_common()) or "none"
    lines.append(f"  loaded files that warned: {loaded_with}")
    compared = [r.error for r in should if r.pinarm]
    lines.append(
        f"  largest relative difference of M, g, tau from raw Pinocchio over {len(compared)} "
        f"files x {N_STATES} states: {max(compared, default=0.0):.2g}"
    )
    for r in false_refusals + false_accepts:
        lines.append(f"  MISMATCH {r.path}: {r.reason or 'loaded'} (expected: {r.kind or 'load'})")
    return "\n".join(lines)


def main(argv: list[str]) -> None:
    roots = corpus_roots()
    rows = [check_file(p) for p in corpus_files()]
    print(table(rows, roots))
    if "-v" in argv:
        for r in rows:
            if not r.pinarm and r.pinocchio:
                print(f"{r.path}: {r.kind or 'SHOULD LOAD'}: {r.reason}")


if __name__ == "__main__":
    main(sys.argv[1:])
