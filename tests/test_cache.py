"""TRAMBOGIE_CACHE_DIR: one root for every disk cache (trambogie/cache.py).

Real table builds on coarse grids (well under a second each): the files must land in the
kind's subfolder of the root the variable names, in ~/.cache/trambogie/<kind> when it is
unset, and nowhere when it is empty; a second build must read the file back.  The detailed
bogie's tables are the contact library's: one cache, in the ``contact`` folder.
"""

from __future__ import annotations

import numpy as np
import pytest

from trambogie import cache
from trambogie.bogie import contact_force
from trambogie.contact import wheel as wheel_module
from trambogie.contact.profiles import grooved_rail, tram_wheel
from trambogie.track import Track

TINY = wheel_module.TableSpec(u_range=(-0.002, 0.002), u_step=2e-3, roll_range=(-0.002, 0.002),
                              roll_step=2e-3, yaw_range=(0.0, 0.0), yaw_step=0.01)


@pytest.fixture
def home(tmp_path, monkeypatch):
    """A fresh home directory, and no cache variable set."""
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.delenv("TRAMBOGIE_CACHE_DIR", raising=False)
    monkeypatch.delenv("TRAMBOGIE_CACHE", raising=False)
    return tmp_path / "home"


@pytest.fixture
def coarse_bogie_grid(monkeypatch):
    """The bogie's table grid made coarse, so that building it is quick."""
    monkeypatch.setattr(contact_force, "TABLE_U", (-0.002, 0.002, 2e-3))
    monkeypatch.setattr(contact_force, "TABLE_ROLL", (-0.002, 0.002, 2e-3))
    monkeypatch.setattr(contact_force, "TABLE_YAW", (0.0, 0.02, 0.02))


def _contact_table():
    pair = wheel_module._pair(tram_wheel(), grooved_rail(), 0.34, 5e-5, 0.8)
    return wheel_module._disk_cached_table(pair, 0.0, TINY, 0.0)


def _bogie_table():
    from trambogie.bogie.params import ContactSettings, load_bogie
    wheel_module._TABLE_CACHE.clear()  # the in-memory cache would hide the disk's
    track = Track(straight_length=5.0, radius=25.0, curve_length=10.0)
    contact = contact_force.WheelContact("bogie1.axle1.left", "left", track, load_bogie(),
                                         ContactSettings())
    return contact.wheel.tables[0.0]


def _files(root):
    return sorted(p.relative_to(root).parts[0] for p in root.rglob("*.npy")) if root.exists() else []


def test_default_root_is_home_cache(home):
    assert cache.cache_root() == home / ".cache" / "trambogie"
    assert cache.cache_dir("contact") == home / ".cache" / "trambogie" / "contact"
    assert wheel_module.table_cache_dir() == cache.cache_dir("contact")


def test_variable_names_the_root(home, tmp_path, monkeypatch, coarse_bogie_grid):
    root = tmp_path / "elsewhere"
    monkeypatch.setenv("TRAMBOGIE_CACHE_DIR", str(root))
    first_contact, first_bogie = _contact_table(), _bogie_table()
    # one folder: the bogie's tables (straight and curve) are the contact library's
    assert set(_files(root)) == {"contact"}
    assert len(list(root.rglob("*.npy"))) == 3
    assert not (home / ".cache").exists()
    # the second build reads the files back: same values
    np.testing.assert_array_equal(_contact_table().values, first_contact.values)
    np.testing.assert_array_equal(_bogie_table().values, first_bogie.values)
    assert len(list(root.rglob("*.npy"))) == 3


def test_unset_variable_caches_under_home(home, coarse_bogie_grid):
    _contact_table(), _bogie_table()
    assert set(_files(home / ".cache" / "trambogie")) == {"contact"}


def test_empty_variable_disables_disk_caches(home, tmp_path, monkeypatch, coarse_bogie_grid):
    monkeypatch.setenv("TRAMBOGIE_CACHE_DIR", "")
    assert cache.cache_root() is None and cache.cache_dir("contact") is None
    _contact_table(), _bogie_table()
    assert not list(tmp_path.rglob("*.npy"))


def test_obsolete_variable_is_named_in_a_warning(home, monkeypatch):
    monkeypatch.setenv("TRAMBOGIE_CACHE", "/somewhere")
    with pytest.warns(UserWarning, match="TRAMBOGIE_CACHE_DIR"):
        assert cache.cache_root() == home / ".cache" / "trambogie"


def test_unknown_kind_is_refused():
    with pytest.raises(ValueError, match="'numba'"):
        cache.cache_dir("numba")
    with pytest.raises(ValueError, match="'bogie'"):  # the bogie's own cache is gone
        cache.cache_dir("bogie")
