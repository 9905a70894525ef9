#!/usr/bin/env python3
"""Where each instruction of the AVX2 lanes runs on this core, measured, and a walk's pipe budget by those measurements.

A developer's tool (not run by `make test`, which runs its tests, test_probe_pipes.py;
it needs a C compiler, `cc`, and an x86-64 CPU with AVX2). LLVM's scheduling models say
where each instruction goes, and they can be wrong: llvm-mca's Zen 3 model puts
compares, max and min on the multiply pipes and holds one of them for a division's
whole time in the divider. This asks the core instead:

1. compiles and runs, pinned to one CPU, loops of independent instructions of each kind
   the lanes' AVX2 loop uses (eight a loop, one for a division or square root), alone,
   beside eight (twelve) independent multiplies, and beside as many adds, timed by the
   clock a chain of dependent integer adds measures;
2. from the three times gives each kind its cycles alone and the multiply-pipe and
   add-pipe cycles it takes from the multiplies and the adds, and sorts it into a class:
   the multiply pipes, the add pipes, one of each (a shuffle), any of the four, or a unit
   of its own (loads, stores, the divider); and, from chains of dependent instructions,
   the latencies a loop's chains are made of (an add, a multiply, a division, a square
   root, a logic instruction on either side, a crossing between the FP and the integer
   side, a spill and its reload), how many instructions a cycle the core issues, and
   how many its front end delivers from loops as long as the lanes' (`FRONT_END`), and
   how many FP instructions it holds while a chain's result is not ready (`WINDOW_CHAIN`);
3. with `--walk FILE` (the assembly `scripts/model-lanes.py --keep FILE` writes, the run's
   mix of instructions), adds up what the walk needs of each resource, a lower bound on
   its cycles that no schedule beats: the four FP pipes shared out as well as the classes
   allow, each unit of its own, and, with `--per-evaluation N` (model-lanes.py's
   instructions per evaluation), the same per evaluation.

Usage: scripts/probe-pipes.py [--walk FILE] [--per-evaluation 24.53] [--iterations 4000000]
"""

import argparse
import itertools
import os
import re
import shutil
import subprocess
import sys
import tempfile

