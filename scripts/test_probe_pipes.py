"""Tests of scripts/probe-pipes.py's own logic: how it reads a walk's instructions, the
probe loops it writes, how it sorts a kind into a class from its times, the FP pipes'
bound and the budget, and its argument errors. They run no probe (`make test` runs them:
`python3 -m unittest discover -s scripts`).
"""

import contextlib
import importlib.util
import io
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("probe_pipes", os.path.join(HERE, "probe-pipes.py"))
probe_pipes = importlib.util.module_from_spec(spec)
spec.loader.exec_module(probe_pipes)


def synthetic_cycles(halves=1):
    """Cycles a loop iteration as a Zen 3 gives them (docs/cpu.md): every kind a multiply
    but the ones named, the bases 4 and 6 cycles (eight and twelve on two pipes); with
    `halves` 2, every time doubled, as on a Zen 1, whose pipes take a 256-bit operation
    in two halves."""
    cycles = {}
    for others, count in (("vmulps", 8), ("vmulps", 12), ("vaddps", 8), ("vaddps", 12)):
        cycles[(("base", count), (others, "reg"))] = halves * count / 2
    shape = {
        ("vaddps", "reg"): (4.0, 4.0, 8.0),  # the add pipes
        ("vpand", "reg"): (2.0, 4.0, 4.0),  # any pipe
        ("vunpcklps", "reg"): (4.0, 5.5, 5.4),  # one multiply and one add pipe
        ("vmovups", "mem"): (4.0, 4.0, 4.0),  # the load ports
        ("vpand", "mem"): (4.0, 4.0, 4.0),  # as many as the load ports allow
        ("vmovups", "store"): (8.0, 8.0, 8.0),  # one store a cycle
        ("vdivps", "reg"): (3.5, 7.0, 6.0),  # one a loop beside twelve
    }
    for kind in probe_pipes.KINDS:
        alone, mul, add = shape.get(kind, (4.0, 8.0, 4.0))
        cycles[(kind, None)] = halves * alone
        cycles[(kind, ("vmulps", "reg"))] = halves * mul
        cycles[(kind, ("vaddps", "reg"))] = halves * add
    return cycles


class Reading(unittest.TestCase):
    def test_kinds_of_a_walks_instructions(self):
        k = probe_pipes.kind_of
        self.assertEqual(k("vmulps", "%ymm1, %ymm2, %ymm3"), ("vmulps", "reg"))
        self.assertEqual(k("vmulps", "96(%rsp), %ymm2, %ymm3"), ("vmulps", "mem"))
        self.assertEqual(k("vmovups", "%ymm1, 176(%rsp)"), ("vmovups", "store"))
        self.assertEqual(k("vmovdqu", "%ymm1, (%rdi)"), ("vmovups", "store"))
        self.assertEqual(k("vmovups", "64(%rsi), %ymm2"), ("vmovups", "mem"))
        self.assertEqual(k("vcmpgt_oqps", "%ymm1, %ymm2, %ymm3"), ("vcmpps", "reg"))
        self.assertEqual(k("vbroadcastss", "-388608(%rip), %ymm9 # 0x6170"), ("vbroadcastss", "mem"))
        # The comment's brackets and addresses are not operands.
        self.assertEqual(k("vpermpd", "$68, %ymm0, %ymm0       # ymm0 = ymm0[0,1,0,1]"), ("vpermpd", "reg"))
        # No pipe: a register move and a zeroing idiom; a real xor is one.
        self.assertIsNone(k("vmovaps", "%ymm10, %ymm2"))
        self.assertIsNone(k("vxorps", "%xmm1, %xmm1, %xmm1"))
        self.assertEqual(k("vxorps", "%ymm1, %ymm2, %ymm2"), ("vxorps", "reg"))


