"""The output folder's claim: one run at a time, earlier runs refused or cleared, numbered defaults, and one
line for a folder that cannot be one. No mission runs here."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from oceanplan.errors import InputError
from oceanplan.mission.folder import LOCK, claim, holds_run, run_files

EARLIER = {
    "events.jsonl": '{"seq": 0}\n',
    "report.json": "{}\n",
    "report.html": "<html>",
    "map.png": "png",
    "camera.mp4": "mp4",
    "report_warship.json": "{}\n",
    "photos/warship_0.png": "png",
    ".camera.tmp99.gif": "half",
}


def earlier_run(folder: Path) -> Path:
    for name, text in EARLIER.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(text)
    (folder / "notes.txt").write_text("mine")
    return folder


def test_the_runs_files_are_listed_without_unfinished_writes_or_others(tmp_path):
    """What the console says the run wrote."""
    files = run_files(earlier_run(tmp_path))
    assert files == [
        "events.jsonl",
        "report.json",
        "report.html",
        "map.png",
        "camera.mp4",
        "photos/warship_0.png",
        "report_warship.json",
    ]


def test_a_locked_folder_is_refused_naming_it(tmp_path):
    busy = re.escape(f"output folder {tmp_path / 'out'} is in use by another run")
    with claim(tmp_path / "out", tmp_path / "default"), pytest.raises(InputError, match=busy):
        claim(tmp_path / "out", tmp_path / "default")
    claim(tmp_path / "out", tmp_path / "default").release()  # released with the first run


def test_an_earlier_run_is_refused_unless_overwrite_which_clears_only_its_files(tmp_path):
    out = earlier_run(tmp_path / "out")
    with pytest.raises(InputError, match=r"holds an earlier run \(events.jsonl, report.json\).*--overwrite"):
        claim(out, tmp_path / "default")
    assert (out / "events.jsonl").read_text() == EARLIER["events.jsonl"]  # refused: nothing touched
    with claim(out, tmp_path / "default", overwrite=True) as held:
        assert held.path == out
        assert sorted(p.name for p in out.iterdir()) == [LOCK, "notes.txt"]


def test_the_default_folder_is_numbered_past_earlier_runs_and_runs_in_progress(tmp_path):
    default = tmp_path / "runs" / "tiny-default"
    with claim(None, default) as held:
        assert held.path == default  # new, or holding no run: the default itself
    earlier_run(default)
    busy = tmp_path / "runs" / "tiny-default-2"
    with claim(busy, default), claim(None, default) as held:
        assert held.path == tmp_path / "runs" / "tiny-default-3"
    assert not holds_run(busy) and not (tmp_path / "runs" / "tiny-default-4").exists()
    assert (default / "events.jsonl").read_text() == EARLIER["events.jsonl"]


def test_overwrite_without_out_reuses_the_default_folder(tmp_path):
    default = earlier_run(tmp_path / "tiny-default")
    with claim(None, default, overwrite=True) as held:
        assert held.path == default and not holds_run(default)


def test_a_file_or_a_path_under_a_file_is_refused_in_one_line(tmp_path):
    file = tmp_path / "file.txt"
    file.write_text("keep")
    with pytest.raises(InputError, match=re.escape(f"output folder {file} is a file, not a folder")):
        claim(file, tmp_path / "default")
    with pytest.raises(InputError, match=re.escape(f"cannot create output folder {file / 'sub'}: {file} is a file")):
        claim(file / "sub", tmp_path / "default")
    assert file.read_text() == "keep"


def test_a_folder_that_cannot_be_created_is_refused(tmp_path, monkeypatch):
    def refuse(self, *args, **kwargs):
        raise PermissionError(13, "Permission denied", str(self))

    monkeypatch.setattr(Path, "mkdir", refuse)
    with pytest.raises(InputError, match=r"cannot create output folder .*: Permission denied"):
        claim(tmp_path / "new", tmp_path / "default")


@pytest.mark.skipif(os.geteuid() == 0, reason="root ignores file permissions")
def test_a_read_only_folder_is_refused(tmp_path):
    tmp_path.chmod(0o555)
    try:
        with pytest.raises(InputError, match="cannot create output folder"):
            claim(tmp_path / "new", tmp_path / "default")
        with pytest.raises(InputError, match=re.escape(f"output folder {tmp_path} is not writable")):
            claim(tmp_path, tmp_path / "default")
    finally:
        tmp_path.chmod(0o755)
