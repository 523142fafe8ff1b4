"""Bad scenarios raise phrisim.ScenarioError with the CLI's message, line and column."""
import pytest

import phrisim
from conftest import cli

# (file text, (line, column) of the bad value as written here)
BAD = [
    ("name: bad\ncontroller:\n  type: cgt\n  alpha: 1.5\n", (4, 10)),
    ("name: bad\nplant: {dof: 1, M: 10, D: 25, K: 0}\nhuman:\n  modle: ideal\n", (4, 3)),
    ("name: bad\nsim:\n  engine: linear\n  dt: -0.001\n", (4, 7)),
    ("name: bad\ntask: {z0: [0, 0], ref_h: [1, 0, 3], ref_r: [0.5, 0]}\n", (2, 27)),
    ("name: bad\nweights: {Rr: [oops\n", None),  # a YAML syntax error: the parser's place
]


@pytest.mark.parametrize("text,where", BAD)
def test_bad_file_raises_the_clis_error(tmp_path, text, where):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    p = cli("validate", str(path), check=False)
    assert p.returncode == 2
    with pytest.raises(phrisim.ScenarioError) as e:
        phrisim.load(path)
    assert str(e.value) == p.stderr.rstrip("\n")
    assert e.value.file == str(path)
    cli_line, cli_col = (int(x) for x in p.stderr.split(": error:")[0].rsplit(":", 2)[1:])
    assert (e.value.line, e.value.column) == (cli_line, cli_col)
    if where:
        assert (e.value.line, e.value.column) == where
    assert isinstance(e.value, ValueError)


def test_error_in_a_base_file_names_the_base(tmp_path):
    (tmp_path / "base.yaml").write_text("name: base\nsim:\n  duration: -3\n")
    (tmp_path / "top.yaml").write_text("extends: base.yaml\nname: top\n")
    with pytest.raises(phrisim.ScenarioError) as e:
        phrisim.load(tmp_path / "top.yaml")
    assert e.value.file.endswith("base.yaml") and (e.value.line, e.value.column) == (3, 13)


def test_bad_override_names_the_key(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text("name: ok\n")
    p = cli("validate", str(path), check=False)
    assert p.returncode == 0
    p = cli("gains", str(path), "--set", "controller.alpha=2", check=False)
    with pytest.raises(phrisim.ScenarioError) as e:
        phrisim.load(path, set={"controller.alpha": 2})
    assert str(e.value) == p.stderr.rstrip("\n")
    assert e.value.file == "--set controller.alpha" and e.value.line is None


def test_loads_names_the_text():
    with pytest.raises(phrisim.ScenarioError) as e:
        phrisim.loads("name: x\nplant: {dof: 0}\n", path="inline.yaml")
    assert e.value.file == "inline.yaml" and e.value.line == 2
