#!/usr/bin/env python3
"""Writes the binary seed corpora of the decoder-driven fuzz targets (fuzz/README.md):

  fuzz/corpus/classify_rays/*.bin            rays of every RayStructure, both entry points, huge and tiny
                                             scales, duplicates, invalid options, a NaN
  fuzz/corpus/estimate_relative_pose/*.bin   two-view scenes of every class, detected and forced, with
                                             outliers and mismatched sizes

The encoding mirrors FuzzedDataReader (fuzz/fuzz_support.cc) and the decoders in fuzz/ray_decoder.cc,
classify_rays_fuzzer.cc and estimate_relative_pose_fuzzer.cc; keep them in step. Deterministic: running
it again rewrites the same bytes. scripts/fuzz.sh runs it into its scratch corpus, so only the
reproducers that fuzzing found are committed. Usage: python3 fuzz/make_binary_seeds.py [OUTPUT_ROOT]
"""
import math
import os
import random
import struct
import sys

# FuzzedDataReader::Double tags.
INTEGER_TAG_OFFSET = 208  # tags 192..223 are the integers -16..15
RAW_TAG = 224
NAN_TAG = 253

# RayStructure, in enum order (fuzz/ray_decoder.h).
(FREE, THROUGH_POINT, PARALLEL, MEET_LINE, PERPENDICULAR, MEET_TWO_LINES, MEET_LINE_AND_INFINITE,
 IN_PLANE, ONE_LINE) = range(9)
STRUCTURE_NAMES = ["free", "through_point", "parallel", "meet_line", "perpendicular", "meet_two_lines",
                   "meet_line_and_infinite", "in_plane", "one_line"]
STRUCTURE_OP = 4  # any op byte >= 4 (mod 16) decodes a ray of the structure


def enc_double(x):
    if isinstance(x, float) and math.isnan(x):
        return bytes([NAN_TAG])
    if float(x).is_integer() and -16 <= x <= 15 and not (x == 0 and math.copysign(1.0, x) < 0):
        return bytes([int(x) + INTEGER_TAG_OFFSET])
    return bytes([RAW_TAG]) + struct.pack("<d", float(x))


def enc_vec(v):
    return b"".join(enc_double(x) for x in v)


class Geometry:
    def __init__(self, structure, p=(1, 2, 3), u=(0, 0, 1), q=(0, -2, 1), v=(1, 0, 1)):
        self.structure, self.p, self.u, self.q, self.v = structure, p, u, q, v

    def encode(self):
        return bytes([self.structure]) + enc_vec(self.p) + enc_vec(self.u) + enc_vec(self.q) + enc_vec(self.v)


def scaled(v, s):
    return tuple(s * x for x in v)


def ray_through(structure, rng, scale=1.0):
    """The bytes RayThrough reads after the point: s, then the structure's extras."""
    # s: the point lies s direction lengths in front of the origin (kMeetLine: the origin's place on the axis)
    out = enc_double(rng.randint(1, 3))
    if structure == FREE:
        out += enc_vec(scaled((rng.randint(-2, 2), rng.randint(-2, 2), rng.randint(-1, 1)), scale))
    elif structure == PERPENDICULAR:
        out += enc_vec((rng.randint(-3, 3), rng.randint(-3, 3), rng.randint(-3, 3)))
    elif structure == IN_PLANE:
        out += enc_double(rng.randint(1, 3)) + enc_double(rng.randint(-3, 3))
    elif structure == ONE_LINE:
        out += enc_double(rng.randint(1, 4))
    return out


def scene_point(rng, scale=1.0):
    return scaled((rng.randint(-3, 3), rng.randint(-3, 3), rng.randint(4, 9)), scale)


# Mode bits of the classify target: PluckerLine entry point, rescaled lines, an appended raw 6-vector.
PLUCKER, RESCALE, RAW_LINE = 1, 2, 4


def classify_seed(structure, mode, num_rays, seed, scale=1.0, options=0, line_scale=1.0, raw_line=None):
    rng = random.Random(seed)
    g = Geometry(structure, scaled((1, 2, 3), scale), (0, 0, 1), scaled((0, -2, 1), scale), (1, 0, 1))
    out = bytes([options, mode])
    if mode & RESCALE:
        out += enc_double(line_scale)
    if mode & RAW_LINE:
        out += enc_vec(raw_line[0]) + enc_vec(raw_line[1])
    out += g.encode()
    for _ in range(num_rays):
        out += bytes([STRUCTURE_OP]) + enc_vec(scene_point(rng, scale)) + ray_through(structure, rng, scale)
    return out


