#!/usr/bin/env python3
"""Modelled profile of the CPU batch evaluator's AVX2 loop on CPUs this machine is not.

A developer's tool (not run by `make test`, which runs its tests, test_model_lanes.py;
it needs valgrind and llvm-mca, from the `valgrind` and `llvm` packages). It answers
what `perf stat` would on a machine whose counters a VM hides, and what a machine one
does not have would do with the same code:

1. builds a small driver against the tree TREE (default: this checkout; the build is kept
   in this checkout's target/model-lanes) that shades one bench scene's patch with
   `lanes::shade_all_with(.., Pow::Lanes, Isa::Avx2)` REPS times, and times it on this
   machine (one thread, the best of 400 runs, the clock by a chain of dependent adds);
2. runs it under callgrind, collecting only inside `shade_all_avx2`, with instruction
   and conditional-jump counts (what ran, and how often each branch went each way);
3. walks the function's machine code from its entry, taking each conditional branch in
   the proportion callgrind counted (error diffusion per branch, so the walk's mix of
   blocks is the run's), and keeps a window of that walk, past its setup, as straight-line
   assembly;
4. gives the window to llvm-mca for each CPU model (`-mcpu`): cycles per instruction, the
   resource that binds, and from callgrind's instructions per evaluation the cycles per
   evaluation; and the same for a multiply + add peak kernel (independent chains of
   256-bit multiplies and adds, as `conform/src/bench/peak.rs` runs), so that the
   fraction of the peak is the model's against the model's;
5. runs it once more under callgrind's cache simulation (Zen's L1D and L2 sizes, no
   prefetcher) on CACHE_FRAGMENTS fragments, more than the L2 holds: data reads, writes
   and misses per evaluation, beside the lines the fragments' rows and colours take, the
   misses no loop can avoid (the cache misses of a `perf stat`).

The model is LLVM's scheduling model of each core (ports, latencies, queue sizes), not
the core: it does not model caches (step 5 counts the misses apart), branch
mispredictions, or the front end. Check it where one can measure (docs/cpu.md:
"A modelled profile") before trusting it where one cannot.

Usage: scripts/model-lanes.py [--tree DIR] [--scene "4 point"] [--fragments 4608]
       [--reps 10] [--cache-fragments 65536] [--window 40000] [--cpus znver1,znver3]
       [--flop 71.9] [--keep FILE]
"""

import argparse
import collections
import os
import re
import shutil
import subprocess
import sys
import tempfile

# The simulated caches: L1D and L2 of Zen 1 and Zen 3 alike (32 KB and 512 KB, 8-way,
# 64-byte lines); callgrind models no prefetcher.
CACHES = ["--D1=32768,8,64", "--LL=524288,8,64"]
CACHE_NAMES = "D1 32 KB and LL 512 KB, 8-way, 64-byte lines, as Zen's L1D and L2, no prefetch"

DRIVER = r"""
use phongkit::reference::lanes::{shade_all_with, Isa, Pow};
use phongkit_conform::bench::scenes::{fragments, named, patch_size};
use std::time::Instant;

/// The clock of this thread: chains of dependent integer adds, one a cycle on x86-64.
fn clock_ghz() -> f64 {
    let n: u64 = 400_000_000;
    let start = Instant::now();
    unsafe {
        std::arch::asm!(
            "2:", "add {a}, {b}", "add {a}, {b}", "add {a}, {b}", "add {a}, {b}",
            "sub {n}, 4", "jnz 2b",
            a = inout(reg) 0u64 => _, b = in(reg) 1u64, n = inout(reg) n => _,
        );
    }
    n as f64 / start.elapsed().as_secs_f64() / 1e9
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(scene) = named(&args[1]) else {
        eprintln!("--scene: no bench scene is named {:?}", args[1]);
        std::process::exit(2);
    };
    let n: usize = args[2].parse().expect("fragments");
    let reps: usize = args[3].parse().expect("repetitions");
    let frags = fragments(n, patch_size(&scene), scene.material);
    let mut out = vec![Default::default(); n];
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let start = Instant::now();
        shade_all_with(&scene.lights, std::hint::black_box(&frags), &mut out, Pow::Lanes, Isa::Avx2);
        best = best.min(start.elapsed().as_secs_f64());
        std::hint::black_box(&out);
    }
    let evaluations = (n * scene.lights.count()) as f64;
    let ghz = if args.len() > 4 { clock_ghz() } else { 0.0 };
    println!("{} {} {}", scene.lights.count(), best * 1e9 / evaluations, ghz);
}
"""
# Independent chains of 256-bit multiplies and adds in registers (the multiply + add
# peak, as conform/src/bench/peak.rs measures it), eight of each.
PEAK = "\n".join(
    [f"vmulps %ymm{i}, %ymm{i}, %ymm{i}" for i in range(8)]
    + [f"vaddps %ymm{i}, %ymm{i}, %ymm{i}" for i in range(8, 16)]
)

