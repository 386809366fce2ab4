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

import argparse
import hashlib
import os
import subprocess
import sys
import tempfile
import zipfile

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


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def check(data: bytes, name: str, size: int, digest: str) -> None:
    if len(data) != size or sha256(data) != digest:
        sys.exit(
            f"fetch_mediapipe_models: {name}: {len(data)} bytes, sha256 {sha256(data)}; "
            f"expected {size} bytes, sha256 {digest}"
        )


def verify_repository() -> None:
    for _, name, size, digest in FILES:
        path = os.path.join(OUT, name)
        try:
            with open(path, "rb") as f:
                check(f.read(), path, size, digest)
        except OSError as e:
            sys.exit(f"fetch_mediapipe_models: {path}: {e.strerror}")
    print(f"fetch_mediapipe_models: {len(FILES)} files in {os.path.normpath(OUT)} match their pinned hashes")


def fetch() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [
            sys.executable, "-m", "pip", "download", f"mediapipe=={VERSION}", "--no-deps",
            "--only-binary=:all:", "--platform", "manylinux_2_28_x86_64", "--python-version", "3.11",
            "--implementation", "cp", "--abi", "cp311", "-d", tmp, "--quiet",
        ]
        subprocess.run(cmd, check=True)
        wheel = os.path.join(tmp, WHEEL)
        with open(wheel, "rb") as f:
            check(f.read(), WHEEL, os.path.getsize(wheel), WHEEL_SHA256)
        with zipfile.ZipFile(wheel) as z:
            blobs = [(name, z.read(inner), size, digest) for inner, name, size, digest in FILES]
    for name, data, size, digest in blobs:
        check(data, name, size, digest)
    os.makedirs(OUT, exist_ok=True)
    for name, data, _, _ in blobs:
        path = os.path.join(OUT, name)
        with open(path + ".part", "wb") as f:
            f.write(data)
        os.replace(path + ".part", path)
    verify_repository()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only verify the files already in the repository")
    args = parser.parse_args()
    verify_repository() if args.check else fetch()


if __name__ == "__main__":
    main()
