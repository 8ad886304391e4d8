/*
 * header_c99.c - tearcloth.h must compile as strict C99 (-std=c99 -pedantic
 * -Wall -Wextra -Werror) and its functions must link and run from C.
 * Built as capi_c99_check; exits 0 on success. The backend comes from
 * TC_TEST_BACKEND ("cpu", the default, or "cuda"), as in the C++ suite.
 */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tearcloth.h"

static int failures = 0;

#define EXPECT(cond)                                                          \
    do {                                                                      \
        if (!(cond)) {                                                        \
            fprintf(stderr, "%s:%d: EXPECT(%s) failed (tc_last_error: %s)\n", \
                    __FILE__, __LINE__, #cond, tc_last_error());              \
            ++failures;                                                       \
        }                                                                     \
    } while (0)

static tc_backend test_backend(void) {
    const char* e = getenv("TC_TEST_BACKEND");
    if (e && (strcmp(e, "cuda") == 0 || strcmp(e, "CUDA") == 0)) return TC_BACKEND_CUDA;
    return TC_BACKEND_CPU;
}

int main(void) {
    tc_context_desc cd;
    tc_cloth_desc d;
    tc_grid_desc g;
    tc_context* ctx = NULL;
    tc_cloth* cloth = NULL;
    tc_backend backend = TC_BACKEND_AUTO;
    uint32_t vertices = 0, index_count = 0, pieces = 0;
    char name[256];
    float* xyz;
    const float target[3] = {1.0f, 1.0f, 0.0f}; /* vertex 24 of the 4x4 grid rests here */

    EXPECT(tc_version() == (((uint32_t)TC_VERSION_MAJOR << 16) | ((uint32_t)TC_VERSION_MINOR << 8) |
                            (uint32_t)TC_VERSION_PATCH));
    EXPECT(tc_status_string(TC_OK) != NULL && tc_status_string(TC_OK)[0] != '\0');
    EXPECT(tc_status_string(TC_ERROR_INTERNAL) != NULL);
    EXPECT(tc_last_error() != NULL);

    tc_context_desc_default(&cd);
    tc_cloth_desc_init(&d, sizeof d);
    tc_grid_desc_default(&g);
    EXPECT(cd.struct_size == sizeof(tc_context_desc));
    EXPECT(d.struct_size == sizeof(tc_cloth_desc));
    EXPECT(g.struct_size == sizeof(tc_grid_desc));
    tc_context_desc_default(NULL);
    tc_cloth_desc_default(NULL);
    tc_context_desc_init(NULL, 0);
    tc_grid_desc_init(NULL, 0);
    tc_cloth_desc_init(NULL, 0);
    tc_grid_desc_default(NULL);

    EXPECT(tc_context_create(NULL, NULL) == TC_ERROR_NULL_POINTER);

    cd.backend = test_backend();
    cd.cpu_thread_count = 2;
    EXPECT(tc_context_create(&cd, &ctx) == TC_OK);
    if (!ctx) return 1;
    EXPECT(tc_context_backend(ctx, &backend) == TC_OK && backend == cd.backend);
    EXPECT(tc_context_device_name(ctx, name, (uint32_t)sizeof name) == TC_OK && name[0] != '\0');

    g.res_u = 4;
    g.res_v = 4;
    EXPECT(tc_cloth_create_grid(ctx, &d, &g, &cloth) == TC_OK);
    if (cloth) {
        EXPECT(tc_cloth_counts(cloth, &vertices, &index_count) == TC_OK);
        EXPECT(vertices == 25u && index_count == 96u);
        EXPECT(tc_cloth_pin(cloth, 24u, target) == TC_OK);
        EXPECT(tc_cloth_step(cloth, 1.0f / 60.0f) == TC_OK);
        EXPECT(tc_cloth_step(cloth, 0.0f) == TC_ERROR_INVALID_ARGUMENT);
        EXPECT(tc_last_error()[0] != '\0');
        xyz = (float*)malloc(3u * vertices * sizeof(float));
        EXPECT(xyz != NULL);
        if (xyz) {
            EXPECT(tc_cloth_read_positions(cloth, xyz, vertices) == TC_OK);
            EXPECT(xyz[3 * 24] == target[0] && xyz[3 * 24 + 1] == target[1] && xyz[3 * 24 + 2] == target[2]);
            free(xyz);
        }
        EXPECT(tc_cloth_piece_count(cloth, &pieces) == TC_OK && pieces == 1u);
        tc_cloth_destroy(cloth);
        EXPECT(tc_cloth_counts(cloth, &vertices, &index_count) == TC_ERROR_INVALID_HANDLE);
    }
    tc_context_destroy(ctx);
    tc_context_destroy(NULL);

    if (failures) {
        fprintf(stderr, "capi_c99_check: %d failure(s)\n", failures);
        return 1;
    }
    printf("capi_c99_check: OK (tearcloth %u.%u.%u)\n", (unsigned)(tc_version() >> 16),
           (unsigned)((tc_version() >> 8) & 0xffu), (unsigned)(tc_version() & 0xffu));
    return 0;
}
