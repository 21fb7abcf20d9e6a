"""Loaders refuse what is not theirs with a clear message (found by the attack on the served
pages): truncated or corrupt NPZ files, zip bombs, wrong arrays, devices, BOMs, long fields."""

import io
import json
import zipfile

import numpy as np
import pytest

from gearlab import io as gio
from gearlab import load_stiffness_csv, load_te_csv, presets, save_stiffness_csv, simulate

PAIR, OP = presets.unity_pair(), presets.unity_operating()


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    path = tmp_path_factory.mktemp("r") / "r.npz"
    simulate(PAIR, OP, duration=0.005).save(path)
    return path


def test_a_truncated_file_is_not_a_response(saved, tmp_path):
    cut = tmp_path / "cut.npz"
    cut.write_bytes(saved.read_bytes()[:-200])
    with pytest.raises(ValueError, match="is not a gearlab response file"):
        gio.load_response(cut)


def test_a_file_that_would_expand_too_far_is_refused_before_it_is_read(saved, monkeypatch):
    monkeypatch.setattr(gio, "MAX_RESPONSE_BYTES", 1000)
    with pytest.raises(ValueError, match="would expand to"):
        gio.load_response(saved)


def _rewrite(saved, tmp_path, change):
    with np.load(saved) as z:
        data = {k: z[k] for k in z.files}
    change(data)
    out = tmp_path / "changed.npz"
    np.savez(out, **data)
    return out


def test_wrong_arrays_or_a_wrong_step_are_refused(saved, tmp_path):
    def bad_dt(data):
        config = json.loads(str(data["config"]))
        config["dt"] = "abc"
        data["config"] = np.array(json.dumps(config))
    with pytest.raises(ValueError, match="its step dt = 'abc' is not a positive number"):
        gio.load_response(_rewrite(saved, tmp_path, bad_dt))
    with pytest.raises(ValueError, match="dte is not"):
        gio.load_response(_rewrite(saved, tmp_path, lambda d: d.update(dte=d["dte"][:-1])))
    with pytest.raises(ValueError, match="mesh_force is not"):
        gio.load_response(_rewrite(saved, tmp_path, lambda d: d.update(mesh_force=d["mesh_force"] * np.nan)))
    assert gio.load_response(saved).dt > 0                              # and the good file still loads


def test_a_table_with_a_bom_is_read(tmp_path):
    path = tmp_path / "k.csv"
    save_stiffness_csv(path, PAIR, 50)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    assert load_stiffness_csv(path, PAIR).coefficients.size


def test_a_device_or_a_huge_field_is_refused_quickly(tmp_path):
    with pytest.raises(ValueError, match="larger than 50 MB"):
        load_stiffness_csv("/dev/zero", PAIR)
    with pytest.raises(ValueError, match="not a CSV table|is not numeric"):
        load_stiffness_csv(io.StringIO("phase,stiffness_N_per_m\n\"" + "1" * 200_000 + "\n"), PAIR)


def test_a_text_stream_error_names_the_upload():
    with pytest.raises(ValueError, match="transmission error file") as err:
        load_te_csv(io.StringIO("position,te_m\n0,1\n0.5,2\n0.4,1\n0.9,0\n"))
    assert "TypeError" not in str(err.value)


def test_a_zip_that_is_not_an_npz(tmp_path):
    path = tmp_path / "not.npz"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("hello.txt", "hello")
    with pytest.raises(ValueError, match="is not a gearlab response file"):
        gio.load_response(path)