# The kinds probed: (mnemonic, operand form) -> one instruction, AT&T syntax, writing
# %ymm{d} (or the store slot) from %ymm14, %ymm15 and the load slot, which nothing writes.
LOAD, STORE = "64(%1)", "192(%1)"
KINDS = {
    ("vmulps", "reg"): "vmulps %ymm15, %ymm14, %ymm{d}",
    ("vmulps", "mem"): f"vmulps {LOAD}, %ymm14, %ymm{{d}}",
    ("vaddps", "reg"): "vaddps %ymm15, %ymm14, %ymm{d}",
    ("vaddps", "mem"): f"vaddps {LOAD}, %ymm14, %ymm{{d}}",
    ("vsubps", "reg"): "vsubps %ymm15, %ymm14, %ymm{d}",
    ("vsubps", "mem"): f"vsubps {LOAD}, %ymm14, %ymm{{d}}",
    ("vmaxps", "reg"): "vmaxps %ymm15, %ymm14, %ymm{d}",
    ("vminps", "reg"): "vminps %ymm15, %ymm14, %ymm{d}",
    ("vcmpps", "reg"): "vcmpltps %ymm15, %ymm14, %ymm{d}",
    ("vroundps", "reg"): "vroundps $8, %ymm14, %ymm{d}",
    ("vcvtdq2ps", "reg"): "vcvtdq2ps %ymm14, %ymm{d}",
    ("vcvttps2dq", "reg"): "vcvttps2dq %ymm14, %ymm{d}",
    ("vcvttps2dq", "mem"): f"vcvttps2dq {LOAD}, %ymm{{d}}",
    ("vandps", "reg"): "vandps %ymm15, %ymm14, %ymm{d}",
    ("vandps", "mem"): f"vandps {LOAD}, %ymm14, %ymm{{d}}",
    ("vandnps", "reg"): "vandnps %ymm15, %ymm14, %ymm{d}",
    ("vandnps", "mem"): f"vandnps {LOAD}, %ymm14, %ymm{{d}}",
    ("vorps", "reg"): "vorps %ymm15, %ymm14, %ymm{d}",
    ("vxorps", "reg"): "vxorps %ymm15, %ymm14, %ymm{d}",
    ("vpand", "reg"): "vpand %ymm15, %ymm14, %ymm{d}",
    ("vpand", "mem"): f"vpand {LOAD}, %ymm14, %ymm{{d}}",
    ("vpandn", "reg"): "vpandn %ymm15, %ymm14, %ymm{d}",
    ("vpandn", "mem"): f"vpandn {LOAD}, %ymm14, %ymm{{d}}",
    ("vpxor", "reg"): "vpxor %ymm15, %ymm14, %ymm{d}",
    ("vpcmpgtd", "reg"): "vpcmpgtd %ymm15, %ymm14, %ymm{d}",
    ("vpaddd", "reg"): "vpaddd %ymm15, %ymm14, %ymm{d}",
    ("vpsubd", "reg"): "vpsubd %ymm15, %ymm14, %ymm{d}",
    ("vpslld", "reg"): "vpslld $23, %ymm14, %ymm{d}",
    ("vpsrad", "reg"): "vpsrad $23, %ymm14, %ymm{d}",
    ("vblendps", "reg"): "vblendps $85, %ymm15, %ymm14, %ymm{d}",
    ("vunpcklps", "reg"): "vunpcklps %ymm15, %ymm14, %ymm{d}",
    ("vunpckhps", "reg"): "vunpckhps %ymm15, %ymm14, %ymm{d}",
    ("vunpcklpd", "reg"): "vunpcklpd %ymm15, %ymm14, %ymm{d}",
    ("vunpckhpd", "reg"): "vunpckhpd %ymm15, %ymm14, %ymm{d}",
    ("vshufps", "reg"): "vshufps $68, %ymm15, %ymm14, %ymm{d}",
    ("vshufpd", "reg"): "vshufpd $5, %ymm15, %ymm14, %ymm{d}",
    ("vpermpd", "reg"): "vpermpd $68, %ymm14, %ymm{d}",
    ("vbroadcastsd", "reg"): "vbroadcastsd %xmm14, %ymm{d}",
    ("vtestps", "reg"): "vtestps %ymm15, %ymm14",
    ("vbroadcastss", "mem"): f"vbroadcastss {LOAD}, %ymm{{d}}",
    ("vpbroadcastd", "mem"): f"vpbroadcastd {LOAD}, %ymm{{d}}",
    ("vinsertf128", "mem"): f"vinsertf128 $1, {LOAD}, %ymm14, %ymm{{d}}",
    ("vmovups", "mem"): f"vmovups {LOAD}, %ymm{{d}}",
    ("vmovups", "store"): f"vmovups %ymm{{d}}, {STORE}",
    ("vdivps", "reg"): "vdivps %ymm15, %ymm14, %ymm{d}",
    ("vsqrtps", "reg"): "vsqrtps %ymm14, %ymm{d}",
}
# What each kind is timed beside: multiplies, then adds.
BESIDE = (("vmulps", "reg"), ("vaddps", "reg"))
# Spellings of one probed kind.
ALIASES = {"vmovdqu": "vmovups", "vmovaps": "vmovups", "vmovdqa": "vmovups"}
# One a loop beside twelve multiplies or adds: their time alone is the unit's.
DIVIDER = {"vdivps", "vsqrtps"}
# How many instructions a cycle the core issues: sixteen FP logic instructions (4 pipes;
# 128-bit, one operation on any core) and eight integer adds (4 ALUs) a loop, with the
# loop's own decrement and branch (one macro-op): 25 a loop, 4 cycles' work for either
# side alone.
ISSUE = [f"vpand %xmm15, %xmm14, %xmm{i % 8}" for i in range(16)] + [f"add $1, %r{8 + i}" for i in range(8)]
ISSUE_OPS = 25
# Chains of dependent instructions on %ymm0 (%ymm1 is 1.0, as every register starts):
# name -> (the loop, the latencies it adds up, by name, besides its own, and how many of
# the thing measured it holds).
LATENCIES = {
    "vaddps": (["vaddps %ymm1, %ymm0, %ymm0"] * 4, [], 4),
    "vmulps": (["vmulps %ymm1, %ymm0, %ymm0"] * 4, [], 4),
    "vdivps": (["vdivps %ymm1, %ymm0, %ymm0"], [], 1),
    "vsqrtps": (["vsqrtps %ymm0, %ymm0"], [], 1),
    "vandps": (["vandps %ymm1, %ymm0, %ymm0"] * 4, [], 4),
    "vpand": (["vpand %ymm1, %ymm0, %ymm0"] * 4, [], 4),
    # Two adds and two integer ands alternating: what is left over their latencies is
    # four crossings between the FP and the integer side.
    "FP <-> integer crossing": (["vaddps %ymm1, %ymm0, %ymm0", "vpand %ymm1, %ymm0, %ymm0"] * 2,
                                ["vaddps", "vaddps", "vpand", "vpand"], 4),
    # A spill and its reload on the chain, and an add.
    "256-bit store, then load": ([f"vmovups %ymm0, {STORE}", f"vmovups {STORE}, %ymm0",
                                  "vaddps %ymm1, %ymm0, %ymm0"], ["vaddps"], 1),
}
# The front end: loops of independent instructions, in every six two FP ands with a
# memory operand, two FP ands of registers and two integer adds of an immediate (a mix the
# back end issues six a cycle, the dispatch width), as many as FRONT_END_SIZES says (the
# lanes' code that runs at 4 point lights is about 1,300 instructions). "short" has 8-bit
# displacements and immediates; "long" 32-bit ones, as the lanes' spills and constants
# have; "straddling" is "long" with every other load across two 64-byte lines.
FRONT_END_SIZES = (60, 600, 1320)
FRONT_END = ("short", "long", "straddling")
# The slots' size in bytes: the long loads reach 256 + 32 * 39 + 16 + 32.
SLOTS_BYTES = 2048


