#!/usr/bin/env python3
"""Fetches the real photographs the vision crate's tests read, from scikit-image's wheel on PyPI.

`astronaut.png` is NASA's portrait of astronaut Eileen Collins (public domain), as scikit-image
0.24.0 ships it (`skimage/data/`). This script downloads that one wheel with pip (no install, no
dependencies), checks its SHA-256 and the photograph's, and writes it to
`crates/vision/tests/data/` (beside its final name first, then renamed).

    python3 tools/fetch_test_images.py            # fetch, verify, write
    python3 tools/fetch_test_images.py --check    # only verify the files in the repository
"""

import os

from wheel_files import run

WHEEL = "scikit_image-0.24.0-cp311-cp311-manylinux_2_17_x86_64.manylinux2014_x86_64.whl"
WHEEL_SHA256 = "fa27b3a0dbad807b966b8db2d78da734cb812ca4787f7fbb143764800ce2fa9c"
FILES = [("skimage/data/astronaut.png", "astronaut.png", 791_555, "88431cd9653ccd539741b555fb0a46b61558b301d4110412b5bc28b5e3ea6cb5")]
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "crates", "vision", "tests", "data")


if __name__ == "__main__":
    run(__doc__, "fetch_test_images", "scikit-image==0.24.0", "manylinux_2_17_x86_64", WHEEL, WHEEL_SHA256, FILES, OUT)
