/* hello.c - the getting-started program (docs/getting-started-c.md), in C99
 * and the public header only: a cloth hangs from its top edge, a knife is
 * dragged across it one short segment a frame, the lower half falls away.
 * Each frame reads what a renderer needs in one call and re-reads the index
 * buffer only when the topology changed. Writes hello.obj (or argv[1]).
 * Exits 1 unless the cloth ends in two pieces. */
#include <stdio.h>
#include <stdlib.h>
#include <tearcloth.h>

#define RES 32               /* quads a side */
#define NV ((RES + 1) * (RES + 1))
#define CAP_V (4 * NV)       /* room for the vertices cuts add */
#define CAP_I (4 * 6 * RES * RES)

static int check(tc_status s, const char* what) {
    if (s != TC_OK) fprintf(stderr, "%s: %s: %s\n", what, tc_status_string(s), tc_last_error());
    return s == TC_OK;
}

int main(int argc, char** argv) {
    static float xyz[3 * CAP_V], nrm[3 * CAP_V], uv[2 * CAP_V];
    static uint32_t idx[CAP_I], top[RES + 1];
    static float targets[3 * (RES + 1)];
    const char* out = argc > 1 ? argv[1] : "hello.obj";
    tc_context* ctx = NULL;
    tc_cloth* cloth = NULL;
    tc_grid_desc grid;
    tc_mesh_buffers mesh;
    uint32_t nv = 0, ni = 0, version = 0, seen_version = ~0u, pieces = 0, i;
    int frame;

    if (!check(tc_context_create(NULL, &ctx), "tc_context_create")) return 1;
    tc_grid_desc_default(&grid); /* 1 m x 1 m in the XY plane, from the origin */
    grid.res_u = grid.res_v = RES;
    if (!check(tc_cloth_create_grid(ctx, NULL, &grid, &cloth), "tc_cloth_create_grid")) return 1;

    for (i = 0; i <= RES; ++i) { /* the top row, vertex (i, RES), held where it is */
        top[i] = RES * (RES + 1) + i;
        targets[3 * i] = (float)i / RES;
        targets[3 * i + 1] = 1.0f;
        targets[3 * i + 2] = 0.0f;
    }
    check(tc_cloth_set_pins(cloth, top, targets, RES + 1), "tc_cloth_set_pins");

    tc_mesh_buffers_init(&mesh, sizeof mesh);
    mesh.vertex_capacity = CAP_V;
    mesh.positions_xyz = xyz;
    mesh.normals_xyz = nrm;
    mesh.uvs = uv;
    for (frame = 0; frame < 84; ++frame) {
        if (frame >= 30 && frame < 70) {
            /* the knife: 40 segments across at y = 0.45, one a frame, each
             * starting where the last ended (world space, blade along z) */
            const float x0 = -0.05f + 1.1f * (frame - 30) / 40.0f, x1 = -0.05f + 1.1f * (frame - 29) / 40.0f;
            const float seg[6] = {x0, 0.45f, 0.0f, x1, 0.45f, 0.0f}, blade[3] = {0.0f, 0.0f, 0.3f};
            check(tc_cloth_cut_rest(cloth, seg, 2, blade, NULL), "tc_cloth_cut_rest");
        }
        if (!check(tc_cloth_step(cloth, 1.0f / 60.0f), "tc_cloth_step")) break;
        if (!check(tc_cloth_read_mesh(cloth, &mesh, &nv, &ni, &version), "tc_cloth_read_mesh")) break;
        if (version != seen_version) { /* a cut, tear or melt: upload new indices */
            if (!check(tc_cloth_read_indices(cloth, idx, CAP_I), "tc_cloth_read_indices")) break;
            seen_version = version;
        }
    }
    check(tc_cloth_piece_count(cloth, &pieces), "tc_cloth_piece_count");
    printf("hello: %u vertices, %u faces, %u pieces after 84 frames (1.4 s)\n", nv, ni / 3, pieces);

    {
        FILE* f = fopen(out, "w");
        if (f) {
            for (i = 0; i < nv; ++i) fprintf(f, "v %g %g %g\n", xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
            for (i = 0; i < nv; ++i) fprintf(f, "vt %g %g\n", uv[2 * i], uv[2 * i + 1]);
            for (i = 0; i + 2 < ni; i += 3)
                fprintf(f, "f %u/%u %u/%u %u/%u\n", idx[i] + 1, idx[i] + 1, idx[i + 1] + 1, idx[i + 1] + 1,
                        idx[i + 2] + 1, idx[i + 2] + 1);
            fclose(f);
        }
    }
    tc_context_destroy(ctx); /* and its cloth */
    return pieces == 2 ? 0 : 1;
}
