"""Loaders refuse what is not theirs with a clear message (found by the attack on the served
pages): truncated or corrupt NPZ files, zip bombs, wrong arrays, devices, BOMs, long fields."""

import io
import json
import zipfile

import numpy as np
import pytest

from gearlab import io as gio
import gearlab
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


def _npy(shape, body: bytes, descr: str = "<f8") -> bytes:
    """An .npy file whose header claims ``shape`` whatever ``body`` holds."""
    import struct
    header = "{'descr': '%s', 'fortran_order': False, 'shape': %r, }" % (descr, shape)
    header += " " * ((64 - (11 + len(header)) % 64) % 64) + "\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode() + body


def test_an_array_header_claiming_more_than_the_file_holds_is_refused_before_allocating(saved, tmp_path):
    """A header may claim 2**40 floats (8 TiB) over 64 bytes: refused naming the array, the
    claim and what the file holds, not a MemoryError; a header that is not one is refused too."""
    with np.load(saved) as z:
        data = {k: z[k] for k in z.files}
    for name, member in (("huge", _npy((2 ** 40,), b"\0" * 64)), ("garbled", b"\x93NUMPY\x01\x00\xff\xff" + b"{" * 500)):
        path = tmp_path / f"{name}.npz"
        with zipfile.ZipFile(path, "w") as archive:
            for key, value in data.items():
                buf = io.BytesIO()
                np.save(buf, value)
                archive.writestr(f"{key}.npy", member if key == "t" else buf.getvalue())
        with pytest.raises(ValueError) as err:
            gio.load_response(path)
        message = str(err.value)
        assert "is not a gearlab response file" in message and "'t'" in message and "\n" not in message
        if name == "huge":
            assert "claims shape (1099511627776,) of float64" in message and "holds 64 bytes" in message


def test_a_response_whose_configuration_lacks_a_table_names_it(saved, tmp_path):
    def drop_operating(data):
        config = json.loads(str(data["config"]))
        del config["operating"]
        data["config"] = np.array(json.dumps(config))
    with pytest.raises(ValueError, match=r"not a gearlab response file \(incomplete: the table \[operating\] is missing\)"):
        gio.load_response(_rewrite(saved, tmp_path, drop_operating))


@pytest.fixture(scope="module")
def config_text(tmp_path_factory):
    from gearlab.config import RunConfig, save_config
    path = tmp_path_factory.mktemp("c") / "run.toml"
    save_config(path, RunConfig(PAIR, OP, gearlab.Scenario()))
    return path.read_text()


@pytest.mark.parametrize("change,words", [
    (lambda t: "a = " + "[" * 5000 + "]" * 5000 + "\n", "nested too deeply"),
    (lambda t: t.replace("speed_rpm = 4000.0", "speed_rpm = nan"), "Operating.speed_rpm = nan rpm is out of range"),
    (lambda t: t.replace("mass = ", "mass = -", 1), "Gear.mass = -"),
    (lambda t: t.replace("[pair.gear]", "[pair.gear]\nwheels = 3"), "[pair.gear] has unknown keys ['wheels']"),
    (lambda t: t.replace("[operating]", "[operating]\nspeed = 3"), "[operating] has unknown keys ['speed']"),
    (lambda t: t.replace("seed = 0", "seed = inf"), "Scenario.seed must be an integer, got inf"),
    (lambda t: t[:t.index("[scenario]")], "the table [scenario] is missing"),
    (lambda t: "pair = 3\n" + t[t.index("[operating]"):], "[pair] must be a table, got int 3"),
    (lambda t: t.replace("[run]", "[run]\nsteps = 3"), "unknown [run] keys ['steps']"),
    (lambda t: t + "x" * 1_000_001, "larger than 1000 kB"),
])
def test_a_bad_configuration_is_refused_naming_what_is_wrong(tmp_path, config_text, change, words):
    from gearlab.config import load_config
    path = tmp_path / "bad.toml"
    path.write_text(change(config_text))
    with pytest.raises(ValueError) as err:
        load_config(path)
    assert str(err.value).startswith(f"configuration {str(path)!r}: ") and words in str(err.value)


def test_the_configuration_it_writes_loads(tmp_path, config_text):
    from gearlab.config import load_config
    path = tmp_path / "good.toml"
    path.write_text(config_text)
    assert load_config(path).operating == OP


def test_the_upload_takes_a_table_and_refuses_a_file_past_its_limit_saying_how_large_it_may_be(tmp_path):
    """The dashboards' upload: a file the page refused (past the limit, so never sent: past
    10 MiB the server drops the websocket) and a file that arrives too large anyway are each
    said beside the button with the limit; a table is taken into the dashboard."""
    from gearlab.ui import Dashboard
    from gearlab.ui.upload import MAX_UPLOAD_BYTES

    dash = Dashboard(preset="unity", duration=0.02, background=False)
    upload = dash.upload
    upload._handle_custom_msg({"refused": "big.csv", "size": 12_582_912}, [])
    assert upload.refusal == "big.csv is 12.6 MB; a file here may be at most 2 MB" and dash._custom is None
    upload._handle_custom_msg({"name": "crafted.csv"}, [memoryview(b"1" * (MAX_UPLOAD_BYTES + 1))])
    assert upload.refusal == "crafted.csv is 2.0 MB; a file here may be at most 2 MB" and dash._custom is None
    upload._handle_custom_msg({"name": "empty.csv"}, [])
    assert upload.refusal == "empty.csv did not arrive"
    path = tmp_path / "k.csv"
    save_stiffness_csv(path, PAIR, 50)
    upload._handle_custom_msg({"name": "k.csv", "size": path.stat().st_size}, [memoryview(path.read_bytes())])
    assert upload.refusal == "" and dash._custom == path.read_bytes()
    assert dash.settings.stiffness == "custom file" and "custom file stiffness" in dash.message.value
    dash.close()
