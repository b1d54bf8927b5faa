"""An output folder that cannot be written is refused before any run."""

import pytest

from afofc_drake.results import require_writable
from afofc_drake.validation import InputError


def test_an_unwritable_output_folder_is_refused_naming_it():
    with pytest.raises(InputError, match=r"--out '/proc/x' cannot be written"):
        require_writable("/proc/x")


def test_a_file_in_the_way_is_refused(tmp_path):
    (tmp_path / "taken").write_text("not a folder")
    with pytest.raises(InputError, match="exists and is not a folder"):
        require_writable(tmp_path / "taken")


def test_a_writable_folder_passes_and_nothing_is_left_behind(tmp_path):
    assert require_writable(tmp_path / "new" / "run") == tmp_path / "new" / "run"
    assert [p.name for p in (tmp_path / "new").iterdir()] == []


def test_afofc_run_refuses_before_simulating(capsys, no_diagram_build):
    from afofc_drake.cli import main

    assert main(["run", "paper-output-feedback", "--out", "/proc/x"]) == 2
    err = capsys.readouterr().err
    assert "cannot be written" in err and "running" not in capsys.readouterr().out
