# identify: from a file, a dict of columns or an array, against `t3tune identify`.
import json

import numpy as np
import pytest
import t3tune

from conftest import DATA_DIR, DATASETS_DIR, cli_error_line, ctrl_c_after, read_csv_columns

LOG = DATASETS_DIR / "case_study_var0.1.csv"
# A few iterations of the documented case-study settings (one thread: Ceres' result is then deterministic).
CLI_OPTIONS = ["--type", "t2", "--inputs", "z1,z2,z3,t", "--mfs", "2,3,2,4", "--interaction", "1e-2",
               "--shape-prior", "1e-2", "--upper-width", "1.0", "--lower-width", "0.6", "--max-iterations", "3",
               "--threads", "1"]
PY_OPTIONS = dict(type="t2", inputs=["z1", "z2", "z3", "t"], mfs=[2, 3, 2, 4], interaction=1e-2, shape_prior=1e-2,
                  upper_width=1.0, lower_width=0.6, max_iterations=3, threads=1)


@pytest.fixture
def cli_model(cli, tmp_path):
    cli("identify", "--data", LOG, "--out", "cli.json", *CLI_OPTIONS)
    return tmp_path / "cli.json"


def test_identify_from_file_writes_the_cli_bytes(cli_model, tmp_path):
    model, report = t3tune.identify(LOG, out=tmp_path / "py.json", **PY_OPTIONS)
    assert (tmp_path / "py.json").read_bytes() == cli_model.read_bytes()
    cli_report = json.loads((tmp_path / "cli.json.report.json").read_text())
    py_report = json.loads((tmp_path / "py.json.report.json").read_text())
    for key in ["rmse", "initial_guess_rmse", "samples", "num_parameters", "options"]:
        assert py_report[key] == cli_report[key] == report[key]
    assert model.type == "t2" and model.input_names == ["z1", "z2", "z3", "t"]
    assert model.num_rules == 2 * 3 * 2 * 4


def test_identify_from_columns_and_array_equals_file(cli_model):
    expected = t3tune.Model.load(cli_model).to_dict()
    columns = read_csv_columns(LOG)
    model, _ = t3tune.identify(columns, **PY_OPTIONS)
    assert model.to_dict() == expected
    names = list(columns)
    array = np.column_stack([columns[n] for n in names])
    model2, report = t3tune.identify(array, names, **PY_OPTIONS)
    assert model2.to_dict() == expected
    assert report["model"] == ""


def test_bad_data_raise_input_error():
    columns = read_csv_columns(DATA_DIR / "logs" / "valid_small.csv")
    bad = dict(columns)
    bad["z2"] = bad["z2"].copy()
    bad["z2"][4] = np.nan
    with pytest.raises(t3tune.InputError, match=r"^data: column 'z2': row 5 is nan \(finite numbers only\)$"):
        t3tune.identify(bad)
    short = {k: v for k, v in columns.items() if k != "u2"}
    with pytest.raises(t3tune.InputError, match=r"^data:0: missing column 'u2' \(have: t, z1, z2, z3, u1\)$"):
        t3tune.identify(short)
    ragged = dict(columns, u2=columns["u2"][:-1])
    with pytest.raises(t3tune.InputError, match="column 'u2' has 23 rows; column 't' has 24"):
        t3tune.identify(ragged)
    backwards = dict(columns, t=columns["t"][::-1].copy())
    with pytest.raises(t3tune.InputError, match=r"^data:2: column 't': time .* is not greater than"):
        t3tune.identify(backwards)
    with pytest.raises(t3tune.InputError, match="expected dtype float64, got int64"):
        t3tune.identify(dict(columns, t=np.arange(24)))
    with pytest.raises(t3tune.InputError, match="needs columns="):
        t3tune.identify(np.zeros((24, 6)))


def test_bad_options_have_the_cli_message(cli):
    p = cli("identify", "--data", LOG, "--out", "m.json", "--type", "t4", expect=2)
    with pytest.raises(t3tune.InputError) as e:
        t3tune.identify(LOG, type="t4")
    assert str(e.value) == cli_error_line(p)
    p = cli("identify", "--data", DATA_DIR / "logs" / "time_repeated.csv", "--out", "m.json", expect=2)
    with pytest.raises(t3tune.InputError) as e:
        t3tune.identify(DATA_DIR / "logs" / "time_repeated.csv")
    assert str(e.value) == cli_error_line(p)