def pose_seed(structure1, structure2, num, seed, class_byte=7, flags=0, outliers=0):
    rng = random.Random(seed)
    g1 = Geometry(structure1)
    g2 = Geometry(structure2, (-1, 0, 2), (0, 1, 1), (2, 1, 0), (0, 1, 0))
    out = bytes([class_byte, flags]) + g1.encode() + g2.encode()
    out += enc_vec((0.1, -0.25, 0.1, 1)) + enc_vec((0.5, -1, 0.25))  # quaternion (x, y, z, w), translation
    for i in range(num):
        if i < outliers:
            out += bytes([1]) + b"".join(enc_vec((rng.randint(-5, 5) for _ in range(3))) for _ in range(4))
            continue
        out += bytes([STRUCTURE_OP]) + enc_vec(scene_point(rng))
        out += ray_through(structure1, rng) + ray_through(structure2, rng)
    return out


def write(directory, name, data):
    with open(os.path.join(directory, name), "wb") as f:
        f.write(data)


def main():
    # Output root: argv[1] (scripts/fuzz.sh passes its scratch corpus), else fuzz/corpus.
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")
    classify = os.path.join(root, "classify_rays")
    pose = os.path.join(root, "estimate_relative_pose")
    os.makedirs(classify, exist_ok=True)
    os.makedirs(pose, exist_ok=True)

    for s, name in enumerate(STRUCTURE_NAMES):
        write(classify, f"{name}_rays.bin", classify_seed(s, 0, 12, s))
        write(classify, f"{name}_plucker.bin", classify_seed(s, PLUCKER, 12, 100 + s))
    write(classify, "meet_two_lines_huge.bin", classify_seed(MEET_TWO_LINES, 0, 12, 1, scale=1e50))
    write(classify, "through_point_tiny.bin", classify_seed(THROUGH_POINT, 0, 12, 2, scale=1e-150))
    write(classify, "meet_line_far.bin", classify_seed(MEET_LINE, 0, 12, 3, scale=1e8))
    write(classify, "parallel_rescaled_negative.bin",
          classify_seed(PARALLEL, PLUCKER | RESCALE, 12, 9, line_scale=-1e-200))
    write(classify, "meet_two_lines_rescaled_huge.bin",
          classify_seed(MEET_TWO_LINES, PLUCKER | RESCALE, 12, 10, line_scale=1e100))
    # Lines whose |a| overflows (1e160) or underflows (1e-160) although every coordinate is finite.
    write(classify, "through_point_norm_overflows.bin",
          classify_seed(THROUGH_POINT, PLUCKER | RESCALE, 12, 11, line_scale=1e160))
    write(classify, "meet_line_norm_underflows.bin",
          classify_seed(MEET_LINE, PLUCKER | RESCALE, 12, 12, line_scale=1e-160))
    write(classify, "through_point_raw_line.bin",
          classify_seed(THROUGH_POINT, PLUCKER | RAW_LINE, 10, 7, raw_line=((1, 1, 1), (1, 1, 1))))
    # Six rays, then duplicates (op 0), re-parameterised copies (op 1) and perturbed copies (op 2).
    dup = classify_seed(MEET_LINE, 0, 6, 4)
    dup += bytes([0, 1, 0, 3, 1, 2]) + enc_double(2) + enc_double(3)
    dup += bytes([2, 4]) + enc_double(1e-12) + enc_vec((1, 0, 0)) + enc_vec((0, 1, 0))
    write(classify, "meet_line_duplicates.bin", dup)
    write(classify, "free_min_rays_6.bin", classify_seed(FREE, 0, 6, 5, options=1 << 6))
    write(classify, "invalid_tolerance.bin", classify_seed(FREE, 0, 10, 6, options=6))
    # Regressions of fixed findings (the unit tests in tests/classify/ are the real guards):
    # lines of a central camera scaled by 2^530 ~ 3.5e159, whose |a| overflows: exactly the same lines;
    write(classify, "regress_scale_2p530.bin",
          classify_seed(THROUGH_POINT, PLUCKER | RESCALE, 12, 13, line_scale=2.0 ** 530))
    # 9 copies of one line and 1 of another (two skew lines: degenerate, not axial);
    two_lines = bytes([0, 0]) + Geometry(FREE).encode() + bytes([3]) + enc_vec((1, 2, 3)) + enc_vec((0.5, -1, 2))
    two_lines += bytes([0, 0]) * 8 + bytes([3]) + enc_vec((-2, 1, 0)) + enc_vec((1, 1, -3))
    write(classify, "regress_two_skew_lines.bin", two_lines)
    # two finite slits 2e-8 apart with generic directions (the frame's y axis lost orthogonality);
    u, v = (0.6, -0.48, 0.64), (-0.28, 0.96, 0.0)
    w = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    wn = math.sqrt(sum(x * x for x in w))
    p = (0.3, 0.7, -0.2)
    q = tuple(p[i] + 2e-8 * w[i] / wn + 0.37 * v[i] for i in range(3))
    rng = random.Random(14)
    near = bytes([0, 0]) + Geometry(MEET_TWO_LINES, p, u, q, v).encode()
    for _ in range(12):
        near += bytes([STRUCTURE_OP]) + enc_vec(scene_point(rng)) + ray_through(MEET_TWO_LINES, rng)
    write(classify, "regress_slits_nearly_meeting.bin", near)
    # a line through the origin to within a subnormal moment, appended to a central camera's lines.
    write(classify, "regress_subnormal_moment.bin",
          classify_seed(THROUGH_POINT, PLUCKER | RAW_LINE, 12, 15,
                        raw_line=((-192, -128, -320), (-3.413527e-317, 5.120291e-317, 0))))
    # lines rescaled by 2^-1022 where a coordinate -(1 - 2^-53) times the scale rounds UP to the smallest
    # normal number (the rescaling is not exact although both values are normal): the fuzzer must not
    # demand bitwise equal results there. Raw rays (op 3: origin, direction) in the order fuzzing found them.
    below_one = -(1.0 - 2.0 ** -53)
    def raw_ray(origin, direction):
        return bytes([3]) + enc_vec(origin) + enc_vec(direction)
    rounds_up = bytes([0, PLUCKER | RESCALE]) + enc_double(2.0 ** -1022) + Geometry(FREE).encode()
    rounds_up += raw_ray((0, 0, 0), (below_one, 16, 0)) * 5
    rounds_up += raw_ray((0, 2, 2), (-3, 0, 0)) + raw_ray((3, 1, 8), (0, 4, -6))
    rounds_up += raw_ray((0, 0, 0), (below_one, 16, 0))
    write(classify, "regress_rescale_rounds_to_min_normal.bin", rounds_up)
    with_nan = classify_seed(THROUGH_POINT, 0, 10, 8)
    write(classify, "nan_point.bin", with_nan + bytes([STRUCTURE_OP]) + enc_vec((float("nan"), 0, 5)) + enc_double(1))

    pairs = [(FREE, FREE), (THROUGH_POINT, THROUGH_POINT), (PARALLEL, PARALLEL), (MEET_LINE, MEET_LINE),
             (PERPENDICULAR, PERPENDICULAR), (MEET_TWO_LINES, MEET_TWO_LINES),
             (MEET_LINE_AND_INFINITE, MEET_LINE_AND_INFINITE), (THROUGH_POINT, MEET_LINE)]
    for s1, s2 in pairs:
        name = STRUCTURE_NAMES[s1] if s1 == s2 else f"{STRUCTURE_NAMES[s1]}_{STRUCTURE_NAMES[s2]}"
        write(pose, f"{name}_detect.bin", pose_seed(s1, s2, 40, s1))
    for c in range(7):  # forced class c (CameraClass order), on rays of the matching structure
        structure = [THROUGH_POINT, PARALLEL, MEET_LINE, PERPENDICULAR, MEET_TWO_LINES, MEET_LINE_AND_INFINITE,
                     FREE][c]
        write(pose, f"forced_class_{c}.bin", pose_seed(structure, structure, 40, 10 + c, class_byte=c))
    write(pose, "free_outliers.bin", pose_seed(FREE, FREE, 60, 20, outliers=8))
    write(pose, "xslit_parameters_unknown.bin", pose_seed(MEET_TWO_LINES, MEET_TWO_LINES, 40, 21, class_byte=7 | 8))
    write(pose, "sizes_differ.bin", pose_seed(FREE, FREE, 30, 22, flags=1))
    write(pose, "invalid_tolerance.bin", pose_seed(FREE, FREE, 30, 23, class_byte=7 | (3 << 4)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
