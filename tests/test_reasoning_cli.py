"""``itl infer`` output, errors, and its light import footprint."""

from __future__ import annotations

import json
import subprocess
import sys

from itl.cli import main


def test_infer_text_json_mpe(tmp_path, capsys):
    prog = tmp_path / "p.pl"
    prog.write_text("0.3::a. 0.6::b.\nc :- a, b.\nquery(c). query(a).\nevidence(b).\n")
    assert main(["infer", str(prog)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == ["a:\t0.3       ", "c:\t0.3       "]
    assert main(["infer", str(prog), "--format", "json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert set(res) == {"a", "c"} and abs(res["c"] - 0.3) < 1e-12
    assert main(["infer", str(prog), "--mpe"]) == 0
    text = capsys.readouterr().out
    # as `problog mpe`: the queries in the MPE world (sorted), the joint P(world, evidence) = 0.7 * 0.6
    # and the conditional 0.7
    lines = text.splitlines()
    assert lines[:2] == ["a:\tfalse", "c:\tfalse"]
    assert lines[2].startswith("probability:\t0.42\t") and lines[3].startswith("conditional:\t0.7\t")


def test_infer_errors_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.pl"
    bad.write_text("0.5::a.\n0.5::b(.\n")
    assert main(["infer", str(bad)]) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "line 2" in err and "column" in err
    inc = tmp_path / "inc.pl"
    inc.write_text("0.5::a.\nb :- fail.\nevidence(b).\n")
    assert main(["infer", str(inc)]) == 1
    assert "inconsistent" in capsys.readouterr().err


def test_infer_does_not_import_torch_or_mujoco(tmp_path):
    prog = tmp_path / "p.pl"
    prog.write_text("0.5::a.\nquery(a).\n")
    code = (
        "import sys; from itl.cli import main; main(['infer', sys.argv[1]]); "
        "bad = [m for m in ('torch', 'mujoco') if m in sys.modules]; assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code, str(prog)], check=True, capture_output=True)
