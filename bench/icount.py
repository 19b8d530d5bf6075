#!/usr/bin/env python3
"""Instructions per item of every batch kernel, the resampler and `s2l2 eval`, counted by
callgrind: the deterministic speed regression guard of `.ci/run` (no timing).

    python3 bench/icount.py --check   # compare with bench/icount.json; exit 1 if any > +10%
    python3 bench/icount.py --write   # rewrite bench/icount.json (after a deliberate change)

It runs `s2l2 bench --count --sizes N1,N2 --level L` under `valgrind --tool=callgrind`
with a dump after `s2l2_cli::bench::count::icount_start` and after `icount_run`, so that
each run of a case (announced on stdout as `LABEL<TAB>N`, in order) has a dump of its own,
and reports (I(N2) − I(N1)) / (N2 − N1): the instructions per item (per texel, per row)
with the per-call constant removed. Levels: portable, and avx2+fma where the CPU has it
(valgrind does not run AVX-512, so that level is never counted). The counts are exact
for a given binary; another compiler version may move them, which `--write` records.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "bench" / "icount.json"
SIZES = (1024, 3072)
LIMIT = 1.10


def counts(binary: str, level: str) -> dict:
    """{label: instructions per item} at one dispatch level."""
    return per_item(dumps(binary, level, [], total))


def dumps(binary: str, level: str, extra: list, read) -> dict:
    """{label: {N: read(dump)}}: each run of `s2l2 bench --count --sizes SIZES --level
    level` under callgrind (with the `extra` options), one dump per run."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "cg.out"
        start, work = "*bench::count::icount_start*", "*bench::count::icount_run*"
        run = subprocess.run(
            [
                "valgrind",
                "--tool=callgrind",
                f"--callgrind-out-file={out}",
                f"--dump-after={start}",
                f"--dump-after={work}",
                "--compress-strings=no",
                *extra,
                binary,
                "bench",
                "--count",
                "--sizes",
                ",".join(map(str, SIZES)),
                "--level",
                level,
            ],
            capture_output=True,
            text=True,
        )
        if run.returncode != 0:
            sys.exit(f"icount: s2l2 bench --count failed ({run.returncode}):\n{run.stderr[-2000:]}")
        runs = [line.split("\t") for line in run.stdout.splitlines()]
        # Dumps 1, 2, …: up to the first run's start, the first run, up to the second's, …
        files = {}
        for f in Path(tmp).iterdir():
            part = f.name.rsplit(".", 1)[-1]
            if f.name.startswith("cg.out.") and part.isdigit():
                files[int(part)] = f
        if sorted(files) != list(range(1, 2 * len(runs) + 1)):
            sys.exit(f"icount: {len(runs)} runs but callgrind dumps {sorted(files)}")
        per = {}
        for k, (label, n) in enumerate(runs):
            per.setdefault(label, {})[int(n)] = read(files[2 * k + 2])
    return per


def per_item(per: dict) -> dict:
    """{label: (x(N2) − x(N1)) / (N2 − N1)} of {label: {N: x}} (x a number)."""
    result = {}
    for label, by_n in per.items():
        (n1, i1), (n2, i2) = sorted(by_n.items())
        result[label] = round((i2 - i1) / (n2 - n1), 2)
    return result


def total(path: Path) -> int:
    """The instruction total of one callgrind dump (its `totals:` or `summary:` line)."""
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        if line.startswith(("totals:", "summary:")):
            return int(line.split()[1])
    sys.exit(f"icount: no totals in {path}")


def fail(header: str, lines: list, fix: str) -> None:
    """Prints `header`, each of `lines` and `fix`, and exits 1."""
    print(header)
    for line in lines:
        print("  " + line)
    print(fix)
    sys.exit(1)


def levels(binary: str) -> list:
    """portable, and avx2+fma where this CPU (as valgrind shows it) has it."""
    found = ["portable"]
    probe = subprocess.run(
        [binary, "bench", "--count", "--sizes", "1", "--only", "sh2:quaternion", "--level", "avx2+fma"],
        capture_output=True,
    )
    if probe.returncode == 0:
        found.append("avx2+fma")
    return found


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="compare with bench/icount.json")
    mode.add_argument("--write", action="store_true", help="rewrite bench/icount.json")
    ap.add_argument("--binary", default=os.environ.get("S2L2_BIN", str(ROOT / "target" / "release" / "s2l2")))
    args = ap.parse_args()
    now = {}
    for level in levels(args.binary):
        now.update(counts(args.binary, level))
    if args.write:
        BASELINE.write_text(
            json.dumps({"sizes": SIZES, "limit": LIMIT, "per_item": now}, indent=1, sort_keys=True) + "\n",
            encoding="utf-8",
        )
        print(f"icount: wrote {len(now)} counts to {BASELINE.relative_to(ROOT)}")
        return
    base = json.loads(BASELINE.read_text(encoding="utf-8"))["per_item"]
    failures = []
    # The baseline's AVX2 lines count only where the CPU has AVX2.
    wanted = {k for k in base if "avx2+fma" not in k or any("avx2+fma" in j for j in now)}
    for label in sorted(wanted | set(now)):
        b, c = base.get(label), now.get(label)
        if b is None or c is None:
            failures.append(f"{label}: {'not in the baseline' if b is None else 'not counted'}")
            continue
        ratio = c / b if b else float("inf") if c else 1.0
        flag = "  <-- over" if ratio > LIMIT else ""
        print(f"{label:55s} {b:10.1f} {c:10.1f} {ratio:6.3f}{flag}")
        if ratio > LIMIT:
            failures.append(f"{label}: {c:.1f} instructions per item, baseline {b:.1f} (x{ratio:.3f})")
    if failures:
        fail("icount: FAILED (more than +10% over bench/icount.json, or a changed set of cases):",
             failures, "After a deliberate change: python3 bench/icount.py --write")
    print(f"icount: {len(now)} counts within +{round((LIMIT - 1) * 100)}% of bench/icount.json")


if __name__ == "__main__":
    main()
