"""How many planted defects ``pinarm check`` flags, by kind, and what it finds on clean arms.

    PYTHONPATH=src python benchmarks/check_detection.py [--per-kind K] [--samples N] [--arms A,B]
    PYTHONPATH=src python benchmarks/check_detection.py --pybullet

For each arm of the corpus (``tests/check_defects.py``: the paper's arm, a primitive-geometry arm,
UR5 and Panda) every defect kind is planted on every eligible link or joint (or K of them); a
defect counts as found when a finding that is not ``pass`` names its element and is not in the
clean arm's report already (a link that warns as shipped must warn or fail anew). Then every arm pinarm
knows by name is checked as shipped, and its failures and warnings are listed.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
import warnings
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import check_defects as corpus
import pinarm
from pinarm.check import check_arm
from pinarm.errors import PinarmError


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-kind", type=int, default=None)
    parser.add_argument("--samples", type=int, default=4)
    parser.add_argument("--quiet", action="store_true", help="no per-defect misses")
    parser.add_argument(
        "--arms", default=",".join(corpus.ARMS), help="comma-separated arms (default the corpus's)"
    )
    parser.add_argument("--no-clean", action="store_true", help="skip the named arms as shipped")
    parser.add_argument(
        "--pybullet",
        action="store_true",
        help="instead: check every URDF of pybullet_data that loads, one line per file",
    )
    args = parser.parse_args()
    if args.pybullet:
        return pybullet_files()
    found: Counter[tuple[str, str]] = Counter()
    total: Counter[tuple[str, str]] = Counter()
    misses = []
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for arm in args.arms.split(","):
            clean = corpus.clean_report(arm, args.samples)
            for k, defect in enumerate(corpus.planted(arm, per_kind=args.per_kind)):
                path = Path(tmp) / f"{arm}_{k}.urdf"
                path.write_text(defect.urdf)
                total[arm, defect.kind] += 1
                try:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        report = check_arm(path, samples=args.samples)
                except PinarmError as err:
                    misses.append(f"{arm} {defect.kind} {defect.element}: refused: {err}")
                    continue
                if corpus.detected(report, defect, clean):
                    found[arm, defect.kind] += 1
                else:
                    flagged = [f"{c.check}@{c.element}" for c in report.flagged()][:4]
                    misses.append(f"{arm} {defect.kind} {defect.element}: flagged {flagged}")
    elapsed = time.perf_counter() - start
    arms = args.arms.split(",")
    print(f"{'defect':26}" + "".join(f"{a:>15}" for a in arms) + f"{'all':>12}")
    for kind in corpus.KINDS:
        cells = []
        for arm in arms:
            n = total[arm, kind]
            cells.append(f"{found[arm, kind]}/{n}" if n else "-")
        f, n = sum(found[a, kind] for a in arms), sum(total[a, kind] for a in arms)
        print(f"{kind:26}" + "".join(f"{c:>15}" for c in cells) + f"{f'{f}/{n}':>12}")
    f, n = sum(found.values()), sum(total.values())
    print(f"detected {f} of {n} planted defects ({100 * f / n:.1f} %) in {elapsed:.0f} s")
    print("('-': no element of that arm is eligible, e.g. no mesh on a primitive arm)")
    if not args.quiet:
        for line in misses:
            print("  missed:", line)
    if args.no_clean:
        return
    print()
    print("clean arms, as shipped (failures and warnings):")
    for name in pinarm.robot_names():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            report = check_arm(name)
        counts = Counter(c.status for c in report.checks)
        print(f"  {name}: {report.verdict} ({counts['fail']} fail, {counts['warn']} warn)")
        for c in report.flagged():
            print(f"    {c.status:4} {c.check:18} {c.element}: {c.message[:150]}")


def pybullet_files() -> None:
    """Every URDF of pybullet_data that loads: its verdict and the checks that failed."""
    from urdf_corpus import corpus_roots

    roots = [root for name, root in corpus_roots().items() if "pybullet" in name]
    paths = sorted(p for root in roots for p in root.rglob("*.urdf"))
    loaded = 0
    for path in paths:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                report = check_arm(path, samples=2)
        except PinarmError:
            continue
        loaded += 1
        failed = sorted({c.check for c in report.failures()})
        print(f"{str(path).split('pybullet_data/')[-1]:45} {report.verdict:5} {failed}")
    print(f"{loaded} of {len(paths)} files load; the others are refused with a named error")


if __name__ == "__main__":
    main()
