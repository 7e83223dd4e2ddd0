# SPDX-License-Identifier: BSD-3-Clause
"""mpcal_results.equal_time: the turntable and the six-face session at the handheld
log's total time."""
import os

import yaml

from conftest import ROOT
from mpcal_results import equal_time

STUDY = {"positions": "fibonacci:36", "samples_per_position": 300, "sample_rate_hz": 100.0,
         "log": {"initial_static_s": 45.0, "motion_s": 2.0}}


def test_the_handheld_log_lasts_rest_dwells_and_motions():
    # 45 s + 36 poses x 3 s + 35 motions x 2 s.
    assert equal_time.handheld_log(STUDY) == (223.0, 36, 100.0)


def test_the_turntable_shares_what_is_left_over_its_senses():
    # 223 - 45 s rest - 26 stops - 25 remounts of 2 s = 76 s over 2 x 26 senses:
    # 7600 / 52 = 146.2 samples, 146 whole.
    assert equal_time.turntable_samples_per_sense(223.0, 45.0, 2.0, 100.0) == 146
    assert equal_time.turntable_samples_per_sense(100.0, 0.0, 0.0, 10.0, mounts=5) == 100


def test_the_overrides_make_mmpm_on_the_turntable():
    assert equal_time.turntable_overrides(STUDY) == [
        "gyroscope.method=mmpm", "positions=cube26", "samples_per_position=146",
        "gyroscope.rig.both_directions=true", "noise_generation=aggregate"]


def test_the_shipped_study_leaves_the_turntable_time_to_dwell():
    with open(os.path.join(ROOT, "experiments", "configs", "turntable_or_not.yaml")) as f:
        study = yaml.safe_load(f)
    assert study["gyroscope"]["method"] == "integration"
    samples = next(kv for kv in equal_time.turntable_overrides(study)
                   if kv.startswith("samples_per_position="))
    assert int(samples.split("=")[1]) >= 1


def test_the_six_face_session_shares_what_is_left_over_its_rests():
    # 223 - 45 s rest - 5 moves of 2 s - 3 turns of 4 s = 156 s over 6 faces and 3
    # rests after the turns: 15600 / 9 = 1733.3 samples, 1733 whole.
    assert equal_time.six_face_samples_per_rest(223.0, 45.0, 2.0, 4.0, 100.0) == 1733
    # Both senses: 3 turns and 3 rests more, 223 - 45 - 10 - 24 = 144 s over 12.
    assert equal_time.six_face_samples_per_rest(223.0, 45.0, 2.0, 4.0, 100.0,
                                                turns=6) == 1200


def test_the_overrides_make_the_known_angle_session():
    assert equal_time.known_angle_overrides(STUDY) == [
        "gyroscope.method=known_angle", "accelerometer.method=mspm", "positions=six",
        "samples_per_position=1733", "log.known_angle_turn_deg=360",
        "log.known_angle_turn_s=4"]


def test_the_six_face_session_lasts_the_handheld_logs_time():
    # The session as sim/log_generator.h lays it out: the rest, 6 faces, 5 moves, 3
    # turns and 3 rests; within one sample per rest of the handheld log's 223 s.
    n = 1733
    fs = 100.0
    session = 45.0 + 6 * n / fs + 5 * 2.0 + 3 * (4.0 + n / fs)
    total, _, _ = equal_time.handheld_log(STUDY)
    assert total - 9 / fs < session <= total
