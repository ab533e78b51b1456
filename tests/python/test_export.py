# export: against `t3tune export`.
import pytest
import t3tune

from conftest import DATA_DIR, cli_error_line

PARAMS = DATA_DIR / "params" / "default_preset_v1.json"


@pytest.mark.parametrize("extra", [[], ["--precision", "float", "--header-only"]])
def test_export_writes_the_cli_bytes(cli, tmp_path, extra):
    cli("export", "--params", PARAMS, "--out", "cli", "--name", "robot", *extra)
    written = t3tune.export(PARAMS, out_dir=tmp_path / "py", name="robot", precision="float" if extra else "double",
                            header_only=bool(extra))
    names = ["robot_params.json", "robot.h"] + ([] if extra else ["robot.c"])
    assert [p.split("/")[-1] for p in written] == names
    for n in names:
        assert (tmp_path / "cli" / n).read_bytes() == (tmp_path / "py" / n).read_bytes(), n


def test_export_bad_input_has_the_cli_message(cli, tmp_path):
    p = cli("export", "--params", PARAMS, "--out", "x", "--name", "1x", expect=2)
    with pytest.raises(t3tune.InputError) as e:
        t3tune.export(PARAMS, out_dir=tmp_path, name="1x")
    assert str(e.value) == cli_error_line(p)
    with pytest.raises(t3tune.InputError, match="exactly one of --params and --preset"):
        t3tune.export(PARAMS, preset="default", out_dir=tmp_path)