FUNCTION = "shade_all_avx2"


def fail(message):
    print(f"model-lanes: {message}", file=sys.stderr)
    sys.exit(1)


def run(cmd, **kw):
    result = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if result.returncode == 2 and result.stderr.startswith("--"):
        print(f"model-lanes: {result.stderr.strip()}", file=sys.stderr)
        sys.exit(2)
    if result.returncode != 0:
        fail(f"{cmd[0]} failed ({result.returncode}): {result.stderr.strip()[-2000:]}")
    return result.stdout


def build_driver(tree, work, target):
    os.makedirs(os.path.join(work, "src"))
    with open(os.path.join(work, "Cargo.toml"), "w") as f:
        f.write(
            '[package]\nname = "model-lanes-driver"\nversion = "0.0.0"\nedition = "2021"\n'
            "[dependencies]\n"
            f'phongkit = {{ path = "{tree}" }}\n'
            f'phongkit-conform = {{ path = "{tree}/conform", default-features = false }}\n'
        )
    with open(os.path.join(work, "src", "main.rs"), "w") as f:
        f.write(DRIVER)
    # The tree's lock file: the same versions of shared crates, and no network.
    shutil.copy(os.path.join(tree, "Cargo.lock"), work)
    # A target directory that outlives the run: the next run of the same tree rebuilds
    # only the driver.
    env = dict(os.environ, CARGO_TARGET_DIR=target)
    run(["cargo", "build", "--release", "--offline", "--quiet"], cwd=work, env=env)
    binary = os.path.join(work, "model-lanes-driver")
    shutil.copy(os.path.join(target, "release", "model-lanes-driver"), binary)
    return binary


def callgrind(binary, scene, fragments, reps, out, options):
    """The driver under callgrind with `options`, collecting only inside FUNCTION, into `out`."""
    run([
        "valgrind", "--tool=callgrind", *options,
        f"--toggle-collect=*{FUNCTION}", f"--callgrind-out-file={out}",
        binary, scene, str(fragments), str(reps),
    ])


def parse_totals(path):
    """A callgrind output's totals, by event name."""
    fields = {}
    with open(path) as f:
        lines = f.read().splitlines()
    for line in lines:
        key, _, value = line.partition(":")
        if key in ("events", "totals"):
            fields[key] = value.split()
    if len(fields) != 2:
        fail(f"no events and totals in {path}")
    return dict(zip(fields["events"], map(int, fields["totals"])))


