# Models: load / save / evaluate against `t3tune eval`, the regressor identity, and bad arrays.
import json

import numpy as np
import pytest
import t3tune

from conftest import DATA_DIR, cli_error_line, read_csv_columns

MODELS = ["valid_t3.json", "valid_t1.json"]


def grid_points(model, n=400, seed=3):
    # Points beyond the centres' range on both sides too (they are clamped).
    rng = np.random.default_rng(seed)
    d = model.to_dict()
    lo = np.array([min(i["centres"]) for i in d["inputs"]]) - 0.5
    hi = np.array([max(i["centres"]) for i in d["inputs"]]) + 0.5
    return lo + (hi - lo) * rng.random((n, model.num_inputs))


@pytest.mark.parametrize("name", MODELS)
def test_evaluate_equals_cli_eval(name, cli, tmp_path):
    model = t3tune.Model.load(DATA_DIR / "models" / name)
    x = grid_points(model)
    with open(tmp_path / "points.csv", "w") as f:
        f.write(",".join(model.input_names) + "\n")
        for row in x:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    cli("eval", "--model", DATA_DIR / "models" / name, "--points", "points.csv", "--out", "values.csv")
    y_cli = read_csv_columns(tmp_path / "values.csv")["y"]
    y = model.evaluate(x)
    assert y.shape == (len(x),) and y.dtype == np.float64
    np.testing.assert_array_equal(y, y_cli)  # the same evaluator: the same bits
    # One point at a time gives the same numbers as the batch (the batch has its own workspace).
    np.testing.assert_array_equal([model.evaluate(row) for row in x[:50]], y[:50])
    assert t3tune.evaluate(model, list(x[0])) == y[0]


@pytest.mark.parametrize("name", MODELS)
def test_regressor_reproduces_y(name):
    model = t3tune.Model.load(DATA_DIR / "models" / name)
    d = model.to_dict()
    wbar, wlow = np.array(d["rules"]["upper"]), np.array(d["rules"]["lower"])
    x = grid_points(model, n=200)
    y, xi_u, xi_l = model.evaluate(x, regressor=True)
    assert xi_u.shape == (200, model.num_rules) and xi_l.shape == (200, model.num_rules)
    np.testing.assert_allclose(xi_u @ wbar + xi_l @ wlow, y, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(y, model.evaluate(x))
    y0, u0, l0 = model.evaluate(x[7], regressor=True)
    assert y0 == y[7] and u0.shape == (model.num_rules,)
    np.testing.assert_array_equal(u0, xi_u[7])
    np.testing.assert_array_equal(l0, xi_l[7])


def test_save_round_trips_bytes(tmp_path):
    src = DATA_DIR / "models" / "valid_t3.json"
    model = t3tune.Model.load(src)
    model.save(tmp_path / "a.json")
    again = t3tune.load_model(tmp_path / "a.json")
    t3tune.save_model(again, str(tmp_path / "b.json"))
    assert (tmp_path / "a.json").read_bytes() == (tmp_path / "b.json").read_bytes()
    assert again.to_dict() == model.to_dict()
    assert t3tune.Model.from_dict(json.loads((tmp_path / "a.json").read_text())).to_dict() == model.to_dict()


def test_non_contiguous_arrays_work():
    model = t3tune.Model.load(DATA_DIR / "models" / "valid_t3.json")
    x = grid_points(model, n=300)
    expected = model.evaluate(np.ascontiguousarray(x))
    wide = np.zeros((300, 2 * model.num_inputs))
    wide[:, ::2] = x
    strided = wide[:, ::2]  # columns 16 bytes apart
    assert not strided.flags.c_contiguous
    np.testing.assert_array_equal(model.evaluate(strided), expected)
    np.testing.assert_array_equal(model.evaluate(np.asfortranarray(x)), expected)
    np.testing.assert_array_equal(model.evaluate(x[::-1]), expected[::-1])  # negative row stride
    np.testing.assert_array_equal(model.evaluate(x[::3]), expected[::3])


@pytest.mark.parametrize(
    "bad, message",
    [
        (np.zeros((5, 3)), "evaluate: x: expected 2 columns (one per model input), got 3"),
        (np.zeros((2, 2, 2)), "evaluate: x: expected a 2-D array (points, 2), got 3 dimensions"),
        (np.zeros(3), "evaluate: x has 3 values; the model has 2 inputs (e1, e3)"),
        (np.float64(1.0), "evaluate: x is a scalar; expected 2 values (e1, e3) or an (n, 2) array"),
        (np.zeros((4, 2), dtype=np.float32), "evaluate: x: expected dtype float64, got float32"),
        (np.zeros((4, 2), dtype=np.int64), "evaluate: x: expected dtype float64, got int64"),
        (np.array([[0.0, 0.0], [0.1, np.nan]]), "evaluate: x: [1, 1] is NaN"),
        ([0.0, float("nan")], "evaluate: x: [1] is NaN"),
        (["a", "b"], "evaluate: x: cannot read a value of type list as float64 numbers"),
    ],
)
def test_bad_arrays_raise_input_error(bad, message):
    model = t3tune.Model.load(DATA_DIR / "models" / "valid_t3.json")
    assert model.input_names == ["e1", "e3"]
    with pytest.raises(t3tune.InputError) as e:
        model.evaluate(bad)
    assert str(e.value).startswith(message)
    assert isinstance(e.value, ValueError)


def test_bad_model_file_has_the_cli_message(cli):
    path = DATA_DIR / "models" / "lower_above_upper.json"
    with pytest.raises(t3tune.InputError) as e:
        t3tune.Model.load(path)
    p = cli("eval", "--model", path, "--points", DATA_DIR / "logs" / "valid_small.csv", expect=2)
    assert str(e.value) == cli_error_line(p)
    with pytest.raises(t3tune.InputError, match="model: type"):
        t3tune.Model.from_dict({"format": "t3fls/1", "type": "t4"})


def test_batches_from_several_threads_share_one_model():
    # The batch path releases the GIL and uses its own workspace: concurrent calls on one model must not race.
    from concurrent.futures import ThreadPoolExecutor

    model = t3tune.Model.load(DATA_DIR / "models" / "valid_t3.json")
    chunks = [grid_points(model, n=50_000, seed=s) for s in range(4)]
    expected = [model.evaluate(c) for c in chunks]
    with ThreadPoolExecutor(max_workers=4) as pool:
        got = list(pool.map(model.evaluate, chunks * 3))
    for k, y in enumerate(got):
        np.testing.assert_array_equal(y, expected[k % 4])
