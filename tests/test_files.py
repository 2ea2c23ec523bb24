"""Files written whole or not at all: a writer that fails leaves the earlier file and no partial one."""

from __future__ import annotations

import pytest

from oceanplan.files import TEMPORARY, replacing, write_text


def test_a_finished_write_replaces_the_file_and_leaves_no_temporary(tmp_path):
    path = write_text(tmp_path / "report.json", "old\n")
    with replacing(path) as tmp:
        assert tmp.parent == tmp_path and tmp.suffix == ".json" and tmp.match(TEMPORARY)
        tmp.write_text("new\n")
        assert path.read_text() == "old\n"  # nothing is seen until the rename
    assert path.read_text() == "new\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.json"]


def test_a_writer_that_raises_leaves_the_earlier_file_and_no_partial_one(tmp_path):
    path = write_text(tmp_path / "camera.gif", "earlier")
    with pytest.raises(OSError, match="No space left"), replacing(path) as tmp:
        tmp.write_text("half a gi")
        raise OSError(28, "No space left on device")
    assert path.read_text() == "earlier"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["camera.gif"]
    with pytest.raises(OSError), replacing(tmp_path / "map.png"):
        pass  # a writer that wrote nothing is a failure, not an empty file
    assert not (tmp_path / "map.png").exists()
