# tune: against `t3tune tune`, the progress callback, and Ctrl-C keeping the best so far.
import json
import os
import signal

import numpy as np
import pytest
import t3tune

from conftest import DATA_DIR, cli_error_line, read_csv_columns

SHORT_SPEC = DATA_DIR / "specs" / "short.yaml"
BUDGET = 8


def test_tune_writes_the_cli_bytes(cli, tmp_path):
    cli("tune", "--spec", SHORT_SPEC, "--out", "cli", "--threads", "2", "--max-evaluations", BUDGET, "--quiet")
    events = []
    result = t3tune.tune(SHORT_SPEC, out_dir=tmp_path / "py", threads=1, max_evaluations=BUDGET, progress=events.append)
    for name in ["tuned.json", "history.csv"]:  # neither depends on the thread count (summary.json has times)
        assert (tmp_path / "cli" / name).read_bytes() == (tmp_path / "py" / name).read_bytes(), name
    tuned = json.loads((tmp_path / "cli" / "tuned.json").read_text())
    assert result["tuned"] == tuned and result["gains"] == tuned["gains"]
    history = read_csv_columns(tmp_path / "cli" / "history.csv")
    for name, values in history.items():
        np.testing.assert_array_equal(result["history"][name], values)
    assert result["termination"] in ("max_evaluations", "converged") and not result["interrupted"]
    assert result["best_cost"] == history["cost"].min() and result["initial_cost"] == history["cost"][0]
    # One event per evaluation (the initial one included), in order, with the running minimum.
    assert [e["evaluations"] for e in events] == list(range(1, result["evaluations"] + 1))
    assert all(e["budget"] == BUDGET + 1 for e in events)
    np.testing.assert_array_equal([e["best_cost"] for e in events], np.minimum.accumulate([e["cost"] for e in events]))
    assert events[-1]["best_cost"] == result["best_cost"]


def test_tune_spec_dict_equals_the_file(tmp_path):
    spec = {
        "variables": [{"name": "l11", "lower": 0.05, "upper": 5.0}, {"name": "eta", "lower": 0.001, "upper": 1.0}],
        "objective": {"w_rmse": 1.0, "w_energy": 0.03},
        "scenarios": {"base": {"t_final": 1.0}, "vary": {"initial_error": [[1, 0, 1], [-1, 0.5, 0.5]]}},
        "algorithm": "BOBYQA", "seed": 2, "budget": {"max_evaluations": 5},
    }
    (tmp_path / "spec.yaml").write_text(json.dumps(spec))
    a = t3tune.tune(spec, threads=1)
    b = t3tune.tune(tmp_path / "spec.yaml", threads=2)
    assert a["gains"] == b["gains"] and a["best_cost"] == b["best_cost"]
    np.testing.assert_array_equal(a["history"]["cost"], b["history"]["cost"])


def test_ctrl_c_stops_and_returns_the_best_so_far(tmp_path):
    calls = []

    def progress(info):
        calls.append(info)
        if len(calls) == 1:
            os.kill(os.getpid(), signal.SIGINT)  # as Ctrl-C in a terminal

    result = t3tune.tune(SHORT_SPEC, out_dir=tmp_path / "run", threads=2, max_evaluations=40, progress=progress)
    assert result["termination"] == "interrupted" and result["interrupted"]
    cost = result["history"]["cost"]
    assert 1 <= result["evaluations"] < 41 and len(cost) == result["evaluations"]
    assert result["best_cost"] == cost.min()
    best_row = int(np.argmin(cost))
    for name, value in result["gains"].items():
        assert result["history"][name][best_row] == value
    # The best so far is written, and the checkpoint lets a resumed run finish the budget.
    assert json.loads((tmp_path / "run" / "tuned.json").read_text())["gains"] == result["gains"]
    resumed = t3tune.tune(SHORT_SPEC, out_dir=tmp_path / "run", threads=2, max_evaluations=40, resume=True)
    full = t3tune.tune(SHORT_SPEC, threads=2, max_evaluations=40)
    assert resumed["gains"] == full["gains"] and resumed["best_cost"] == full["best_cost"]


def test_callback_errors_stop_the_tuning_and_propagate():
    def progress(info):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        t3tune.tune(SHORT_SPEC, threads=1, max_evaluations=BUDGET, progress=progress)


def test_bad_spec_has_the_cli_message(cli):
    p = cli("tune", "--spec", DATA_DIR / "specs" / "bad_algorithm.yaml", "--out", "x", expect=2)
    with pytest.raises(t3tune.InputError) as e:
        t3tune.tune(DATA_DIR / "specs" / "bad_algorithm.yaml")
    assert str(e.value) == cli_error_line(p)
    with pytest.raises(t3tune.InputError, match="variables"):
        t3tune.tune({"variables": [{"name": "etta"}]})