def front_end_loop(size, variant):
    """One front-end loop of `size` instructions (FRONT_END's `variant`)."""
    body, fp = [], 0
    for i in range(size):
        if i % 6 in (2, 5):
            body.append(f"add ${1 if variant == 'short' else 100000}, %r{8 + i % 4}")
            continue
        d, fp = fp % 14, fp + 1
        if i % 6 in (0, 3):
            offset = 32 * (i % 4) if variant == "short" else 256 + 32 * (i % 40) + (16 if variant == "straddling" else 0)
            body.append(f"vandps {offset}(%1), %ymm{d}, %ymm{d}")
        else:
            body.append(f"vandps %ymm15, %ymm{d}, %ymm{d}")
    return body


# The window: how many FP instructions the core holds while a chain's result is not
# ready ([`window_loop`]): two chains of eight dependent square roots (120 cycles on a
# Zen 3), the ands after each scanned from 0 to WINDOW_MOST.
WINDOW_CHAIN = 8
WINDOW_MOST = 320

# The FP pipes each class may use: two multiply pipes (0, 1), two add pipes (2, 3).
PIPES = {"multiply": (0, 1), "add": (2, 3), "shuffle": (1, 2), "any": (0, 1, 2, 3)}

HEADER = r"""
#include <stdio.h>
#include <time.h>
static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}
static float slots[SLOTS] __attribute__((aligned(64)));
#define CLOBBERS "memory", "cc", "r8", "r9", "r10", "r11", "r12", "r13", "r14", "r15", "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", \
    "xmm7", "xmm8", "xmm9", "xmm10", "xmm11", "xmm12", "xmm13", "xmm14", "xmm15"
"""


def fail(message):
    print(f"probe-pipes: {message}", file=sys.stderr)
    sys.exit(1)


def kind_of(op, operands):
    """The probed kind of one instruction of a walk, `None` where no pipe does its work
    (a zeroing idiom, a register move), or `(op, form)` not in KINDS."""
    operands = operands.split("#")[0].strip()
    op = ALIASES.get(op, op)
    if op.startswith("vcmp") and op.endswith("ps"):
        op = "vcmpps"
    regs = [r.strip() for r in operands.split(",")]
    if "(" not in operands:
        if op == "vmovups":
            return None  # a register move: renamed, no pipe
        if op in ("vxorps", "vpxor") and len(regs) == 3 and regs[0] == regs[1]:
            return None  # a zeroing idiom
        return (op, "reg")
    if op == "vmovups" and "(" in regs[-1]:
        return (op, "store")
    return (op, "mem")


