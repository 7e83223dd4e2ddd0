# SPDX-License-Identifier: BSD-3-Clause
"""bench_cluster_model: the time of a run of many workers with rank 0 merging in order."""
import pytest

import bench_cluster_model as model


def test_the_workers_set_the_time_while_rank_0_keeps_up():
    # 1000 blocks of 1 ms, rank 0 10 us a block, 10 workers on 10 cores: the work
    # (1 s + 10 ms of merging) over 10, and the last block.
    assert model.mpi_time(1.0, 1000, 10e-6, 10, 10) == pytest.approx(0.101 + 0.001)


def test_rank_0_sets_the_time_once_it_cannot_keep_up():
    # 1000 workers: the workers would take 1 ms, rank 0 takes 1000 x 10 us = 10 ms.
    assert model.mpi_time(1.0, 1000, 10e-6, 1000, 1000) == pytest.approx(0.010 + 0.001)
    assert model.efficiency(1000, 1.0, 1000, 10e-6) == pytest.approx(1.0 / 11.0)


def test_oversubscribed_ranks_share_the_cores():
    # 8 ranks on 2 cores are no faster than 2.
    assert model.mpi_time(1.0, 1000, 10e-6, 8, 2) == model.mpi_time(1.0, 1000, 10e-6, 2, 2)


def test_efficiency_reaches_0_9_only_inside_the_window_of_block_times():
    # t_b in [R c_0 / 0.9, W / 9R]: W = 1000 s, R = 1000, c_0 = 1 us gives
    # [1.1 ms, 111 ms]; blocks of 10 ms are inside, of 0.1 ms and 1 s outside.
    def e(t_b):
        return model.efficiency(1000, 1000.0, round(1000.0 / t_b), 1e-6)
    assert e(10e-3) >= 0.9
    assert e(0.1e-3) < 0.9 and e(1.0) < 0.9
