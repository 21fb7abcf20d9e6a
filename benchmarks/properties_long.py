"""The property-based suite at length: 500 examples per test instead of the default suite's 30.

Run: ``.venv/bin/python benchmarks/properties_long.py`` (or ``make properties-long``). Prints
pytest's summary and the wall time; a failure prints hypothesis's smallest falsifying example.
"""

import os
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]

if __name__ == "__main__":
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           "tests/unit/test_properties.py"], cwd=ROOT,
                          env={**os.environ, "HYPOTHESIS_PROFILE": "long"}, capture_output=True, text=True)
    lines = proc.stdout.strip().splitlines()
    print("\n".join(lines if proc.returncode else lines[-1:]))
    print(f"property suite, 500 examples per test: {time.perf_counter() - t0:.1f} s, exit {proc.returncode}")
    sys.exit(proc.returncode)
