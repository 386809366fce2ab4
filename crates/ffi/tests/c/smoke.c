/* The C ABI from C: the default head, posed 6+12E, must raise both mouth corners (iBUG-68
 * landmarks 48 and 54, y up) above neutral; bad notation must give TENSION_STATUS_NOTATION with
 * its place in the message, a short buffer TENSION_STATUS_BUFFER_TOO_SMALL.
 * Built and run by crates/ffi/tests/hosts.rs against include/tension.h and libtension_ffi.a:
 *   cc -std=c99 -Wall -Wextra -Werror -I include crates/ffi/tests/c/smoke.c \
 *      target/debug/libtension_ffi.a -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc -o smoke && ./smoke [resolution]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tension.h"

#define CHECK(call)                                                                      \
    do {                                                                                 \
        TensionStatus status_ = (call);                                                  \
        if (status_ != TENSION_STATUS_OK) {                                              \
            fprintf(stderr, "%s failed: %s: %s\n", #call, tension_status_name(status_),  \
                    tension_last_error());                                               \
            return 1;                                                                    \
        }                                                                                \
    } while (0)

int main(int argc, char **argv) {
    size_t resolution = argc > 1 ? (size_t)strtoul(argv[1], NULL, 10) : TENSION_DEFAULT_RESOLUTION;
    if (tension_abi_version() != TENSION_ABI_VERSION) {
        fprintf(stderr, "ABI %u, header %u\n", tension_abi_version(), (unsigned)TENSION_ABI_VERSION);
        return 1;
    }

    TensionFace *face = NULL;
    CHECK(tension_face_new_default(resolution, &face));
    size_t vertices = 0;
    CHECK(tension_face_vertex_count(face, &vertices));

    float neutral[3 * TENSION_LANDMARK_COUNT];
    float posed[3 * TENSION_LANDMARK_COUNT];
    CHECK(tension_face_landmark_positions(face, neutral, 3 * TENSION_LANDMARK_COUNT));
    uint32_t increments = 0;
    CHECK(tension_face_pose(face, "6+12E", &increments));
    CHECK(tension_face_landmark_positions(face, posed, 3 * TENSION_LANDMARK_COUNT));

    /* The skin, as a renderer would upload it. */
    float *positions = malloc(3 * vertices * sizeof(float));
    float *normals = malloc(3 * vertices * sizeof(float));
    if (positions == NULL || normals == NULL) {
        return 1;
    }
    CHECK(tension_face_positions(face, positions, 3 * vertices));
    CHECK(tension_face_normals(face, normals, 3 * vertices));

    float right = posed[3 * 48 + 1] - neutral[3 * 48 + 1];
    float left = posed[3 * 54 + 1] - neutral[3 * 54 + 1];
    printf("vertices %zu increments %u corner rise right %.3f cm left %.3f cm\n", vertices, increments, right,
           left);
    if (!(right > 0.2f && left > 0.2f)) {
        fprintf(stderr, "the mouth corners did not rise\n");
        return 1;
    }

    /* Refusals: a code and a message with the place. */
    if (tension_face_pose(face, "6+12X", NULL) != TENSION_STATUS_NOTATION ||
        strstr(tension_last_error(), "at byte 2") == NULL) {
        fprintf(stderr, "bad notation not refused: %s\n", tension_last_error());
        return 1;
    }
    printf("refused: %s\n", tension_last_error());
    if (tension_face_positions(face, positions, 3 * vertices - 1) != TENSION_STATUS_BUFFER_TOO_SMALL) {
        fprintf(stderr, "a short buffer was not refused\n");
        return 1;
    }
    if (tension_face_pose(NULL, "12", NULL) != TENSION_STATUS_NULL_POINTER) {
        fprintf(stderr, "a null face was not refused\n");
        return 1;
    }

    free(positions);
    free(normals);
    tension_face_free(face);
    printf("ok\n");
    return 0;
}
