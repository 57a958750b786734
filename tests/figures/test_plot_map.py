#!/usr/bin/env python3
"""CTest check of apps/plot_map.py on synthetic Map files (tests/figures/make_synthetic_map.py).

Usage:  /usr/bin/python3 tests/figures/test_plot_map.py PATH/TO/apps/plot_map.py
Exits 0 when every check passes, 1 on a failure, 77 (CTest SKIP_RETURN_CODE) when h5py or
matplotlib is missing from this interpreter.
"""

import collections
import importlib.util
import os
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True  # importing plot_map must not leave apps/__pycache__
HERE = os.path.dirname(os.path.abspath(__file__))
GENERATOR = os.path.join(HERE, "make_synthetic_map.py")
PLOT = None  # set from argv in __main__


def run(*args, env):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env,
                          timeout=300)


class PlotMapTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        # matplotlib writes its font cache under MPLCONFIGDIR: keep it out of $HOME
        self.env = dict(os.environ, MPLCONFIGDIR=os.path.join(self.dir, "mpl"))

    def tearDown(self):
        self.tmp.cleanup()

    def make_map(self, name, *options):
        path = os.path.join(self.dir, name + ".h5")
        r = run(GENERATOR, path, *options, env=self.env)
        self.assertEqual(r.returncode, 0, r.stderr)
        return path

    def assert_figure(self, map_path):
        prefix = os.path.join(self.dir, os.path.basename(map_path)[:-3] + "_fig")
        r = run(PLOT, map_path, "-o", prefix, env=self.env)
        self.assertEqual(r.returncode, 0, r.stderr)
        for ext, magic in (("png", b"\x89PNG"), ("pdf", b"%PDF")):
            out = f"{prefix}.{ext}"
            self.assertTrue(os.path.isfile(out), out)
            self.assertGreater(os.path.getsize(out), 1000, out)
            with open(out, "rb") as f:
                self.assertEqual(f.read(4), magic, out)
        self.assertEqual([f for f in os.listdir(self.dir) if ".tmp" in f], [])

    def assert_error(self, *args):
        r = run(PLOT, *args, env=self.env)
        self.assertEqual(r.returncode, 1, r.stderr)
        lines = r.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, r.stderr)
        self.assertTrue(lines[0].startswith("error:"), r.stderr)

    def test_circulo_lines(self):
        self.assert_figure(self.make_map("circulo"))

    def test_disks_fixed_length_strings(self):
        self.assert_figure(self.make_map("disks", "--shape", "disk", "--fixed-strings"))

    def test_no_events_no_families(self):
        self.assert_figure(self.make_map("bare", "--no-events", "--no-families"))

    def test_missing_file(self):
        self.assert_error(os.path.join(self.dir, "no_such_map.h5"), "-o",
                          os.path.join(self.dir, "x"))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "x.png")))

    def test_missing_dataset(self):
        import h5py
        path = self.make_map("broken")
        with h5py.File(path, "a") as f:
            del f["P"]
        self.assert_error(path, "-o", os.path.join(self.dir, "broken_fig"))

    def test_contact_types(self):
        """The Python contact finder agrees with `phigamma eval` on the embedded packings."""
        import h5py
        spec = importlib.util.spec_from_file_location("plot_map", PLOT)
        plot_map = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(plot_map)
        # counts printed by `phigamma eval` for the states (commands in make_synthetic_map.py)
        expected = {("circulo", 0): {"end-end": 4, "end-middle": 12},
                    ("circulo", 1): {"end-end": 10, "end-middle": 7},
                    ("disks", 0): {"disk": 11}}
        paths = {"circulo": self.make_map("circulo"),
                 "disks": self.make_map("disks", "--shape", "disk")}
        for (name, k), want in expected.items():
            with h5py.File(paths[name], "r") as f:
                p = plot_map.read_packing(f[f"events/states/{k}/before"])
            got = collections.Counter(kind for kind, _, _ in plot_map.contacts(p))
            self.assertEqual(dict(got), want, (name, k))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        print("usage: test_plot_map.py PATH/TO/plot_map.py", file=sys.stderr)
        sys.exit(2)
    PLOT = os.path.abspath(sys.argv.pop(1))
    missing = [m for m in ("h5py", "matplotlib", "numpy") if importlib.util.find_spec(m) is None]
    if missing:
        print(f"skipped: no module {', '.join(missing)} in {sys.executable} "
              "(use /usr/bin/python3 with python3-h5py and python3-matplotlib)")
        sys.exit(77)
    result = unittest.main(exit=False, verbosity=2).result
    sys.exit(0 if result.wasSuccessful() else 1)
