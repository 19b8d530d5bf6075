#!/usr/bin/env python3
"""The executed instruction mix per item of every batch kernel and the resampler, counted by
callgrind at avx2+fma: where each kernel's instructions go beyond the arithmetic that its
compute floor counts (docs/performance.md, "Counted: the instruction mix").

    python3 bench/mix.py --write   # docs/performance/mix.json (then bench/peers.py --render)
    python3 bench/mix.py --check   # exit 1 if a count moved more than 10% from mix.json

The runs are `bench/icount.py`'s (`s2l2 bench --count`, one callgrind dump per run, the
per-item count as the difference of two sizes), with `--dump-instr=yes`: each executed
instruction's count, joined with `objdump -d` of the same binary, is put in one class by
its mnemonic and operands:

  arith    vector and scalar floating-point add, sub, mul, FMA, div, sqrt (what
           `Batch::compute_floor` counts, as instructions; a vector one does 4 or 8 items)
  shuffle  permutes, shuffles, unpacks, inserts and extracts between registers, blends
  logic    and/or/xor/andn, compares, min/max, sign and mask moves
  convert  conversions and roundings
  int      vector integer arithmetic and shifts
  load     moves from memory and broadcasts from memory (other instructions with a memory
           source operand count once here too)
  store    moves and extracts to memory
  move     register-to-register moves and xor-zeroing (most are done at rename)
  scalar   everything else: general-purpose integer, address arithmetic, branches, calls

The floating-point pipes run arith, shuffle, logic, convert and int alike, so `pipe / arith`
is a lower bound on a kernel's time over a compute floor that keeps every pipe busy with
arithmetic; `load` and `store` issue on ports of their own. valgrind does not run AVX-512,
so the counts are of the avx2+fma clones.
"""

import argparse
import json
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import icount  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "performance" / "mix.json"
LEVEL = "avx2+fma"
CLASSES = ("arith", "shuffle", "logic", "convert", "int", "load", "store", "move", "scalar")
PIPE = ("arith", "shuffle", "logic", "convert", "int")
LIMIT = 1.10

FP = r"(ps|pd|ss|sd)"
ARITH = re.compile(rf"^v?(add|sub|mul|div|sqrt|rcp|rsqrt)(sub)?{FP}$|^vf(n?m(add|sub)|maddsub|msubadd)\d+{FP}$")
SHUFFLE = re.compile(
    r"^v?(perm|shuf|unpck|insert|extract|broadcast|blend|movlh|movhl|movddup|movshdup|movsldup"
    r"|pshuf|punpck|palignr|pblend|pbroadcast|pinsr|pextr|pack|expand|compress|valign)"
)
LOGIC = re.compile(rf"^v?(and|andn|or|xor)(ps|pd)$|^vp(and|andn|or|xor|test)[dq]?$|^v?cmp\w*{FP}$"
                   rf"|^vpcmp|^v?(min|max){FP}$|^v?movmsk|^vpmovmsk|^v?test|^vmaskmov|^vpmaskmov|^v?ucomis|^v?comis")
CONVERT = re.compile(r"^v?cvt|^v?round")
INT = re.compile(r"^vp(add|sub|mul|sll|srl|sra|min|max|abs|sign|madd|avg)")
MOVE = re.compile(r"^v?mov")


def classify(mnemonic: str, operands: str) -> list:
    """The classes of one instruction (a memory source adds `load`)."""
    mem = "[" in operands
    first_mem = "[" in operands.split(",")[0]
    if mnemonic.startswith("prefetch"):
        return ["load"]
    regs = [r.strip() for r in operands.split(",")]
    if re.match(r"^v?p?xor", mnemonic) and not mem and len(set(regs)) == 1:
        return ["move"]  # the zeroing idiom, done at rename
    if mnemonic.startswith(("nop", "lea")):
        return ["scalar"]
    if MOVE.match(mnemonic) and not SHUFFLE.match(mnemonic) and not LOGIC.match(mnemonic):
        return ["store"] if first_mem else ["load"] if mem else ["move"]
    if re.match(r"^v?p?broadcast", mnemonic) and mem:
        return ["load"]
    if mem and first_mem and (SHUFFLE.match(mnemonic) or LOGIC.match(mnemonic)):
        return ["store"]
    for name, pattern in (("arith", ARITH), ("shuffle", SHUFFLE), ("logic", LOGIC), ("convert", CONVERT),
                          ("int", INT)):
        if pattern.match(mnemonic):
            return [name, "load"] if mem else [name]
    return ["scalar", "load"] if mem and not mnemonic.startswith(("j", "call", "ret")) else ["scalar"]


