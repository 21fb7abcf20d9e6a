"""Regression: thousands of mesh periods into a run the sub-step search must still advance.

The seed pair at 10000 rpm for 1.1 s is some 6000 mesh periods; there, a phase nudge of
1e-12 fell below the rounding of t / T_m and the kernel stepped by zero forever.
"""

import subprocess
import sys

CODE = """
import gearlab
from gearlab import presets
r = gearlab.simulate(presets.study_pair(), gearlab.Operating(10000.0, 0.0), duration=1.1)
print(r.t[-1] * r.mesh_frequency)
"""


def test_a_long_high_speed_run_finishes():
    out = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert float(out.stdout) > 6000
