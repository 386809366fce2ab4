#!/usr/bin/env python3
"""Writes LiteRT's outputs of MediaPipe's face models for the vision crate's parity test.

Feeds each model the pseudo-random image that `crates/vision/tests/models.rs` generates (the same
linear congruential generator: x <- 1664525 x + 1013904223 mod 2^32 from seed 12345, a value
(x >> 8) / 2^24 per channel, scaled to [-1, 1] for the detector and kept in [0, 1] for the face
mesh), runs Google's own interpreter (LiteRT, `pip install ai-edge-litert==2.4.1`; a tool, not a
dependency of the product) and writes every output as little-endian f32 to
`crates/vision/tests/data/`.

    python3 tools/litert_reference.py
"""

import os

import numpy as np
from ai_edge_litert.interpreter import Interpreter

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
MODELS = os.path.join(ROOT, "assets", "models", "mediapipe")
OUT = os.path.join(ROOT, "crates", "vision", "tests", "data")


def lcg_image(side: int, seed: int = 12345) -> np.ndarray:
    x = seed
    values = np.empty(side * side * 3, dtype=np.float64)
    for i in range(values.size):
        x = (1664525 * x + 1013904223) % 2**32
        values[i] = (x >> 8) / 2**24
    return values.reshape(1, side, side, 3)


def main() -> None:
    os.makedirs(OUT, exist_ok=True)
    for model, stem, side, scale in [
        ("face_detection_short_range.tflite", "detector", 128, lambda v: 2.0 * v - 1.0),
        ("face_landmark.tflite", "mesh", 192, lambda v: v),
    ]:
        it = Interpreter(model_path=os.path.join(MODELS, model))
        it.allocate_tensors()
        image = scale(lcg_image(side)).astype(np.float32)
        it.set_tensor(it.get_input_details()[0]["index"], image)
        it.invoke()
        for k, o in enumerate(it.get_output_details()):
            y = it.get_tensor(o["index"]).astype("<f4")
            path = os.path.join(OUT, f"{stem}_out{k}.bin")
            y.tofile(path)
            print(f"{path}: {o['name']} {list(y.shape)}")


if __name__ == "__main__":
    main()
