"""Where data are found: the checkout, the wheel's package data, a user's own folder (--data-dir /
NU_EXUDYN_DATA), and an unknown name's error listing every folder looked in."""
import os
import shutil

import pytest

from nu_exudyn import InputError, load_tyre, tyre_names
from nu_exudyn import paths
from nu_exudyn.cli import main

CHECKOUT = __import__("pathlib").Path(__file__).resolve().parents[2]


@pytest.fixture
def no_env(monkeypatch):
    monkeypatch.delenv(paths.ROOT_ENV, raising=False)
    monkeypatch.delenv(paths.DATA_ENV, raising=False)


@pytest.fixture
def user_dir(tmp_path, no_env):
    """A user's data folder with one tyre of its own (a copy of bias_ply under another name)."""
    d = tmp_path / "mydata"
    (d / "tyres").mkdir(parents=True)
    shutil.copy(CHECKOUT / "vehicle" / "tyres" / "bias_ply.toml", d / "tyres" / "my_tyre.toml")
    return d


def test_checkout_is_read_in_place(no_env):
    assert paths.vehicle_dir() == CHECKOUT / "vehicle"
    assert paths.templates_dir() == CHECKOUT / "templates"


def test_installed_package_reads_its_package_data(no_env, monkeypatch, tmp_path):
    """Outside a checkout the data are nu_exudyn/_data/ (what setup.py copies into the wheel)."""
    monkeypatch.setattr(paths, "_checkout", lambda: None)
    assert paths.project_root() == CHECKOUT / "src" / "nu_exudyn" / "_data"
    fake = tmp_path / "_data"
    shutil.copytree(CHECKOUT / "vehicle", fake / "vehicle")
    monkeypatch.setattr(paths, "_packaged", lambda: fake)
    assert load_tyre("bias_ply").source_file == str(fake / "vehicle" / "tyres" / "bias_ply.toml")


def test_user_data_dir_is_searched_first(user_dir, monkeypatch):
    with pytest.raises(InputError, match="unknown tyre set"):
        load_tyre("my_tyre")
    monkeypatch.setenv(paths.DATA_ENV, str(user_dir))
    assert load_tyre("my_tyre").source_file == str(user_dir / "tyres" / "my_tyre.toml")
    assert {"my_tyre", "bias_ply"} <= set(tyre_names())
    assert load_tyre("bias_ply").source_file == str(CHECKOUT / "vehicle" / "tyres" / "bias_ply.toml")


def test_unknown_name_lists_where_it_looked(user_dir, monkeypatch):
    monkeypatch.setenv(paths.DATA_ENV, str(user_dir))
    with pytest.raises(InputError) as err:
        load_tyre("nosuch")
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith("tyre: nosuch: unknown tyre set; known: ")
    assert "bias_ply" in msg and "my_tyre" in msg
    assert str(user_dir / "tyres") in msg and str(CHECKOUT / "vehicle" / "tyres") in msg
    assert msg.index(str(user_dir)) < msg.index(str(CHECKOUT / "vehicle"))


def test_missing_user_folder_is_an_input_error(no_env, monkeypatch, tmp_path):
    monkeypatch.setenv(paths.DATA_ENV, str(tmp_path / "absent"))
    with pytest.raises(InputError, match="NU_EXUDYN_DATA: .*absent: data folder does not exist"):
        load_tyre("bias_ply")


def test_cli_data_dir(user_dir, tmp_path, capsys):
    out = tmp_path / "out"
    rc = main(["study", "fixed-axle-runout", "--quick", "--jobs", "1", "--no-cache", "--out", str(out),
               "--tyre", "my_tyre", "--data-dir", str(user_dir)])
    assert rc == 0 and (out / "fixed-axle-runout" / "data.csv").is_file()
    assert paths.DATA_ENV not in os.environ                # the option lasts for its run only
    rc = main(["study", "fixed-axle-runout", "--quick", "--out", str(out), "--tyre", "my_tyre"])
    err = capsys.readouterr().err
    assert rc == 2 and "unknown tyre set" in err and "looked in:" in err and len(err.splitlines()) == 1
    rc = main(["study", "fixed-axle-runout", "--quick", "--out", str(out), "--data-dir", str(tmp_path / "no")])
    err = capsys.readouterr().err
    assert rc == 2 and "--data-dir" in err and "not a folder" in err