def counts(kind):
    """How many of `kind` a probe loop holds, and how many of the kind it is timed beside:
    eight and eight, or for the divider one and twelve."""
    return (1, 12) if kind[0] in DIVIDER else (8, 8)


def beside(others, count):
    """`count` independent instructions of the kind `others` (one of BESIDE), into
    %ymm0-%ymm7."""
    return [KINDS[others].format(d=i % 8) for i in range(count)]


def loop_body(kind, others):
    """The instructions of one probe loop: the kind, into %ymm8-%ymm11, and `others` (one
    of BESIDE, or None), as many as [`counts`] says."""
    count, others_count = counts(kind)
    body = [KINDS[kind].format(d=8 + i % 4) for i in range(count)]
    if others:
        body += beside(others, others_count)
    return body


def iterations_of(body, iterations):
    """How many times a loop of `body` runs: `iterations`, or for a loop of more than 64
    instructions (the front end's, the window's) as many as 64-instruction loops would run
    in as many instructions, so that each loop takes about as long."""
    return iterations if len(body) <= 64 else max(1, iterations * 64 // len(body))


def c_source(loops, iterations, rounds=7):
    """A C program that prints each loop's best time over `rounds` rounds, in seconds, one
    a line, the clock's loop (eight dependent integer adds an iteration) first. Each round
    runs every loop once, so that a slow stretch of a shared host falls on all alike."""
    out = [f"#define SLOTS {SLOTS_BYTES // 4}", HEADER]
    clock = ["add %rbx, %rax"] * 8
    bodies = [clock, *loops]
    # Every register 1.0 (the slots' value), so that no lane is a zero, NaN or subnormal
    # the divider or a multiply might treat apart.
    ones = "".join(f'"vmovups {LOAD}, %%ymm{r}\\n"' for r in range(16))
    for index, body in enumerate(bodies):
        # Registers are %%name in extended asm; %0 and %1 are the operands.
        asm = "".join('"' + re.sub(r"%(?!\d)", "%%", line) + '\\n"' for line in body)
        out.append(f"static void loop{index}(long k) {{")
        out.append(f"    __asm__ volatile({ones} \"mov $1, %%rbx\\n\" \"xor %%eax, %%eax\\n\" \".p2align 6\\n1:\\n\" {asm} "
                   f"\"dec %0\\n\" \"jnz 1b\\n\" : \"+r\"(k) : \"r\"(slots) : CLOBBERS, \"rax\", \"rbx\");")
        out.append("}")
    out.append(f"static void (*const loops[])(long) = {{{', '.join(f'loop{i}' for i in range(len(bodies)))}}};")
    out.append("int main(void) {")
    out.append(f"    enum {{ LOOPS = {len(bodies)} }};")
    out.append("    double best[LOOPS];")
    out.append("    for (int i = 0; i < SLOTS; i++) slots[i] = 1.0f;")
    out.append("    for (int i = 0; i < LOOPS; i++) best[i] = 1e30;")
    out.append(f"    static const long iterations[LOOPS] = {{{', '.join(str(iterations_of(b, iterations)) for b in bodies)}}};")
    out.append(f"    for (int r = 0; r < {rounds}; r++)")
    out.append("        for (int i = 0; i < LOOPS; i++) {")
    out.append("            double t = now(); loops[i](iterations[i]); t = now() - t;")
    out.append("            if (t < best[i]) best[i] = t;")
    out.append("        }")
    out.append('    for (int i = 0; i < LOOPS; i++) printf("%.9f\\n", best[i]);')
    out.append("    return 0;\n}\n")
    return "\n".join(out)


def classify(alone, with_mul, with_add, divider=False, step=0.5):
    """A kind's class from its cycles an instruction alone and the multiply-pipe and
    add-pipe cycles it takes beside multiplies and adds, against `step`, a multiply's
    cycles alone (0.5 where a pipe does a 256-bit operation a cycle, as Zen 3's do; 1.0
    where it takes two halves, as Zen 1's): a multiply takes a pipe 2 steps. Divisions and
    square roots are the divider's, whatever else they take."""
    if divider:
        return "divider"
    if with_mul >= 1.5 * step:
        return "multiply"
    if with_add >= 1.5 * step:
        return "add"
    if with_mul >= 0.2 * step and with_add >= 0.2 * step:
        return "shuffle"
    return "any" if alone <= 0.6 * step else "unit"


def run_loops(loops, iterations, cc):
    """Compiles and runs the loops ([`c_source`]): each one's cycles an iteration, and the
    clock in GHz."""
    work = tempfile.mkdtemp(prefix="probe-pipes-")
    try:
        source, binary = os.path.join(work, "probe.c"), os.path.join(work, "probe")
        with open(source, "w") as f:
            f.write(c_source(loops, iterations))
        built = subprocess.run([cc, "-O1", "-o", binary, source], capture_output=True, text=True)
        if built.returncode != 0:
            fail(f"{cc} failed: {built.stderr.strip()[-2000:]}")
        ran = subprocess.run([binary], capture_output=True, text=True)
        if ran.returncode != 0:
            fail(f"the probe failed ({ran.returncode}): {ran.stderr.strip()[-500:]}")
        times = [float(x) for x in ran.stdout.split()]
    finally:
        shutil.rmtree(work, ignore_errors=True)
    ghz = 8 * iterations / times[0] / 1e9
    return [t * ghz * 1e9 / iterations_of(body, iterations) for body, t in zip(loops, times[1:])], ghz


def window_loop(n, waiting):
    """Two chains of WINDOW_CHAIN dependent square roots (on %ymm0 and %ymm1), each
    followed by `n` FP ands that read its result (`waiting`) or do not."""
    body = []
    for chain in (0, 1):
        body += [f"vsqrtps %ymm{chain}, %ymm{chain}"] * WINDOW_CHAIN
        source = f"%ymm{chain}" if waiting else "%ymm14"
        body += [f"vandps {source}, %ymm15, %ymm{2 + i % 12}" for i in range(n)]
    return body


def knee(times):
    """The first (n, cycles) of a scan, in order of n, whose time is over 1.5 times the
    first's (the chains no longer overlap), and the one before it; `None` where none is."""
    for before, (n, cycles) in zip(times, times[1:]):
        if cycles > 1.5 * times[0][1]:
            return before[0], n
    return None


def measure_window(iterations, cc):
    """How many FP instructions the core holds, by [`window_loop`]s: keyed by `waiting`
    (True: the ands read the chain's result; False: they do not), (the most with which the
    chains overlapped, the fewest with which they did not), the chain's roots included;
    `None` past the scan. A coarse scan, then a fine one between its knee's two points."""
    found = {}
    for waiting in (True, False):
        coarse = list(range(0, WINDOW_MOST + 1, 16))
        cycles, _ = run_loops([window_loop(n, waiting) for n in coarse], iterations, cc)
        rough = knee(list(zip(coarse, cycles)))
        if rough is None:
            found[waiting] = None
            continue
        fine = [0, *range(rough[0], rough[1] + 1, 2)]
        cycles, _ = run_loops([window_loop(n, waiting) for n in fine], iterations, cc)
        low, high = knee(list(zip(fine, cycles))) or rough
        found[waiting] = (low + WINDOW_CHAIN, high + WINDOW_CHAIN)
    return found


def measure(iterations, cc):
    """On this core: each kind's (cycles alone, multiply-pipe cycles, add-pipe cycles,
    class) ([`derive`]), the instructions a cycle issued at most, the latencies
    ([`latencies`]), the instructions a cycle of each front-end loop, by (size, variant),
    and the clock in GHz."""
    loops, keys = [], []
    for kind in KINDS:
        for others in (None, *BESIDE):
            loops.append(loop_body(kind, others))
            keys.append((kind, others))
    loops.append(ISSUE)
    keys.append(("issue", None))
    for name, (body, _, _) in LATENCIES.items():
        loops.append(body)
        keys.append(("latency", name))
    for size in FRONT_END_SIZES:
        for variant in FRONT_END:
            loops.append(front_end_loop(size, variant))
            keys.append(("front end", (size, variant)))
    # The multiplies and adds alone, as many as a loop holds beside a kind.
    for others in BESIDE:
        for count in sorted({c for _, c in map(counts, KINDS)}):
            loops.append(beside(others, count))
            keys.append((("base", count), others))
    cycles, ghz = run_loops(loops, iterations, cc)
    cycles = dict(zip(keys, cycles))
    chains = {name: cycles[("latency", name)] for name in LATENCIES}
    front = {key: key[0] / cycles[("front end", key)] for key in itertools.product(FRONT_END_SIZES, FRONT_END)}
    return derive(cycles), ISSUE_OPS / cycles[("issue", None)], latencies(chains), front, ghz


def derive(cycles):
    """Per kind, from cycles a loop iteration (keyed by (kind, others)): its cycles alone,
    the pipe-cycles it takes from the multiplies and from the adds (beyond what the
    slower of the kind and the others alone would take), and its class."""
    table = {}
    multiply = BESIDE[0]
    step = cycles[(multiply, None)] / counts(multiply)[0]
    for kind in KINDS:
        count, others = counts(kind)
        alone = cycles[(kind, None)]
        took = []
        for pipe in BESIDE:
            floor = max(alone, cycles[(("base", others), pipe)])
            took.append(max(0.0, 2 * (cycles[(kind, pipe)] - floor) / count))
        per = alone / count
        divider = kind[0] in DIVIDER
        table[kind] = (per, took[0], took[1], classify(per, took[0], took[1], divider, step))
    return table


def latencies(chains):
    """Each chain's latency, in cycles, from its cycles a loop iteration: the loop's
    time less the latencies of the other instructions it holds, over how many of the
    thing measured it holds."""
    out = {}
    for name, (_, others, count) in LATENCIES.items():
        out[name] = (chains[name] - sum(out[o] for o in others)) / count
    return out


def fp_bound(load):
    """The fewest cycles in which the four FP pipes do `load` (pipe-cycles per class, each
    class on the pipes PIPES allows): the largest load of classes confined to a set of
    pipes over the size of the set, which a fractional schedule attains."""
    best = 0.0
    for size in range(1, 5):
        for pipes in itertools.combinations(range(4), size):
            inside = sum(v for c, v in load.items() if set(PIPES[c]) <= set(pipes))
            best = max(best, inside / size)
    return best


def costs(kind, table):
    """What one instruction of `kind` takes: [(resource, cycles)], a resource being an FP
    class of PIPES (its pipe-cycles) or a unit of its own ('divider', 'loads', 'stores',
    or the kind's mnemonic). A memory operand is a load (what a plain load takes); an
    instruction that reads memory and whose register form runs on the FP pipes also takes
    what that form takes there (its own time alone is the loads')."""
    per, mul, add, cls = table[kind]
    op, form = kind
    load = [("loads", table[("vmovups", "mem")][0])] if form == "mem" else []
    if cls == "divider":
        return [("divider", per), ("multiply", mul)]
    if cls == "unit":
        plain = table.get((op, "reg"))
        if form == "mem" and plain and plain[3] in PIPES:
            return costs((op, "reg"), table) + load
        if form == "store":
            return [("stores", per)]
        if form == "mem" and op.startswith(("vmov", "vbroadcast", "vpbroadcast")):
            return [("loads", per)]
        return [(op, per)] + load
    # Pipe-cycles: as measured against the multiplies or the adds, or the time alone
    # times the pipes the class may use.
    taken = {"multiply": mul, "add": add}.get(cls, per * len(PIPES[cls]))
    return [(cls, taken)] + load


def instructions_of(walk_lines):
    """A walk's instructions: its lines but blank ones, labels and other directives, and
    comments."""
    lines = (line.strip() for line in walk_lines)
    return [line for line in lines if line and not line.startswith((".", "#"))]


def budget(walk_lines, table):
    """What the walk needs of each resource, in cycles: 'FP pipes' (the four shared out),
    'multiply pipes' and 'add pipes' alone, and each unit of its own; the vector
    instructions no kind was probed for, by mnemonic; and how many instructions there are."""
    load = {c: 0.0 for c in PIPES}
    units, missing = {}, {}
    lines = instructions_of(walk_lines)
    for line in lines:
        op, _, operands = line.partition(" ")
        if not op.startswith("v"):
            continue  # scalar: the integer pipes
        kind = kind_of(op, operands)
        if kind is None:
            continue
        if kind not in table:
            missing[op] = missing.get(op, 0) + 1
            continue
        for resource, cycles in costs(kind, table):
            if resource in load:
                load[resource] += cycles
            else:
                units[resource] = units.get(resource, 0.0) + cycles
    needs = {"FP pipes": fp_bound(load), "multiply pipes": load["multiply"] / 2, "add pipes": load["add"] / 2}
    needs.update(units)
    return needs, missing, len(lines)


def positive(kind):
    def value(text):
        v = kind(text)
        if v <= 0:
            raise argparse.ArgumentTypeError(f"more than 0, not {text}")
        return v
    return value


class OneLineErrors(argparse.ArgumentParser):
    """Bad arguments as one line naming the argument, exit status 2 (not the usage text)."""

    def error(self, message):
        print(f"probe-pipes: {message}", file=sys.stderr)
        sys.exit(2)


def main():
    parser = OneLineErrors(description=__doc__.split("\n\n")[0])
    parser.add_argument("--walk", help="assembly from scripts/model-lanes.py --keep")
    parser.add_argument("--per-evaluation", type=positive(float), help="instructions per evaluation, to give the budget per evaluation")
    parser.add_argument("--iterations", type=positive(int), default=4_000_000)
    parser.add_argument("--cpu", type=int, default=max(os.sched_getaffinity(0)), help="the CPU to pin to (default: the last one this process may use)")
    args = parser.parse_args()
    lines = None
    if args.walk:
        try:
            with open(args.walk) as f:
                lines = f.read().splitlines()
        except (OSError, UnicodeDecodeError) as e:
            print(f"probe-pipes: --walk: {getattr(e, 'strerror', None) or 'not text'}: {args.walk}", file=sys.stderr)
            sys.exit(2)
        if not instructions_of(lines):
            print(f"probe-pipes: --walk: no instructions in {args.walk}", file=sys.stderr)
            sys.exit(2)
    elif args.per_evaluation:
        print("probe-pipes: --per-evaluation: needs --walk", file=sys.stderr)
        sys.exit(2)
    try:
        os.sched_setaffinity(0, {args.cpu})
    except OSError as e:
        print(f"probe-pipes: --cpu: {e.strerror}: {args.cpu}", file=sys.stderr)
        sys.exit(2)
    cc = shutil.which("cc") or fail("no cc on PATH")
    table, issue, chains, front, ghz = measure(args.iterations, cc)
    window = measure_window(max(1, args.iterations // 16), cc)
    print(f"clock {ghz:.2f} GHz (a chain of dependent adds), CPU {args.cpu}; "
          f"{issue:.2f} instructions a cycle issued at most (FP logic and integer adds, 1:1 their pipes)")
    print()
    print("| instruction | form | cycles each, alone | multiply-pipe cycles it takes | add-pipe cycles it takes | class |")
    print("|---|---|---|---|---|---|")
    for (op, form), (per, mul, add, cls) in table.items():
        print(f"| {op} | {form} | {per:.2f} | {mul:.2f} | {add:.2f} | {cls} |")
    print()
    print("latencies (cycles): " + ", ".join(f"{name} {cycles:.1f}" for name, cycles in chains.items()))
    print(f"front end, instructions a cycle from loops of {' / '.join(map(str, FRONT_END_SIZES))} instructions: "
          + "; ".join(f"{v} " + " / ".join(f"{front[(n, v)]:.2f}" for n in FRONT_END_SIZES) for v in FRONT_END))
    held = {True: "waiting on its result", False: "not waiting (done, not yet retired)"}
    print("window, FP instructions the core holds behind a chain of square roots (the most with which the next chain "
          "still overlapped - the fewest with which it did not): "
          + "; ".join(f"{held[w]} {r[0]}-{r[1]}" if r else f"{held[w]} more than {WINDOW_MOST + WINDOW_CHAIN}"
                      for w, r in window.items()))
    if lines is None:
        return
    needs, missing, instructions = budget(lines, table)
    needs["issue"] = instructions / issue
    scale = args.per_evaluation / instructions if args.per_evaluation else None
    print()
    print(f"the walk's {instructions} instructions need, at least (cycles{', and per evaluation' if scale else ''}):")
    for name, cycles in sorted(needs.items(), key=lambda kv: -kv[1]):
        print(f"- {name}: {cycles:.0f}" + (f" ({cycles * scale:.2f} per evaluation)" if scale else ""))
    if missing:
        print("not probed (left out of the budget): " + ", ".join(f"{op} x{n}" for op, n in sorted(missing.items())))


if __name__ == "__main__":
    main()
