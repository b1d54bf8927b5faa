"""The models' caches are ``KeyedCache``s a test can read and clear: a URDF is prepared once a process, an arm's
home found once per reference range."""

import numpy as np

from afofc_drake.models import plant_config, urdf_arm
from afofc_drake.models.keyed_cache import KeyedCache
from afofc_drake.models.plant_config import LibraryRobot, plant_home
from afofc_drake.models.urdf_arm import prepare_urdf


def test_a_cache_counts_its_hits_and_misses_and_clears():
    cache, made = KeyedCache("things"), []
    assert cache.get("a", lambda: made.append(1) or 1) == 1 and cache.get("a", lambda: made.append(2) or 2) == 1
    assert made == [1] and cache.stats() == {"things_hits": 1, "things_misses": 1, "things_size": 1}
    cache.clear()
    assert len(cache) == 0 and cache.stats()["things_misses"] == 0


def test_a_urdf_is_prepared_once_and_read_again_after_a_clear():
    urdf_arm.PREPARED.clear()
    first = prepare_urdf("ur_description/urdf/ur5_robot.urdf")
    assert prepare_urdf("ur_description/urdf/ur5_robot.urdf") is first and urdf_arm.PREPARED.hits == 1
    urdf_arm.PREPARED.clear()
    again = prepare_urdf("ur_description/urdf/ur5_robot.urdf")
    assert again is not first and again.text == first.text and urdf_arm.PREPARED.misses == 1


def test_an_arm_s_home_is_found_once_per_reference_range():
    plant_config.HOMES.clear()
    home = plant_home(LibraryRobot(name="ur5"), [0.5] * 6, wn=2.0)
    np.testing.assert_array_equal(plant_home(LibraryRobot(name="ur5"), [0.5] * 6, wn=2.0), home)
    assert plant_config.HOMES.stats() == {"homes_hits": 1, "homes_misses": 1, "homes_size": 1}
