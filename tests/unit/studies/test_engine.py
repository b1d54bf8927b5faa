"""The engine's client: a tls:// scheduler without dask's TLS config is one line naming the missing keys, and so is
a scheduler that does not answer."""

import dask.config
import distributed  # noqa: F401 (its config defaults loaded first, so that dask.config.set restores them)
import pytest

from afofc_drake.studies.engine import TLS_CLIENT_KEYS, check_tls_config, make_client
from afofc_drake.validation import InputError


def test_a_tls_scheduler_without_tls_config_names_the_missing_keys():
    with dask.config.set({key: None for key in TLS_CLIENT_KEYS}), pytest.raises(InputError) as caught:
        make_client(scheduler="tls://127.0.0.1:8797")
    message = str(caught.value)
    assert all(key in message for key in TLS_CLIENT_KEYS) and "\n" not in message, message


def test_a_partly_set_tls_config_names_only_what_is_missing(tmp_path):
    with dask.config.set({"distributed.comm.tls.ca-file": str(tmp_path / "ca.pem"),
                          "distributed.comm.tls.client.cert": None}), pytest.raises(InputError) as caught:
        check_tls_config("tls://127.0.0.1:8797")
    assert "distributed.comm.tls.client.cert is not set" in str(caught.value)
    assert "ca-file" not in str(caught.value)


def test_tcp_needs_no_tls_config():
    check_tls_config("tcp://127.0.0.1:8786")  # returns without a word: nothing to check for tcp


def test_an_unreachable_scheduler_is_one_line_naming_its_address(tmp_path, capsys):
    from afofc_drake.cli import main

    spec = tmp_path / "spec.yaml"
    spec.write_text("base: paper-state-feedback\nset: [duration=1, steady_start=0.5]\ngrid: {observer.eps: [0.01]}\n")
    # Port 9 (discard) has no listener here: dask retries the refused connection until the client's timeout.
    assert main(["sweep", str(spec), "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [("afofc: error: --scheduler tcp://127.0.0.1:9: no dask scheduler answered within 5 s (is one "
                    "running there, and reachable from here?)")], err
