# SPDX-License-Identifier: BSD-3-Clause
"""bench_cluster_model: the time of a run of many workers with rank 0 merging batches."""
import pytest

import bench_cluster_model as model


def test_batches_follow_the_engines_rule():
    # A share of 1 / (2 workers) of the blocks left, at most 16, at least 16 / 8 = 2,
    # never more than are left.
    assert [model.batch_size(left, 1, 16) for left in (1000, 40, 20, 3, 1)] == \
        [16, 16, 10, 2, 1]
    assert model.batch_size(1000, 100, 1) == 1


def test_rank_0_costs_are_interpolated_between_the_measured_batches():
    r = model.Rank0(10e-6, [(1, 2e-6, 100.0), (11, 12e-6, 600.0)])
    assert r.cost(1) == pytest.approx(12e-6)
    assert r.cost(6) == pytest.approx(17e-6)
    assert r.bytes(21) == pytest.approx(1100.0)  # the last slope, extended


def test_the_workers_set_the_time_while_rank_0_keeps_up():
    # 1000 blocks of 1 ms, one at a time, on 10 workers; rank 0 1 us a block: the
    # work over 10, and rank 0's last 10 messages, which arrive together.
    r = model.Rank0(1e-6, [(1, 0.0, 1.0)])
    T, busy, _ = model.simulate(1000, 1e-3, 10, 1, r)
    assert T == pytest.approx(0.1 + 10e-6)
    assert busy == pytest.approx(1000 * 1e-6)


def test_rank_0_sets_the_time_once_it_cannot_keep_up_and_batches_lift_it():
    # 10^5 blocks of 10 ms on 1000 workers (1 s each), rank 0 100 us a message: one
    # block a message takes rank 0 10 s; batches of up to 64 blocks, ~2000 messages.
    r = model.Rank0(100e-6, [(1, 0.0, 1000.0)])
    assert model.efficiency(1000, 100_000, 10e-3, 1, r) == pytest.approx(0.1, rel=0.01)
    assert model.efficiency(1000, 100_000, 10e-3, 64, r) >= 0.9
    # The same through a link into rank 0 of 2 MB/s: 10^8 bytes take 50 s.
    assert model.efficiency(1000, 100_000, 10e-3, 64, r, link=2e6) < 0.03


def test_oversubscribed_ranks_share_the_cores():
    # 8 ranks on 2 cores are no faster than 2.
    assert model.shared_cores_time(1.0, 1e-3, 0.01, 8, 2) == \
        model.shared_cores_time(1.0, 1e-3, 0.01, 2, 2)
    assert model.shared_cores_time(1.0, 1e-3, 0.01, 2, 2) == pytest.approx(0.505 + 1e-3)


def test_runs_faster_than_the_model_are_not_called_an_overhead():
    # A negative "cost a block beyond the model" is the machine's speed changing
    # between runs: the report says less, with the magnitude, and no minus sign.
    assert "13 µs of CPU a block more" in model.unmodelled_text(13e-6)
    less = model.unmodelled_text(-259e-6)
    assert "259 µs of CPU a block less" in less and "-" not in less.split("(")[0]
    assert "speed changed" in less