def parse_callgrind(path):
    """Per-instruction counts and conditional branches' (taken, executed) by address."""
    names, counts, branches = {}, collections.Counter(), {}
    addr, function, pending = 0, "", None
    position = re.compile(r"^(0x[0-9a-f]+|[+-]\d+|\*)(?:\s+\S+)?(?:\s+(\d+))?\s*$")

    def moved(field, base):
        if field.startswith("0x"):
            return int(field, 16)
        if field[0] in "+-":
            return base + int(field)
        return base

    with open(path) as f:
        lines = f.read().splitlines()
    for line in lines:
        m = re.match(r"^(c?fn)=\((\d+)\)(?: (.*))?$", line)
        if m:
            if m.group(3):
                names[m.group(2)] = m.group(3)
            if m.group(1) == "fn":
                function = names.get(m.group(2), "")
            continue
        if line.startswith("calls="):
            pending = ("call",)
            continue
        m = re.match(r"^jcnd=(\d+)/(\d+) (\S+)", line)
        if m:
            pending = ("jcnd", int(m.group(1)), int(m.group(2)))
            continue
        if line.startswith("jump="):
            pending = ("jump",)
            continue
        m = position.match(line)
        if not m:
            continue
        addr = moved(m.group(1), addr)
        inside = function.endswith(FUNCTION)
        if pending is None:
            if inside and m.group(2):
                counts[addr] += int(m.group(2))
        elif pending[0] == "jcnd" and inside:
            taken, total = branches.get(addr, (0, 0))
            branches[addr] = (taken + pending[1], total + pending[2])
        pending = None
    return counts, branches


def streamed_lines(lights):
    """The 64-byte lines an evaluation reads and writes at least: a fragment's row of 16
    floats and its colour of 3 (lane.rs's ROW, the output's Vec3), shared by its lights."""
    return (16 + 3) * 4 / 64 / lights


