"""The LCM processes' small pieces: ticks from utime, the ttl warning."""

import numpy as np
import pytest

from afofc_drake.hardware.lcm_common import open_lcm, tick_of, url_ttl, utime_of
from afofc_drake.validation import InputError


def test_a_utime_names_its_tick_by_rounding():
    """int(t 1e6) lands 1 us short on some ticks (k = 1025: 1025 * 0.001 * 1e6 = 1024999.9999999999)."""
    assert utime_of(1025, 0.001) == 1024999
    assert [tick_of(utime_of(k, 0.001), 0.001) for k in range(20000)] == list(range(20000))


def test_the_ttl_of_a_url_and_the_warning_for_a_lan(capsys):
    assert url_ttl("udpm://239.255.76.67:7667?ttl=0") == 0
    assert url_ttl("udpm://239.255.76.67:7667") == 0
    assert url_ttl("udpm://239.255.76.67:7667?ttl=1") == 1
    open_lcm("memq://")
    assert capsys.readouterr().err == ""
    with pytest.raises(InputError, match="expected udpm"):
        open_lcm("tcp://1.2.3.4")


def test_the_warning_names_the_lan_when_ttl_is_positive(capsys, monkeypatch):
    import afofc_drake.hardware.lcm_common as common

    monkeypatch.setattr(common, "DrakeLcm", lambda url: url)  # no socket: the warning is printed before it opens
    open_lcm("udpm://239.255.76.67:7667?ttl=1")
    err = capsys.readouterr().err
    assert "warning" in err and "ttl=1" in err and "anyone on the LAN" in err


def test_each_driver_checks_the_sizes_its_receiver_needs():
    from afofc_drake.diagrams.drivers import Iiwa, Panda

    command = Panda.command(5, np.zeros(7), np.ones(7))
    assert Panda.command_fields(command, 7)[2] and not Panda.command_fields(command, 6)[2]
    command.num_joint_position, command.joint_position = 7, [0.0] * 7  # PandaCommandReceiver would throw on it
    assert not Panda.command_fields(command, 7)[2]
    command = Iiwa.command(5, np.zeros(3), np.ones(3))
    assert Iiwa.command_fields(command, 3)[0] == 5 and Iiwa.command_fields(command, 3)[2]
    command.num_joints, command.joint_position = 2, [0.0, 0.0]
    assert not Iiwa.command_fields(command, 3)[2]


def test_a_bad_driver_field_is_one_line_naming_it():
    from afofc_drake.scenario import load_scenario

    with pytest.raises(InputError, match="driver.watchdog_age must be > 0"):
        load_scenario("paper-output-feedback", ["driver.watchdog_age=-1"])
    with pytest.raises(InputError, match="driver.torque_rate_limit must be > 0"):
        load_scenario("paper-output-feedback", ["driver=!Panda {torque_rate_limit: 0.0}"])


def test_a_driver_on_a_continuous_loop_and_a_bad_loss_are_one_line_naming_them():
    from afofc_drake.scenario import load_scenario

    with pytest.raises(InputError, match="driver .a driver. runs at the controller's tick"):
        load_scenario("paper-output-feedback", ["driver=!Panda {}"])
    with pytest.raises(InputError, match=r"driver.command_loss.share must be in \[0, 1\)"):
        load_scenario("paper-output-feedback", ["sampling.period=0.001", "driver=!Iiwa {command_loss: {share: 1.5}}"])
    with pytest.raises(InputError, match="driver.lost_command_limit must be an integer"):
        load_scenario("paper-output-feedback", ["sampling.period=0.001", "driver=!Panda {lost_command_limit: -1}"])