def disassembly(binary: str) -> dict:
    """{address: (mnemonic, operands)} of the binary's text, from objdump (Intel syntax)."""
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-M", "intel", binary],
                         capture_output=True, text=True, check=True).stdout
    table = {}
    for line in out.splitlines():
        m = re.match(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if m:
            mnemonic = m.group(2)
            operands = m.group(3).split("#")[0].split("<")[0].strip()
            if mnemonic in ("rep", "lock", "bnd", "notrack", "data16") and operands:
                mnemonic, _, operands = operands.partition(" ")
            table[int(m.group(1), 16)] = (mnemonic, operands)
    return table


def symbol(binary: str, name: str) -> int:
    """The address of the function whose demangled name contains `name`."""
    out = subprocess.run(["nm", "-C", binary], capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        parts = line.split(maxsplit=2)
        if len(parts) == 3 and parts[1] in "tT" and name in parts[2]:
            return int(parts[0], 16)
    sys.exit(f"mix: no symbol {name} in {binary}")


def instructions(path: Path) -> tuple:
    """({address: executed count} of one callgrind dump with --dump-instr=yes
    --dump-line=no (self costs; a call's inclusive line skipped), the lowest address
    counted in icount_run)."""
    costs, addr, skip, fn, entry = {}, 0, False, "", None
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        if not line or line[0].isalpha() or line[0] == "#":
            if line.startswith("fn="):
                fn = line[3:]
            skip = line.startswith("calls=")
            continue
        parts = line.split()
        a = parts[0]
        if a == "*":
            pass
        elif a[0] in "+-":
            addr += int(a)
        else:
            addr = int(a, 16)
        if skip:
            skip = False
            continue
        if len(parts) > 1:
            costs[addr] = costs.get(addr, 0) + int(parts[1])
            if "icount_run" in fn:
                entry = addr if entry is None else min(entry, addr)
    return costs, entry


def mixes(binary: str) -> dict:
    """{label: {"instructions": executed instructions per item, class: per item}} at LEVEL
    (an instruction with a memory source counts in its class and in `load`)."""
    code = disassembly(binary)
    runs = icount.dumps(binary, LEVEL, ["--dump-instr=yes", "--dump-line=no"], instructions)
    entries = {e for by_n in runs.values() for (_, e) in by_n.values() if e is not None}
    if len(entries) != 1:
        sys.exit(f"mix: icount_run's entry is not one address: {sorted(entries)}")
    bias = entries.pop() - symbol(binary, "bench::count::icount_run")
    result = {}
    for label, by_n in runs.items():
        per_class = {}
        for n, (costs, _) in by_n.items():
            totals = dict.fromkeys(("instructions", *CLASSES), 0)
            for addr, count in costs.items():
                ins = code.get(addr - bias)
                totals["instructions"] += count
                for c in classify(*ins) if ins else ["scalar"]:
                    totals[c] += count
            per_class[n] = totals
        (n1, a), (n2, b) = sorted(per_class.items())
        result[label] = {c: round((b[c] - a[c]) / (n2 - n1), 2) for c in a}
    return result


def pipe_ratio(m: dict) -> float:
    """Floating-point-pipe instructions over arithmetic ones (inf without arithmetic)."""
    arith = m["arith"]
    return sum(m[c] for c in PIPE) / arith if arith > 0 else float("inf")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="compare with docs/performance/mix.json")
    mode.add_argument("--write", action="store_true", help="rewrite docs/performance/mix.json")
    ap.add_argument("--binary", default=str(ROOT / "target" / "release" / "s2l2"))
    args = ap.parse_args()
    if "avx2+fma" not in icount.levels(args.binary):
        print("mix: this CPU (as valgrind shows it) has no avx2+fma; nothing to count")
        return
    now = mixes(args.binary)
    if args.write:
        OUT.write_text(json.dumps({"level": LEVEL, "sizes": icount.SIZES, "per_item": now},
                                  indent=1, sort_keys=True) + "\n", encoding="utf-8")
        print(f"mix: wrote {len(now)} instruction mixes to {OUT.relative_to(ROOT)}")
        return
    base = json.loads(OUT.read_text(encoding="utf-8"))["per_item"]
    bad = []
    for label in sorted(set(base) | set(now)):
        b, c = base.get(label), now.get(label)
        if b is None or c is None:
            bad.append(f"{label}: {'not in mix.json' if b is None else 'not counted'}")
            continue
        for k in ("instructions", "pipe / arith"):
            x = b[k] if k == "instructions" else pipe_ratio(b)
            y = c[k] if k == "instructions" else pipe_ratio(c)
            if x != y and not (x > 0 and 1 / LIMIT <= y / x <= LIMIT):
                bad.append(f"{label}: {k} {y:.2f}, mix.json {x:.2f}")
    if bad:
        icount.fail("mix: docs/performance/mix.json is stale (a count moved more than 10%):", bad,
                    "Regenerate: python3 bench/mix.py --write && python3 bench/peers.py --render")
    print(f"mix: {len(now)} instruction mixes within 10% of docs/performance/mix.json")


if __name__ == "__main__":
    main()