class Probes(unittest.TestCase):
    def test_loops_have_eight_of_a_kind_or_one_division_beside_twelve(self):
        body = probe_pipes.loop_body(("vaddps", "reg"), ("vmulps", "reg"))
        self.assertEqual(sum(line.startswith("vaddps") for line in body), 8)
        self.assertEqual(sum(line.startswith("vmulps") for line in body), 8)
        # Each kind writes registers the others do not read or write.
        self.assertTrue(all("%ymm8" in l or "%ymm9" in l or "%ymm10" in l or "%ymm11" in l
                            for l in body if l.startswith("vaddps")))
        body = probe_pipes.loop_body(("vdivps", "reg"), ("vmulps", "reg"))
        self.assertEqual(sum(line.startswith("vdivps") for line in body), 1)
        self.assertEqual(sum(line.startswith("vmulps") for line in body), 12)
        self.assertEqual(probe_pipes.loop_body(("vdivps", "reg"), None), ["vdivps %ymm15, %ymm14, %ymm8"])

    def test_the_c_source_escapes_registers_and_keeps_the_operands(self):
        long_loop = probe_pipes.front_end_loop(600, "long")
        source = probe_pipes.c_source([["vmovups %ymm8, 192(%1)"], long_loop], 1000)
        self.assertIn('"vmovups %%ymm8, 192(%1)\\n"', source)
        self.assertIn('"add %%rbx, %%rax\\n"', source)
        # The clock's and a short loop run 1000 times, a loop of 600 instructions 106.
        self.assertIn("static const long iterations[LOOPS] = {1000, 1000, 106};", source)
        self.assertIn("loops[i](iterations[i]);", source)
        self.assertIn(f"#define SLOTS {probe_pipes.SLOTS_BYTES // 4}", source)
        # The clock's loop and the one given, each run once a round.
        self.assertIn("static void (*const loops[])(long) = {loop0, loop1, loop2};", source)
        self.assertIn("for (int r = 0; r < 7; r++)", source)


    def test_front_end_loops_have_the_mix_and_the_offsets_their_variant_names(self):
        for variant in probe_pipes.FRONT_END:
            body = probe_pipes.front_end_loop(600, variant)
            self.assertEqual(len(body), 600)
            loads = [l for l in body if "(%1)" in l]
            adds = [l for l in body if l.startswith("add ")]
            self.assertEqual((len(loads), len(adds)), (200, 200))
            offsets = [int(l.split("(")[0].split()[-1]) for l in loads]
            immediates = {int(l.split("$")[1].split(",")[0]) for l in adds}
            # Every load inside the slots.
            self.assertLessEqual(max(offsets) + 32, probe_pipes.SLOTS_BYTES)
            if variant == "short":
                # 8-bit displacements and immediates, every load inside one 64-byte line.
                self.assertTrue(all(0 <= o < 128 and o % 32 == 0 for o in offsets))
                self.assertEqual(immediates, {1})
            else:
                self.assertTrue(all(o >= 128 for o in offsets))
                self.assertEqual(immediates, {100000})
                straddling = sum(o % 64 + 32 > 64 for o in offsets)
                self.assertEqual(straddling, 100 if variant == "straddling" else 0)
            # The FP ands write fourteen registers in turn and read only %ymm15 besides
            # their own: no chain but a register's own, one and every fourteen.
            fp = [l for l in body if l.startswith("vandps")]
            written = [l.split("%ymm")[-1] for l in fp]
            self.assertEqual(written[:14], [str(d) for d in range(14)])
            self.assertTrue(all("%ymm14" not in l and l.count("%ymm15") <= 1 for l in fp))

    def test_window_loops_wait_on_their_chain_or_do_not(self):
        chain = ["vsqrtps %ymm0, %ymm0"] * probe_pipes.WINDOW_CHAIN
        body = probe_pipes.window_loop(20, True)
        self.assertEqual(len(body), 2 * (probe_pipes.WINDOW_CHAIN + 20))
        self.assertEqual(body[:probe_pipes.WINDOW_CHAIN], chain)
        ands = [l for l in body if l.startswith("vandps")]
        self.assertEqual(sum(l.startswith("vandps %ymm0,") for l in ands), 20)
        self.assertEqual(sum(l.startswith("vandps %ymm1,") for l in ands), 20)
        # The ands write neither chain's register nor their sources.
        self.assertFalse(any(l.endswith(("%ymm0", "%ymm1", "%ymm14", "%ymm15")) for l in ands))
        independent = probe_pipes.window_loop(20, False)
        self.assertFalse(any(l.startswith(("vandps %ymm0,", "vandps %ymm1,")) for l in independent))
        self.assertEqual(len(independent), len(body))

    def test_the_knee_is_where_the_chains_stop_overlapping(self):
        # Overlapped: one chain's 120 cycles and a little; not: twice that.
        times = [(0, 120.0), (16, 121.0), (32, 150.0), (48, 179.0), (64, 270.0)]
        self.assertEqual(probe_pipes.knee(times), (48, 64))
        self.assertIsNone(probe_pipes.knee(times[:4]))

    def test_only_loops_longer_than_64_instructions_run_fewer_times(self):
        self.assertEqual(probe_pipes.iterations_of(["x"] * 64, 1000), 1000)
        self.assertEqual(probe_pipes.iterations_of(["x"] * 1320, 4_000_000), 4_000_000 * 64 // 1320)
        self.assertEqual(probe_pipes.iterations_of(["x"] * 100_000, 10), 1)


class Classes(unittest.TestCase):
    def test_each_kind_gets_the_class_its_times_say(self):
        table = probe_pipes.derive(synthetic_cycles())
        self.assertEqual(table[("vmulps", "reg")], (0.5, 1.0, 0.0, "multiply"))
        self.assertEqual(table[("vaddps", "reg")], (0.5, 0.0, 1.0, "add"))
        self.assertEqual(table[("vpand", "reg")], (0.25, 0.0, 0.0, "any"))
        per, mul, add, cls = table[("vunpcklps", "reg")]
        self.assertEqual((per, cls), (0.5, "shuffle"))
        self.assertAlmostEqual(mul, 0.375)
        self.assertAlmostEqual(add, 0.35)
        self.assertEqual(table[("vmovups", "mem")], (0.5, 0.0, 0.0, "unit"))
        self.assertEqual(table[("vmovups", "store")], (1.0, 0.0, 0.0, "unit"))
        # A division: 3.5 cycles of the divider, and 7 against twelve multiplies' 6 is
        # two cycles of a multiply pipe; none of an add pipe.
        self.assertEqual(table[("vdivps", "reg")], (3.5, 2.0, 0.0, "divider"))

    def test_a_core_of_half_width_pipes_gets_the_same_classes_and_twice_the_cycles(self):
        zen3 = probe_pipes.derive(synthetic_cycles())
        zen1 = probe_pipes.derive(synthetic_cycles(halves=2))
        self.assertEqual({k: v[3] for k, v in zen1.items()}, {k: v[3] for k, v in zen3.items()})
        for kind in (("vpand", "reg"), ("vunpcklps", "reg"), ("vmulps", "mem"), ("vmovups", "store")):
            double = [(r, 2 * c) for r, c in probe_pipes.costs(kind, zen3)]
            self.assertEqual(probe_pipes.costs(kind, zen1), double, kind)

    def test_the_fp_bound_shares_the_pipes_out_as_the_classes_allow(self):
        bound = probe_pipes.fp_bound
        zero = {c: 0.0 for c in probe_pipes.PIPES}
        self.assertEqual(bound({**zero, "multiply": 10}), 5.0)
        # Work that may run anywhere goes to the idle add pipes.
        self.assertEqual(bound({**zero, "multiply": 10, "any": 10}), 5.0)
        self.assertEqual(bound({**zero, "multiply": 10, "add": 10, "any": 10}), 7.5)
        # Shuffles may use one multiply pipe and one add pipe (1 and 2): beside as much
        # multiply work, the three pipes 0, 1 and 2 share both.
        self.assertAlmostEqual(bound({**zero, "multiply": 10, "shuffle": 10}), 20 / 3)
        self.assertEqual(bound({**zero, "multiply": 10, "add": 10, "shuffle": 4}), 6.0)


class Latencies(unittest.TestCase):
    def test_each_chain_less_the_latencies_it_adds_up(self):
        chains = {name: 0.0 for name in probe_pipes.LATENCIES}
        chains.update({"vaddps": 12.0, "vpand": 4.0, "vdivps": 11.0,
                       "FP <-> integer crossing": 12.0, "256-bit store, then load": 13.0})
        got = probe_pipes.latencies(chains)
        self.assertEqual(got["vaddps"], 3.0)
        self.assertEqual(got["vdivps"], 11.0)
        # 12 cycles for two adds (3 each), two ands (1 each) and four crossings.
        self.assertEqual(got["FP <-> integer crossing"], 1.0)
        # 13 cycles for the round trip and an add.
        self.assertEqual(got["256-bit store, then load"], 10.0)


class Budget(unittest.TestCase):
    def test_a_walk_adds_up_to_each_resource(self):
        table = probe_pipes.derive(synthetic_cycles())
        walk = [
            ".Ltarget:",
            "vmulps %ymm1, %ymm2, %ymm3",
            "vmulps 96(%rsp), %ymm2, %ymm3",
            "vaddps %ymm1, %ymm2, %ymm3",
            "vpand 64(%rsi), %ymm2, %ymm3",  # its register form runs anywhere, and a load
            "vmovups %ymm1, 176(%rsp)",
            "vmovaps %ymm10, %ymm2",
            "vdivps %ymm1, %ymm2, %ymm3",
            "cmpq %rax, %rbx",
            "vfmadd231ps %ymm1, %ymm2, %ymm3",
            "je .Ltarget",
        ]
        needs, missing, instructions = probe_pipes.budget(walk, table)
        self.assertEqual(instructions, 10)
        self.assertEqual(missing, {"vfmadd231ps": 1})
        # Multiply pipes: two multiplies and the division's two cycles.
        self.assertEqual(needs["multiply pipes"], 2.0)
        self.assertEqual(needs["add pipes"], 0.5)
        self.assertEqual(needs["FP pipes"], 2.0)
        self.assertEqual(needs["divider"], 3.5)
        self.assertEqual(needs["loads"], 1.0)
        self.assertEqual(needs["stores"], 1.0)

    def test_a_memory_operand_costs_a_load_beside_its_register_forms_pipes(self):
        table = probe_pipes.derive(synthetic_cycles())
        self.assertEqual(probe_pipes.costs(("vpand", "mem"), table), [("any", 1.0), ("loads", 0.5)])
        self.assertEqual(probe_pipes.costs(("vmulps", "mem"), table), [("multiply", 1.0), ("loads", 0.5)])
        self.assertEqual(probe_pipes.costs(("vmovups", "mem"), table), [("loads", 0.5)])
        self.assertEqual(probe_pipes.costs(("vmovups", "store"), table), [("stores", 1.0)])


class Arguments(unittest.TestCase):
    def run_main(self, *argv):
        err = io.StringIO()
        old = sys.argv
        sys.argv = ["probe-pipes.py", *argv]
        try:
            with contextlib.redirect_stderr(err), self.assertRaises(SystemExit) as exit:
                probe_pipes.main()
        finally:
            sys.argv = old
        return exit.exception.code, err.getvalue()

    def test_bad_arguments_are_one_line_naming_them_and_exit_2(self):
        for argv, wanted in (
            (["--per-evaluation", "0"], "--per-evaluation"),
            (["--iterations", "x"], "--iterations"),
            (["--walk", "/nonexistent/walk.s"], "--walk"),
            (["--walk", os.devnull], "--walk: no instructions"),
            (["--per-evaluation", "24.5"], "--per-evaluation: needs --walk"),
        ):
            code, err = self.run_main(*argv)
            self.assertEqual(code, 2, err)
            self.assertEqual(len(err.strip().splitlines()), 1, err)
            self.assertIn(wanted, err)
            self.assertTrue(err.startswith("probe-pipes: "), err)


if __name__ == "__main__":
    unittest.main()
