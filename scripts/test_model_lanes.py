"""Tests of scripts/model-lanes.py's own logic: what it makes of callgrind's and llvm-mca's
output, the walk that stands for the run, and its argument errors. They need neither
valgrind nor llvm-mca (`make test` runs them: `python3 -m unittest discover -s scripts`).

testdata/mca-znver3-div-chain.txt is llvm-mca 14's report of DIV_CHAIN:
`llvm-mca-14 -mcpu=znver3 -iterations=100 -bottleneck-analysis`.
"""

import collections
import contextlib
import importlib.util
import io
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("model_lanes", os.path.join(HERE, "model-lanes.py"))
model_lanes = importlib.util.module_from_spec(spec)
spec.loader.exec_module(model_lanes)

DIV_CHAIN = """vmulps %ymm0, %ymm1, %ymm1
vaddps %ymm2, %ymm3, %ymm3
vdivps %ymm4, %ymm5, %ymm5
vaddps %ymm5, %ymm6, %ymm6
"""

# A loop of 4 instructions at 0x10..0x1c whose conditional jump at 0x14 skips 0x18 a
# quarter of the times it runs; the loop's jump at 0x1c goes back to 0x10.
LOOP = {
    0x10: ("vmulps", "%ymm0, %ymm1, %ymm1"),
    0x14: ("je", "0x1c"),
    0x18: ("vaddps", "%ymm2, %ymm3, %ymm3"),
    0x1c: ("jmp", "0x10"),
}


class Walk(unittest.TestCase):
    def test_takes_each_branch_in_the_counted_proportion(self):
        trace = model_lanes.walk(LOOP, {0x14: (250, 1000)}, 0x10, 0, 3000)
        visits = collections.Counter(op for op, _ in trace)
        loops = visits["vmulps"]
        self.assertAlmostEqual(visits["vaddps"] / loops, 0.75, delta=1 / loops)

    def test_skips_the_setup_and_keeps_the_window(self):
        trace = model_lanes.walk(LOOP, {0x14: (0, 1000)}, 0x10, 5, 1000)
        self.assertEqual(len(trace), 1000)
        # 5 left out: the walk starts at the 6th instruction, 0x14 of the second loop.
        self.assertEqual(trace[0], ("je", "0x1c"))

    def test_fails_when_the_walk_leaves_the_function_early(self):
        code = {0x10: ("vmulps", "%ymm0, %ymm1, %ymm1"), 0x14: ("retq", "")}
        with contextlib.redirect_stderr(io.StringIO()) as err, self.assertRaises(SystemExit) as e:
            model_lanes.walk(code, {}, 0x10, 0, 1000)
        self.assertEqual(e.exception.code, 1)
        self.assertIn("left the function", err.getvalue())


class Assembly(unittest.TestCase):
    def test_jumps_go_to_the_label_and_calls_are_left_out(self):
        trace = [("vmulps", "%ymm0, %ymm1, %ymm1"), ("jne", "0x40"), ("callq", "0x80"), ("retq", "")]
        self.assertEqual(
            model_lanes.assembly(trace),
            ".Ltarget:\nvmulps %ymm0, %ymm1, %ymm1\njne .Ltarget\nretq\n",
        )


class Callgrind(unittest.TestCase):
    def write(self, text):
        f = tempfile.NamedTemporaryFile("w", suffix=".out", delete=False)
        self.addCleanup(os.unlink, f.name)
        f.write(text)
        f.close()
        return f.name

    def test_counts_instructions_and_branches_only_inside_the_function(self):
        # callgrind's format with --dump-instr=yes: "address line count", addresses
        # relative to the line before; a jcnd= line is followed by the jump's own
        # position ("*"), a calls= line by the call's inclusive cost.
        path = self.write(
            "positions: instr line\n"
            "events: Ir\n"
            "fn=(1) main\n"
            "0x100 0 5\n"
            "cfn=(2) phongkit::reference::lanes::shade_all_avx2\n"
            "calls=1 0x200 0\n"
            "0x104 0 18\n"
            "fn=(2)\n"
            "0x200 0 7\n"
            "+4 0 7\n"
            "jcnd=3/7 +8 0\n"
            "* 0\n"
            "+8 0 4\n"
            "fn=(1)\n"
            "0x108 0 2\n"
        )
        counts, branches = model_lanes.parse_callgrind(path)
        self.assertEqual(dict(counts), {0x200: 7, 0x204: 7, 0x20C: 4})
        self.assertEqual(branches, {0x204: (3, 7)})

    def test_totals_by_event(self):
        path = self.write("events: Ir Dr D1mr\nfn=(1) f\n0x10 3 1 0\ntotals: 30 10 2\n")
        self.assertEqual(model_lanes.parse_totals(path), {"Ir": 30, "Dr": 10, "D1mr": 2})

    def test_no_totals_fails(self):
        path = self.write("events: Ir\n")
        with contextlib.redirect_stderr(io.StringIO()), self.assertRaises(SystemExit) as e:
            model_lanes.parse_totals(path)
        self.assertEqual(e.exception.code, 1)


class Mca(unittest.TestCase):
    def test_reads_cycles_bound_resource_and_dependencies(self):
        with open(os.path.join(HERE, "testdata", "mca-znver3-div-chain.txt")) as f:
            got = model_lanes.parse_mca(f.read(), 100)
        # 1107 cycles for 400 instructions; 3.0 cycles of the busiest resource per
        # iteration of 4; the division's chain.
        self.assertAlmostEqual(got["cpi"], 1107 / 400)
        self.assertAlmostEqual(got["bound"], 0.75)
        self.assertEqual(got["busiest"], "Zn3FPP1 0.09%")
        self.assertEqual(got["dependencies"], "67.30%")


class Arguments(unittest.TestCase):
    def main_with(self, *argv):
        old = sys.argv
        sys.argv = ["model-lanes.py", *argv]
        try:
            with contextlib.redirect_stderr(io.StringIO()) as err, self.assertRaises(SystemExit) as e:
                model_lanes.main()
        finally:
            sys.argv = old
        return e.exception.code, err.getvalue()

    def test_bad_arguments_are_one_line_naming_the_argument_exit_2(self):
        for argv, name in [
            (["--fragments", "3"], "--fragments: at least 16, not 3"),
            (["--cache-fragments", "x"], "--cache-fragments: invalid integer value: 'x'"),
            (["--bogus"], "unrecognized arguments: --bogus"),
        ]:
            code, err = self.main_with(*argv)
            self.assertEqual(code, 2, argv)
            self.assertEqual(err.count("\n"), 1, err)
            self.assertIn(name, err)


class Stream(unittest.TestCase):
    def test_a_fragment_streams_its_row_and_colour_once_for_all_its_lights(self):
        # 16 + 3 floats of 4 bytes in 64-byte lines, over 4 lights.
        self.assertEqual(model_lanes.streamed_lines(4), 76 / 64 / 4)


if __name__ == "__main__":
    unittest.main()
