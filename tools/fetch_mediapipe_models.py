#!/usr/bin/env python3
"""Fetches MediaPipe's face detector and face mesh models for `crates/vision` from PyPI.

The models ship inside the `mediapipe` wheel (Apache-2.0). This script downloads that one wheel
with pip (no install, no dependencies), checks the wheel's SHA-256 against the pinned value,
extracts the two `.tflite` files and the licence, checks their SHA-256 as well, and writes them to
`assets/models/mediapipe/` (each file written beside its final name, then renamed, so a failed run
leaves nothing half-written). Nothing is downloaded at build or run time: the files live in the
repository, and this script is how they got there.

    python3 tools/fetch_mediapipe_models.py            # fetch, verify, write
    python3 tools/fetch_mediapipe_models.py --check    # only verify the files in the repository
"""

import os

from wheel_files import run

VERSION = "0.10.21"
WHEEL = f"mediapipe-{VERSION}-cp311-cp311-manylinux_2_28_x86_64.whl"
WHEEL_SHA256 = "05dc4a9e593655a79558d05d6227d31018c2537a4bd3362b51e230cf22aecfe3"

# (path inside the wheel, file name in the repository, size in bytes, SHA-256)
FILES = [
    (
        "mediapipe/modules/face_detection/face_detection_short_range.tflite",
        "face_detection_short_range.tflite",
        229_714,
        "bbff11cebd1eb27a1e004cae0b0e63ec8c551cbf34a4451148b4908b8db3eca8",
    ),
    (
        "mediapipe/modules/face_landmark/face_landmark.tflite",
        "face_landmark.tflite",
        1_242_398,
        "1055cb9d4a9ca8b8c688902a3a5194311138ba256bcc94e336d8373a5f30c814",
    ),
    (
        f"mediapipe-{VERSION}.dist-info/LICENSE",
        "LICENSE",
        12_331,
        "8707eef0533987efc5b155d64761eeb6e20793f50b9bd1a68dad1cf4719d0ed8",
    ),
]

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets", "models", "mediapipe")


if __name__ == "__main__":
    run(__doc__, "fetch_mediapipe_models", f"mediapipe=={VERSION}", "manylinux_2_28_x86_64", WHEEL, WHEEL_SHA256, FILES, OUT)
