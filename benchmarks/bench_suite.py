"""Wall time of the whole test suite from a cold numba cache (as CI meets it on a fresh clone),
for this checkout and for a baseline revision, taken in turns in one process.

Each run gets a fresh NUMBA_CACHE_DIR; the baseline is `git archive REV` in a temporary folder,
imported through PYTHONPATH. Prints each run, the medians and their ratio.

    python benchmarks/bench_suite.py --base 637d58a [--repeat 1]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _export(rev: str, into: Path) -> Path:
    archive = subprocess.run(["git", "archive", rev], cwd=ROOT, capture_output=True, check=True)
    tar = into / "base.tar"
    tar.write_bytes(archive.stdout)
    with tarfile.open(tar) as t:
        t.extractall(into / "base", filter="data")
    return into / "base"


def _suite(tree: Path, scratch: Path) -> tuple[float, str]:
    """One cold run of ``python -m pytest`` in ``tree``: (wall seconds, its last line)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=tempfile.mkdtemp(dir=scratch))
    env["PYTHONPATH"] = str(tree)
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "no:cacheprovider"],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
    )
    wall = time.perf_counter() - start
    summary = [line for line in done.stdout.splitlines() if " passed" in line or " failed" in line]
    return wall, (summary[-1] if summary else done.stdout.splitlines()[-1]).strip("= ")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--base", required=True, help="the baseline revision")
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp)
        base = _export(args.base, scratch)
        times: dict[str, list[float]] = {"base": [], "this": []}
        for _ in range(args.repeat):
            for name, tree in (("base", base), ("this", ROOT)):
                wall, summary = _suite(tree, scratch)
                times[name].append(wall)
                print(f"{name:5s} {wall:7.1f} s  {summary}", flush=True)
    b, t = statistics.median(times["base"]), statistics.median(times["this"])
    print(f"median: base {b:.1f} s, this checkout {t:.1f} s, ratio {t / b:.2f}")


if __name__ == "__main__":
    main()
