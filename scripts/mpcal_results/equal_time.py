# SPDX-License-Identifier: BSD-3-Clause
"""The turntable and the six-face session at the handheld log's total time
(results/turntable_or_not): the integration method's log lasts T = initial rest + n
poses x dwell + (n - 1) motions; MMPM on a turntable gets the same T: the same
initial rest, then its mounts each turned both ways, N samples a sense, with a stop
of one motion between the senses and a remount of one motion between the mounts.
The known-angle method's six-face session gets it too: the same initial rest, the
six faces with a motion between them, and after the first face along each fixture
axis a turn of known angle and a rest (sim/log_generator.h: turns), every rest N
samples."""

# The turntable's mounts: [Paper]'s 26 positions (6 faces, 12 edges, 8 corners), the
# design this comparison chose, not a number read from mpcal.
TURNTABLE_POSITIONS = "cube26"
TURNTABLE_MOUNTS = 26


def handheld_log(study):
    """(T [s], poses, sample rate [Hz]) of a study of the integration method (a
    resolved study file: `positions: fibonacci:N`, its `log` motion)."""
    fs = float(study["sample_rate_hz"])
    poses = int(str(study["positions"]).split(":")[1])
    log = study["log"]
    total = (float(log["initial_static_s"]) + poses * float(study["samples_per_position"]) / fs +
             (poses - 1) * float(log["motion_s"]))
    return total, poses, fs


def turntable_samples_per_sense(total_s, initial_s, motion_s, sample_rate_hz,
                                mounts=TURNTABLE_MOUNTS):
    """N of each sense at each mount so that the turntable takes total_s: what is left
    after the rest, a stop per mount and a remount between mounts, over 2 x mounts."""
    table_time = total_s - initial_s - mounts * motion_s - (mounts - 1) * motion_s
    return int(table_time * sample_rate_hz / (2 * mounts))


def turntable_overrides(study):
    """The --set values that turn a study of the integration method into MMPM on the
    turntable at the same total time."""
    total, _, fs = handheld_log(study)
    log = study["log"]
    n = turntable_samples_per_sense(total, float(log["initial_static_s"]),
                                    float(log["motion_s"]), fs)
    return ["gyroscope.method=mmpm", f"positions={TURNTABLE_POSITIONS}",
            f"samples_per_position={n}", "gyroscope.rig.both_directions=true",
            "noise_generation=aggregate"]


# The six-face session: its faces, one turn about each fixture axis (one sense), a
# full turn of 4 s, as imucal's sessions and simulate-log's default.
SIX_FACE_POSITIONS = "six"
SIX_FACES = 6
SIX_FACE_TURNS = 3
KNOWN_ANGLE_TURN_DEG = 360
KNOWN_ANGLE_TURN_S = 4


def six_face_samples_per_rest(total_s, initial_s, motion_s, turn_s, sample_rate_hz,
                              faces=SIX_FACES, turns=SIX_FACE_TURNS):
    """N of each face and of the rest after each turn so that the session takes
    total_s: what is left after the initial rest, the moves between the faces and the
    turns, over faces + turns rests."""
    rest_time = total_s - initial_s - (faces - 1) * motion_s - turns * turn_s
    return int(rest_time * sample_rate_hz / (faces + turns))


def known_angle_overrides(study):
    """The --set values that turn a study of the integration method into the
    known-angle method on a six-face session at the same total time (the
    accelerometer by MSPM on the faces: six poses do not determine MPM)."""
    total, _, fs = handheld_log(study)
    log = study["log"]
    n = six_face_samples_per_rest(total, float(log["initial_static_s"]),
                                  float(log["motion_s"]), KNOWN_ANGLE_TURN_S, fs)
    return ["gyroscope.method=known_angle", "accelerometer.method=mspm",
            f"positions={SIX_FACE_POSITIONS}", f"samples_per_position={n}",
            f"log.known_angle_turn_deg={KNOWN_ANGLE_TURN_DEG}",
            f"log.known_angle_turn_s={KNOWN_ANGLE_TURN_S}"]