def test_ctrl_c_stops_an_identification_and_writes_nothing(tmp_path):
    # Nested T3 by output error on the case-study log: minutes of fitting, so the signal lands inside it.
    with ctrl_c_after(0.5), pytest.raises(KeyboardInterrupt, match="^identify: interrupted by Ctrl-C; nothing written$"):
        t3tune.identify(LOG, type="t3", method="output", max_iterations=1000, threads=1, out=tmp_path / "m.json")
    assert not (tmp_path / "m.json").exists() and not (tmp_path / "m.json.report.json").exists()


def drop_seconds(value):
    """The report without its times (the only entries that differ between two runs)."""
    if isinstance(value, dict):
        return {k: drop_seconds(v) for k, v in value.items() if k != "seconds" and not k.endswith("_seconds")}
    if isinstance(value, list):
        return [drop_seconds(v) for v in value]
    return value


def test_identify_select_writes_the_cli_bytes(cli, tmp_path):
    cli("identify", "--data", LOG, "--out", "cli.json", "--select", "--select-types", "t1,t2", "--select-mfs", "2",
        "--select-regularisations", "1e-8,1e-2", "--folds", "3", "--seed", "4", "--max-iterations", "3",
        "--threads", "1")
    model, report = t3tune.identify(LOG, select=True, select_types=["t1", "t2"], select_mfs=[2],
                                    select_regularisations=[1e-8, 1e-2], folds=3, seed=4, max_iterations=3,
                                    threads=1, out=tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    # The candidate tables, but for their last column (seconds).
    cli_table, py_table = [[l.rsplit(",", 1)[0] for l in (tmp_path / n).read_text().splitlines()]
                           for n in ("cli.json.candidates.csv", "py.json.candidates.csv")]
    assert cli_table[0].startswith("type,") and (tmp_path / "cli.json.candidates.csv").read_text().splitlines()[
        0].endswith(",seconds")
    assert py_table == cli_table and len(cli_table) == 1 + 4  # 2 types x 2 regularisations
    cli_report = json.loads((tmp_path / "cli.json.report.json").read_text())
    py_report = json.loads((tmp_path / "py.json.report.json").read_text())
    for r in (cli_report, py_report, report):
        r.pop("model"), r.pop("table")
    assert drop_seconds(py_report) == drop_seconds(cli_report) == drop_seconds(report)
    assert model.to_dict() == t3tune.Model.load(tmp_path / "cli.json").to_dict()


def test_identify_bootstrap_writes_the_cli_bytes(cli, tmp_path):
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    cli("identify", "--data", LOG, "--out", "cli/ens.json", "--type", "t1", "--mfs", "2", "--bootstrap", "2",
        "--bootstrap-seed", "7", "--max-iterations", "3", "--threads", "1")
    models, info = t3tune.identify(LOG, type="t1", mfs=[2], bootstrap=2, bootstrap_seed=7, max_iterations=3,
                                   threads=1, out=tmp_path / "py" / "ens.json")
    written = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert written == sorted(p.name for p in (tmp_path / "py").iterdir()) and len(written) == 3  # index + 2
    for name in written:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert len(models) == 2 and info["seed"] == 7 and len(info["drawn_blocks"]) == 2
    assert all(len(d) == info["num_blocks"] for d in info["drawn_blocks"])
    with pytest.raises(t3tune.InputError, match="^bootstrap: bootstrap count = 0; must be >= 1$"):
        t3tune.identify(LOG, bootstrap=0)
    with pytest.raises(t3tune.InputError, match="^bootstrap and select:"):
        t3tune.identify(LOG, bootstrap=2, select=True)


def test_unicycle_frame_reads_the_log_as_the_cli_does(cli):
    # The chained-form log has no pose columns: the conversion refuses it, with the command line's message,
    # whether the log comes as the path or as columns (then named "data").
    p = cli("identify", "--data", LOG, "--out", "m.json", "--frame", "unicycle", expect=2)
    with pytest.raises(t3tune.InputError) as e:
        t3tune.identify(LOG, frame="unicycle")
    assert str(e.value) == cli_error_line(p)
    with pytest.raises(t3tune.InputError) as e:
        t3tune.identify(read_csv_columns(LOG), frame="unicycle")
    assert str(e.value) == cli_error_line(p).replace(str(LOG), "data")
