"""In a real kernel (nbclient): ``.plot()`` of each result shows interactive widgets, and a
dashboard's ``wait()`` returns with the newest result on its panels instead of timing out."""

import nbformat
from helpers import execute_notebook

CELLS = [
    """import gearlab
from gearlab import Scenario, presets
from gearlab.acoustics import sound_pressure_levels
pair, op = presets.study_pair(), presets.study_operating()
r = gearlab.simulate(pair, op, duration=0.05)
w = gearlab.simulate(presets.unity_pair(), presets.unity_operating(), presets.noise_scenario(), duration=0.05)""",
    "r.plot()",
    "gearlab.psd(r, 'pinion_y').plot()",
    "sound_pressure_levels(w).plot()",
    "r.mesh.plot()",
    "gearlab.speed_sweep(pair, op.torque, [1000, 2000], duration=0.02, workers=1).plot()",
    "gearlab.monte_carlo(pair, op, Scenario(random_error=True), n=2, duration=0.02, workers=1).plot()",
    """from gearlab.ui import Dashboard
d = Dashboard(duration=0.02)
d.set(torque=1234.0)
assert d.wait(60), 'wait() timed out in a kernel'
assert d.response.operating.torque == 1234.0
print('waited', d.trace_panel.mark('pinion').y.shape)""",
]


def test_plots_are_widgets_and_wait_works_in_a_kernel():
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in CELLS])
    execute_notebook(nb, 180)
    errors = [o for c in nb.cells for o in c.outputs if o.output_type == "error"]
    assert not errors, errors[0].evalue if errors else ""
    for cell in nb.cells[1:7]:
        data = [o.get("data", {}) for o in cell.outputs if o.output_type in ("display_data", "execute_result")]
        assert any("application/vnd.jupyter.widget-view+json" in d for d in data), cell.source
    assert "waited" in "".join(o.get("text", "") for o in nb.cells[7].outputs)