def disassemble(binary):
    """The instructions of the functions whose symbols name FUNCTION (not its FMA twin), by address."""
    symbols = [l.split()[-1] for l in run(["nm", binary]).splitlines() if l.strip()]
    mangled = [s for s in symbols if FUNCTION in s and "fma" not in s]
    if not mangled:
        fail(f"no {FUNCTION} in {binary}")
    code = {}
    for symbol in mangled:
        text = run(["llvm-objdump", "-d", "--no-show-raw-insn", f"--disassemble-symbols={symbol}", binary])
        for line in text.splitlines():
            m = re.match(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
            if m:
                operands = re.sub(r"\s*<.*>", "", m.group(3)).strip()
                code[int(m.group(1), 16)] = (m.group(2), operands)
    return code


def walk(code, branches, entry, skip, window):
    """Straight-line instructions of a walk from entry, branches taken in proportion."""
    order = sorted(code)
    following = {a: b for a, b in zip(order, order[1:])}
    credit = collections.defaultdict(lambda: 0.5)
    trace, pc, steps = [], entry, 0
    while pc in code and len(trace) < window:
        op, operands = code[pc]
        if steps >= skip:
            trace.append((op, operands))
        steps += 1
        target = re.match(r"^0x([0-9a-f]+)$", operands)
        if op.startswith("ret"):
            break
        if op.startswith("j") and target:
            destination = int(target.group(1), 16)
            if op in ("jmp", "jmpq"):
                pc = destination
                continue
            taken, total = branches.get(pc, (0, 0))
            credit[pc] += taken / total if total else 0.0
            if credit[pc] >= 1.0:
                credit[pc] -= 1.0
                pc = destination
                continue
        pc = following.get(pc)
    if len(trace) < window // 2:
        fail(f"the walk left the function after {steps} instructions: skip or window too large")
    return trace


def assembly(trace):
    lines = [".Ltarget:"]
    for op, operands in trace:
        if op.startswith("j"):
            lines.append(f"{op} .Ltarget")
        elif op.startswith("call"):
            continue
        else:
            lines.append(f"{op} {operands}".strip())
    return "\n".join(lines) + "\n"


def mca(cpu, source, work, iterations):
    path = os.path.join(work, f"{cpu}.s")
    with open(path, "w") as f:
        f.write(source)
    result = subprocess.run([MCA, f"-mcpu={cpu}", f"-iterations={iterations}", "-bottleneck-analysis", path],
                            capture_output=True, text=True)
    if "not a recognized processor" in result.stderr:
        print(f"model-lanes: --cpus: {MCA} knows no CPU named {cpu!r}", file=sys.stderr)
        sys.exit(2)
    if result.returncode != 0:
        fail(f"llvm-mca failed ({result.returncode}): {result.stderr.strip()[-2000:]}")
    return parse_mca(result.stdout, iterations)


def parse_mca(text, iterations):
    """From llvm-mca's report (with -bottleneck-analysis) of `iterations` iterations: cycles
    per instruction, the block-throughput bound per instruction, the busiest resource and
    the share of the stalled cycles spent on data dependencies."""
    field = lambda name: float(re.search(rf"{name}:\s+([0-9.]+)", text).group(1))
    instructions, cycles = field("Instructions"), field("Total Cycles")
    resources = re.findall(r"-\s+(\S+)\s+\[\s*([0-9.]+)%\s*\]", text.split("Resource Pressure")[1].split("Data Dependencies")[0]) if "Resource Pressure" in text else []
    busiest = max(resources, key=lambda r: float(r[1])) if resources else ("-", "0")
    dependencies = re.search(r"Data Dependencies:\s+\[\s*([0-9.]+)%", text)
    return {
        "cpi": cycles / instructions,
        "bound": field("Block RThroughput") / (instructions / iterations),
        "busiest": f"{busiest[0]} {busiest[1]}%",
        "dependencies": f"{dependencies.group(1)}%" if dependencies else "-",
    }


class OneLineErrors(argparse.ArgumentParser):
    """Bad arguments as one line naming the argument, exit status 2 (not the usage text)."""

    def error(self, message):
        print(f"model-lanes: {message}", file=sys.stderr)
        sys.exit(2)


def at_least(low):
    def integer(text):
        value = int(text)
        if value < low:
            raise argparse.ArgumentTypeError(f"at least {low}, not {value}")
        return value
    return integer


def cpu_name():
    fields = {}
    with open("/proc/cpuinfo") as f:
        lines = f.read().splitlines()
    for line in lines:
        key, _, value = line.partition(":")
        fields.setdefault(key.strip(), value.strip())
    return f"{fields.get('model name', 'unknown CPU')}, family {fields.get('cpu family', '?')}"


def main():
    global MCA
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = OneLineErrors(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tree", default=here, help="a phongkit checkout (default: this one)")
    parser.add_argument("--scene", default="4 point", help="a bench scene's name")
    # 4,608 is a multiple of every group size the lanes have had (16, 24): a partial last
    # group is padded out of line, a call the walk cannot follow.
    parser.add_argument("--fragments", type=at_least(16), default=4608)
    parser.add_argument("--reps", type=at_least(1), default=10)
    parser.add_argument("--cache-fragments", type=at_least(16), default=65536,
                        help="fragments of the cache simulation (more than its LL holds)")
    parser.add_argument("--skip", type=at_least(0), default=20000, help="instructions of the walk left out first (setup)")
    parser.add_argument("--window", type=at_least(1000), default=40000, help="instructions of the walk modelled")
    parser.add_argument("--cpus", default="znver1,znver3")
    parser.add_argument("--flop", type=float, help="flop per evaluation (bench cpu's 'flop run'), for the fraction of the peak")
    parser.add_argument("--keep", help="write the modelled assembly to this file")
    args = parser.parse_args()
    MCA = shutil.which("llvm-mca") or shutil.which("llvm-mca-14") or fail("no llvm-mca on PATH")
    for tool in ("valgrind", "llvm-objdump", "nm", "cargo"):
        shutil.which(tool) or fail(f"no {tool} on PATH")

    work = tempfile.mkdtemp(prefix="model-lanes-")
    try:
        # Each CPU's multiply + add peak, in flop a cycle (an unknown name fails now, not
        # after the run).
        peaks = {cpu: 8 / mca(cpu, PEAK + "\n", work, 1000)["cpi"] for cpu in args.cpus.split(",")}
        target = os.path.join(here, "target", "model-lanes")
        binary = build_driver(os.path.abspath(args.tree), os.path.join(work, "driver"), target)
        # Measured here, one thread: the best of many runs, the clock after them.
        lights, ns, ghz = run([binary, args.scene, str(args.fragments), "400", "clock"]).split()
        lights, ns, ghz = int(lights), float(ns), float(ghz)
        out = os.path.join(work, "callgrind.out")
        callgrind(binary, args.scene, args.fragments, args.reps, out, ["--dump-instr=yes", "--collect-jumps=yes"])
        counts, branches = parse_callgrind(out)
        # One shading of more fragments than the LL holds, under the cache simulation.
        cache_out = os.path.join(work, "cache.out")
        callgrind(binary, args.scene, args.cache_fragments, 1, cache_out, ["--cache-sim=yes", *CACHES])
        caches = parse_totals(cache_out)
        code = disassemble(binary)
        evaluations = args.fragments * lights * args.reps
        executed = sum(counts.values())
        calls = sum(1 for a in counts if a in code and code[a][0].startswith("call"))
        if calls:
            fail(f"{FUNCTION} calls out of line in what ran ({calls} call sites): the walk does not follow calls "
                 "(a --fragments that is not a multiple of the lanes' group pads its last group out of line)")
        if not executed:
            fail(f"callgrind counted nothing in {FUNCTION}")
        entry = min(a for a in counts if a in code)
        trace = walk(code, branches, entry, args.skip, args.window)
        source = assembly(trace)
        if args.keep:
            with open(args.keep, "w") as f:
                f.write(source)

        # The walk's mix against the run's: divisions and square roots per instruction.
        heavy = ("vdivps", "vsqrtps")
        run_share = sum(n for a, n in counts.items() if a in code and code[a][0] in heavy) / executed
        walk_share = sum(1 for op, _ in trace if op in heavy) / len(trace)
        per_evaluation = executed / evaluations
        print(f"tree {args.tree}, scene {args.scene!r}: {per_evaluation:.2f} instructions per "
              f"evaluation (callgrind, {args.fragments} fragments x {lights} lights x {args.reps}); "
              f"divisions and square roots {100 * run_share:.2f}% of the run's instructions, "
              f"{100 * walk_share:.2f}% of the {len(trace)} modelled")
        print(f"measured on this machine ({cpu_name()}), one thread, {args.fragments} fragments, best of 400 runs: "
              f"{ns:.3f} ns per evaluation at {ghz:.2f} GHz (a chain of dependent adds) = "
              f"{ns * ghz:.1f} cycles per evaluation")
        per = lambda *events: sum(caches[e] for e in events) / (args.cache_fragments * lights)
        print(f"cache (callgrind's simulation, {CACHE_NAMES}; {args.cache_fragments} fragments once), per evaluation: "
              f"{per('Dr'):.2f} data reads and {per('Dw'):.2f} writes; {per('D1mr', 'D1mw'):.3f} D1 misses "
              f"({per('D1mr'):.3f} reads, {per('D1mw'):.3f} writes), {per('DLmr', 'DLmw'):.3f} LL misses; "
              f"the fragments' rows and colours alone are {streamed_lines(lights):.3f} lines")
        print()
        print("| CPU model (llvm-mca -mcpu) | IPC | cycles per evaluation | the busiest resource's cycles alone | busiest resource (share of the stalled cycles) | data dependencies | multiply + add peak, flop per cycle | fraction of it |")
        print("|---|---|---|---|---|---|---|---|")
        for cpu, peak_flop in peaks.items():
            loop = mca(cpu, source, work, 10)
            cycles = loop["cpi"] * per_evaluation
            fraction = f"{100 * args.flop / cycles / peak_flop:.1f}%" if args.flop else "-"
            print(f"| {cpu} | {1 / loop['cpi']:.2f} | {cycles:.1f} | {loop['bound'] * per_evaluation:.1f} | "
                  f"{loop['busiest']} | {loop['dependencies']} | {peak_flop:.1f} | {fraction} |")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
