# simulate: from a file, a dict or YAML text, against `t3tune simulate`.
import json
import time

import numpy as np
import pytest
import t3tune

from conftest import DATA_DIR, cli_error_line, ctrl_c_after, read_csv_columns

CONFIG = DATA_DIR / "configs" / "short.yaml"
# The same content as short.yaml, as a dict.
CONFIG_DICT = {
    "scenario": {"t_final": 1.0, "process_noise": {"variance": 0.01, "seed": 11},
                 "measurement_noise": {"variance": 0.001, "seed": 12}},
    "controller": {"preset": "default", "gains": {"mu": 500}},
}


def same_files(a, b, names=("trajectory.csv", "summary.json")):
    for n in names:
        assert (a / n).read_bytes() == (b / n).read_bytes(), n


def test_simulate_file_equals_cli(cli, tmp_path):
    cli("simulate", "--config", CONFIG, "--out", "cli")
    result = t3tune.simulate(CONFIG, out_dir=tmp_path / "py")
    same_files(tmp_path / "cli", tmp_path / "py")
    columns = read_csv_columns(tmp_path / "cli" / "trajectory.csv")
    assert list(result["trajectory"]) == list(columns)
    for name, values in columns.items():
        np.testing.assert_array_equal(result["trajectory"][name], values)
    assert result["summary"] == json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert result["trajectory"]["t"][-1] == 1.0 and result["summary"]["status"] == "ok"


def test_simulate_dict_and_text_equal_the_file(cli, tmp_path):
    # JSON is YAML: the CLI reads the dict's JSON text as a config file.
    (tmp_path / "from_dict.yaml").write_text(json.dumps(CONFIG_DICT))
    cli("simulate", "--config", "from_dict.yaml", "--preset", "paper", "--out", "cli")
    t3tune.simulate(CONFIG_DICT, preset="paper", out_dir=tmp_path / "py")
    same_files(tmp_path / "cli", tmp_path / "py")
    from_text = t3tune.simulate(CONFIG.read_text())
    from_file = t3tune.simulate(str(CONFIG))
    from_dict = t3tune.simulate(CONFIG_DICT)
    for name in from_file["trajectory"]:
        np.testing.assert_array_equal(from_text["trajectory"][name], from_file["trajectory"][name])
        np.testing.assert_array_equal(from_dict["trajectory"][name], from_file["trajectory"][name])


def test_simulate_params_dict_equals_cli_params_file(cli, tmp_path):
    (tmp_path / "gains.json").write_text(json.dumps({"gains": {"eta": 0.2, "mu": 300}}))
    cli("simulate", "--config", CONFIG, "--params", "gains.json", "--out", "cli")
    t3tune.simulate(CONFIG, params={"gains": {"eta": 0.2, "mu": 300}}, out_dir=tmp_path / "py")
    same_files(tmp_path / "cli", tmp_path / "py")
    t3tune.simulate(CONFIG, params=tmp_path / "gains.json", out_dir=tmp_path / "py2")
    same_files(tmp_path / "cli", tmp_path / "py2")


def test_simulate_bad_config_has_the_cli_message(cli, tmp_path):
    for name in ["bad_unknown_key.yaml", "bad_type.yaml", "bad_gain_range.yaml"]:
        p = cli("simulate", "--config", DATA_DIR / "configs" / name, "--out", "x", expect=2)
        with pytest.raises(t3tune.InputError) as e:
            t3tune.simulate(DATA_DIR / "configs" / name)
        assert str(e.value) == cli_error_line(p)
    with pytest.raises(t3tune.InputError, match=r"^config: scenario.t_final: nan is not allowed"):
        t3tune.simulate({"scenario": {"t_final": float("nan")}})
    with pytest.raises(t3tune.InputError, match=r"^config: scenario.t_finale: unknown key"):
        t3tune.simulate({"scenario": {"t_finale": 1.0}})
    with pytest.raises(t3tune.InputError, match="preset: 'fast' is not one of default, paper, hold_manifold"):
        t3tune.simulate(preset="fast")


def test_ctrl_c_stops_a_simulation_and_writes_nothing(tmp_path):
    # 200 s of the case study at 1 000 RK4 steps per control period: far longer than the 0.5 s to the signal.
    long_run = {"scenario": {"t_final": 200.0, "dt": 1e-6}}
    start = time.monotonic()
    with ctrl_c_after(0.5), pytest.raises(KeyboardInterrupt, match="^simulate: interrupted by Ctrl-C; nothing written$"):
        t3tune.simulate(long_run, out_dir=tmp_path / "run")
    assert time.monotonic() - start < 60
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("kind", ["expression", "model"])
def test_simulate_expression_and_model_plants_equal_cli(cli, tmp_path, kind):
    if kind == "expression":
        plant = {"kind": "expression", "F": "sin(z1) + 0.5 * z2^2 - 0.3 * z1 * z2", "d": "0.1 * cos(t)"}
    else:  # a T1 model of F + d identified from the committed log (plant frame: inputs z1, z2, z3)
        model, _ = t3tune.identify(DATA_DIR.parent.parent / "datasets" / "case_study_var0.1.csv", max_iterations=3,
                                   threads=1)
        model.save(tmp_path / "plant.json")
        plant = {"kind": "model", "file": str(tmp_path / "plant.json")}
    config = {"scenario": {"t_final": 1.0, "plant": plant}}
    (tmp_path / "c.yaml").write_text(json.dumps(config))
    cli("simulate", "--config", "c.yaml", "--out", "cli")
    result = t3tune.simulate(config, out_dir=tmp_path / "py")
    same_files(tmp_path / "cli", tmp_path / "py")
    assert result["summary"]["status"] == "ok" and result["trajectory"]["t"][-1] == 1.0
    assert (result["summary"]["model_extrapolation"] is None) == (kind == "expression")
