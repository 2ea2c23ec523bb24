"""`python -m sim`: checking scenario files ends in 'ok' or one line with exit 2 naming the file and key."""

from __future__ import annotations

import pytest

import sim.__main__ as sim_main
from sim.__main__ import main

NAN_HEADING = "[world]\nsize_m = 500\n[start]\nx = 10\ny = 20\nheading_deg = nan\n"


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        (NAN_HEADING.encode(), "key 'start.heading_deg': expected a finite number, got nan"),
        (b'[[objects]]\nkind = "glider"\nx = 1\ny = 1\nz = nan\n', "key 'objects[0].z': expected a finite number"),
        (b'[current]\nmean = [0.03, "a"]\n', "key 'current.mean': expected a list of two numbers [x, y]"),
        (bytes(range(256)), "not UTF-8 text"),
    ],
    ids=["nan heading", "nan z", "string in mean", "binary"],
)
def test_an_invalid_file_is_one_line_and_exit_2(tmp_path, capsys, content, fragment):
    path = tmp_path / "w.toml"
    path.write_bytes(content)
    assert main([str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.startswith(f"error: {path}: ") and fragment in captured.err
    assert captured.err.count("\n") == 1 and "Traceback" not in captured.err


def test_a_folder_is_bad_input(tmp_path, capsys):
    assert main([str(tmp_path)]) == 2
    assert capsys.readouterr().err == f"error: {tmp_path}: is a folder; expected a scenario file (TOML or JSON)\n"


def test_an_internal_error_is_exit_3_and_debug_shows_the_traceback(capsys, monkeypatch):
    def broken(scen):
        raise RuntimeError("checker broke")

    monkeypatch.setattr(sim_main, "check", broken)
    assert main(["tiny"]) == 3
    err = capsys.readouterr().err
    assert err == "internal error: RuntimeError: checker broke; rerun with --debug for the traceback\n"
    assert main(["tiny", "--debug"]) == 3
    assert "Traceback (most recent call last)" in capsys.readouterr().err


def test_preview_refuses_a_bad_out_or_size(tmp_path, capsys):
    assert main(["preview", "tiny", "--out", str(tmp_path / "map.txt")]) == 2
    assert "expected a .png file for --out" in capsys.readouterr().err
    (tmp_path / "file").write_text("")
    assert main(["preview", "tiny", "--px", "16", "--out", str(tmp_path / "file" / "map.png")]) == 2
    assert "cannot write the map" in capsys.readouterr().err
    with pytest.raises(SystemExit) as done:
        main(["preview", "tiny", "--px", "0"])
    assert done.value.code == 2 and "expected a map edge from 16 to 8192 pixels" in capsys.readouterr().err
