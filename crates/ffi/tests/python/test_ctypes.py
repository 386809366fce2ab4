"""The C ABI from Python through ctypes: the default head, posed 6+12E, must raise both mouth
corners (iBUG-68 landmarks 48 and 54, y up) above neutral; a bad notation must give
TENSION_STATUS_NOTATION with its place in the message.

Run by crates/ffi/tests/hosts.rs:
    python3 crates/ffi/tests/python/test_ctypes.py target/debug/libtension_ffi.so [resolution]
"""

import ctypes
import sys

OK, NULL_POINTER, BUFFER_TOO_SMALL, NOTATION = 0, 1, 2, 5
LANDMARKS = 68
ABI_VERSION = 1


def load(path):
    lib = ctypes.CDLL(path)
    face_p = ctypes.c_void_p
    floats = ctypes.POINTER(ctypes.c_float)
    lib.tension_abi_version.restype = ctypes.c_uint32
    lib.tension_last_error.restype = ctypes.c_char_p
    lib.tension_status_name.restype = ctypes.c_char_p
    lib.tension_status_name.argtypes = [ctypes.c_int32]
    lib.tension_face_new_default.argtypes = [ctypes.c_size_t, ctypes.POINTER(face_p)]
    lib.tension_face_new_default.restype = ctypes.c_int
    lib.tension_face_vertex_count.argtypes = [face_p, ctypes.POINTER(ctypes.c_size_t)]
    lib.tension_face_vertex_count.restype = ctypes.c_int
    lib.tension_face_pose.argtypes = [face_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_uint32)]
    lib.tension_face_pose.restype = ctypes.c_int
    lib.tension_face_landmark_positions.argtypes = [face_p, floats, ctypes.c_size_t]
    lib.tension_face_landmark_positions.restype = ctypes.c_int
    lib.tension_face_positions.argtypes = [face_p, floats, ctypes.c_size_t]
    lib.tension_face_positions.restype = ctypes.c_int
    lib.tension_face_free.argtypes = [face_p]
    lib.tension_face_free.restype = None
    return lib


def check(lib, status, what):
    if status != OK:
        name = lib.tension_status_name(status).decode()
        raise SystemExit("%s failed: %s: %s" % (what, name, lib.tension_last_error().decode()))


def landmarks(lib, face):
    buf = (ctypes.c_float * (3 * LANDMARKS))()
    check(lib, lib.tension_face_landmark_positions(face, buf, len(buf)), "tension_face_landmark_positions")
    return [tuple(buf[3 * i : 3 * i + 3]) for i in range(LANDMARKS)]


def main():
    lib = load(sys.argv[1])
    resolution = int(sys.argv[2]) if len(sys.argv) > 2 else 7000
    assert lib.tension_abi_version() == ABI_VERSION, lib.tension_abi_version()

    face = ctypes.c_void_p()
    check(lib, lib.tension_face_new_default(resolution, ctypes.byref(face)), "tension_face_new_default")
    try:
        neutral = landmarks(lib, face)
        increments = ctypes.c_uint32()
        check(lib, lib.tension_face_pose(face, b"6+12E", ctypes.byref(increments)), "tension_face_pose")
        posed = landmarks(lib, face)
        right = posed[48][1] - neutral[48][1]
        left = posed[54][1] - neutral[54][1]
        print("increments %d corner rise right %.3f cm left %.3f cm" % (increments.value, right, left))
        assert right > 0.2 and left > 0.2, "the mouth corners did not rise"

        status = lib.tension_face_pose(face, b"6+12X", None)
        message = lib.tension_last_error().decode()
        assert status == NOTATION and "at byte 2" in message, (status, message)
        print("refused:", message)

        count = ctypes.c_size_t()
        check(lib, lib.tension_face_vertex_count(face, ctypes.byref(count)), "tension_face_vertex_count")
        buf = (ctypes.c_float * (3 * count.value))()
        assert lib.tension_face_positions(face, buf, len(buf) - 1) == BUFFER_TOO_SMALL
        assert all(v == 0.0 for v in buf), "a refused call writes nothing"
        assert lib.tension_face_pose(None, b"12", None) == NULL_POINTER
    finally:
        lib.tension_face_free(face)
    print("ok")


if __name__ == "__main__":
    main()
