"""openral_client.domains: a DDS domain id reserved by one process is not handed to another on
the same host, two reservations in one process differ, and a holder's death (SIGKILL) frees
its id without any clean-up."""

from __future__ import annotations

import signal

import pytest
from domain_holder import hold_in_another_process
from openral_client import domains


@pytest.fixture
def domain_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("OPENRAL_DOMAIN_DIR", str(tmp_path))
    return tmp_path


def test_two_reservations_in_one_process_differ(domain_dir):
    with domains.reserve(50) as a, domains.reserve(50) as b:
        assert (a.id, b.id) == (50, 51)
        assert int(a) == 50 and (domain_dir / "50.lock").exists()
    with domains.reserve(50) as c:  # released on exit from the block
        assert c.id == 50


def test_another_process_holds_its_id_until_it_is_killed(domain_dir):
    holder, held = hold_in_another_process(60)
    try:
        assert held == "60"
        with domains.reserve(60) as mine:
            assert mine.id == 61
        holder.send_signal(signal.SIGKILL)
        holder.wait(timeout=10)
        with domains.reserve(60) as mine:  # the kernel dropped the dead holder's lock
            assert mine.id == 60
    finally:
        holder.kill()
        holder.wait()


def test_a_full_range_is_a_typed_refusal(domain_dir):
    held = [domains.reserve(100, first=100, last=102) for _ in range(3)]
    assert sorted(r.id for r in held) == [100, 101, 102]
    with pytest.raises(domains.NoFreeDomain):
        domains.reserve(100, first=100, last=102)
    for r in held:
        r.release()
    with pytest.raises(ValueError):
        domains.reserve(first=0, last=300)
