/* Shared by the OpenCL kernels and the host: the layouts that cross the boundary.
 *
 * Both compilers read this file. OpenCL C sees float4 and uint; the host sees cl_float4 and
 * cl_uint through the typedefs below, so a struct has one definition and one layout. Every
 * field is a float4 (16 bytes) so no compiler can pad differently. The host prepends this
 * file to each kernel source when it builds a program, so the .cl files do not #include it.
 */
#ifndef PHONGCL_SHARED_H
#define PHONGCL_SHARED_H

#ifdef __OPENCL_C_VERSION__
typedef float4 phongcl_float4;
typedef float16 phongcl_float16;
typedef uint4 phongcl_uint4;
typedef uint phongcl_uint;
#else
#include <CL/cl_platform.h>
typedef cl_float4 phongcl_float4;
typedef cl_float16 phongcl_float16;
typedef cl_uint4 phongcl_uint4;
typedef cl_uint phongcl_uint;
#endif

/* How the shading and packing kernels cut the frame: each work-item takes this many
 * neighbouring pixels (of the row-major planes), one per vector lane, and the host launches
 * groups of PHONGCL_WORK_GROUP_SIZE work-items unless told otherwise. */
#define PHONGCL_PIXELS_PER_ITEM 16u
#define PHONGCL_WORK_GROUP_SIZE 64u

/* The material index of a pixel no surface covers. */
#define PHONGCL_BACKGROUND 0xFFFFFFFFu

/* Which G-buffer entries the shaders light. Both the kernels and the reference test the raw
 * values against these bounds, so they agree on every pixel whatever the G-buffer holds:
 * a normal is usable when every component lies within +-PHONGCL_NORMAL_MAX and the largest
 * is at least PHONGCL_NORMAL_MIN (its squared length then neither overflows nor underflows
 * in float); a position is usable when every component lies within +-PHONGCL_POSITION_MAX
 * (squared distances to the lights stay finite). A pixel failing either test gets emission
 * and global ambient only, depth-cued as if at the far plane. Under a local viewer, a
 * position whose components all lie within +-PHONGCL_AT_EYE is at the eye, and V falls back
 * to (0,0,1). NaN fails every comparison, so it is never usable. */
#define PHONGCL_NORMAL_MIN 0x1p-40f
#define PHONGCL_NORMAL_MAX 0x1p+40f
#define PHONGCL_POSITION_MAX 0x1p+60f
#define PHONGCL_AT_EYE 0x1p-40f

/* The largest attenuation factor: 1/(kc + kl*d + kq*d^2) grows without bound as a light with
 * kc = 0 nears the surface, and both shaders cap it here so sums stay finite in float. */
#define PHONGCL_ATTENUATION_MAX 0x1p+64f

/* A light, moved into eye space by the host. */
typedef struct {
    phongcl_float4 position;       /* xyz eye space; w = 0: xyz is the unit direction toward the light; w = 1: a point */
    phongcl_float4 ambient;        /* rgb; a unused */
    phongcl_float4 diffuse;        /* rgb; a unused */
    phongcl_float4 specular;       /* rgb; a unused */
    phongcl_float4 spot;           /* xyz: unit spot direction, eye space; w: cos(cutoff), -2 when the cutoff is 180 */
    phongcl_float4 attenuation;    /* x kc, y kl, z kq, w spot exponent */
} PhongclLight;

/* A material with any color-material substitution already applied by the host. */
typedef struct {
    phongcl_float4 ambient;        /* rgb ka; a unused */
    phongcl_float4 diffuse;        /* rgb kd; a unused */
    phongcl_float4 specular;       /* rgb ks; a: shininess q */
    phongcl_float4 emission;       /* rgb e; a unused */
} PhongclMaterial;

/* The scalars of one shading launch, passed by value as one kernel argument. The host
 * fills them in host/shading/kernel_plan.cpp; the comments say which rewrite of the equation
 * each field carries (each is a named, unit-tested function there). */
typedef struct {
    phongcl_float4 global_ambient;   /* rgb: the light model's ambient */
    phongcl_float4 folded_ambient;   /* rgb: global ambient + the ambient of every light whose att*spot the kernel treats as 1 */
    phongcl_float4 background;       /* rgb: where no surface covers the pixel */
    phongcl_float4 depth_cue;        /* s0 = x + y*pos_z held to [z, w]: the depth cue rewritten as one fma */
    phongcl_float4 depth_cue_color;  /* rgb: C_atm */
    phongcl_float4 distances;        /* x: the far plane's eye-space distance (unusable pixels are cued there) */
    phongcl_uint4 light_counts;      /* x directional, y point, z spot: the lights array holds them in that order */
    phongcl_uint4 sizes;             /* x pixels, y materials */
    phongcl_uint4 tiles;             /* light lists: x frame width, y tile width, z tile height (pixels), w tiles across */
} PhongclShadingParameters;

/* The argument list every shading kernel takes, in this order (the host sets them by these
 * indices; kernels/lanes.cl spells the same list as SHADING_KERNEL_PARAMETERS). */
enum PhongclShadingArgument {
    PHONGCL_ARG_POS_X, PHONGCL_ARG_POS_Y, PHONGCL_ARG_POS_Z,
    PHONGCL_ARG_NORMAL_X, PHONGCL_ARG_NORMAL_Y, PHONGCL_ARG_NORMAL_Z,
    PHONGCL_ARG_MATERIAL_INDEX,
    PHONGCL_ARG_LIGHTS, PHONGCL_ARG_MATERIALS, PHONGCL_ARG_POWER_TABLES,
    PHONGCL_ARG_PARAMETERS,
    PHONGCL_ARG_OUT_R, PHONGCL_ARG_OUT_G, PHONGCL_ARG_OUT_B,
    PHONGCL_ARG_UNCLAMPED_R, PHONGCL_ARG_UNCLAMPED_G, PHONGCL_ARG_UNCLAMPED_B,
    PHONGCL_ARG_OUT_RGBA8,
    PHONGCL_ARG_TILE_RANGES, PHONGCL_ARG_TILE_LIGHTS, PHONGCL_ARG_TILE_MIDPOINTS,
    PHONGCL_ARG_COUNT
};

/* The clamp shortcut (PHONGCL_CLAMP_SHORTCUT, kernels/shade_phong.cl): a work-item looks
 * whether all its lit pixels have saturated every channel each time this many more lights have
 * been summed, before summing the next. A -D may set another count, for measurements. */
#ifndef PHONGCL_CLAMP_CHECK_LIGHTS
#define PHONGCL_CLAMP_CHECK_LIGHTS 16u
#endif

/* Light culling (host/shading/light_culling.h). A work-item belongs to the tile of its first
 * pixel; under PHONGCL_LIGHT_LISTS it sums only its tile's lights: tile_ranges[tile] =
 * (start, directional, point, spot counts) into tile_lights, which holds indices into the
 * lights array, ascending within each kind, so the sums keep the dense kernel's order.
 * Under PHONGCL_DROPPED_MIDPOINT (an error budget above 0) tile_midpoints[tile].xyz is the
 * middle of the range [A, B] that what the tile's dropped lights add at a lit pixel lies in,
 * per channel (A and B the sums of their lower and upper bounds): adding it leaves an error of
 * at most (B − A)/2 (light_culling.h). */
/* 32: measured against 16, 48 and 64 on the benchmark's many-light scenes, a 32-pixel tile
 * keeps more lights than a 16-pixel one but costs a quarter of the bounds and selections,
 * which pays more (bench/NOTES.md, "Binning by whole tiles, and the tile size"). */
#define PHONGCL_TILE_SIZE 32u

/* What bound_work_items (kernels/shade_phong.cl) records of one work-item's lit pixels, the
 * pixels the kernel lights rather than giving them emission and global ambient only. */
typedef struct {
    phongcl_float4 position_min;  /* xyz eye space; w: 1 when some pixel is lit, 0 when none is */
    phongcl_float4 position_max;  /* xyz */
    phongcl_float4 normal_min;    /* xyz of the normals as the kernel normalizes them; w: the least N·P (P the position) */
    phongcl_float4 normal_max;    /* xyz; w: the largest N·P */
    phongcl_float4 ambient_max;   /* rgb: the largest ka of the pixels' materials */
    phongcl_float4 diffuse_max;   /* rgb: kd */
    phongcl_float4 specular_max;  /* rgb: ks; w: the smallest shininess of a material with ks != 0 (Inf if none) */
    phongcl_float4 mirror_min;    /* xyz of M = 2(N·V)N − V, the view mirrored (R·V = L·M); w: the least M·P */
    phongcl_float4 mirror_max;    /* xyz */
    phongcl_float4 diffuse_min;   /* rgb: the least kd of the pixels' materials (a lower bound's) */
} PhongclItemBounds;

enum PhongclBoundsArgument {
    PHONGCL_BOUNDS_ARG_POS_X, PHONGCL_BOUNDS_ARG_POS_Y, PHONGCL_BOUNDS_ARG_POS_Z,
    PHONGCL_BOUNDS_ARG_NORMAL_X, PHONGCL_BOUNDS_ARG_NORMAL_Y, PHONGCL_BOUNDS_ARG_NORMAL_Z,
    PHONGCL_BOUNDS_ARG_MATERIAL_INDEX, PHONGCL_BOUNDS_ARG_MATERIALS, PHONGCL_BOUNDS_ARG_PARAMETERS,
    PHONGCL_BOUNDS_ARG_OUT,
    PHONGCL_BOUNDS_ARG_TILE_GRID, PHONGCL_BOUNDS_ARG_TILE_COUNT,  /* bound_tiles only */
    PHONGCL_BOUNDS_ARG_COUNT
};

/* The binning's bounds in float (kernels/bound_tile_lights.cl; host/shading/cl_light_bounder.cpp
 * fills these from host/shading/light_bounds.h's PreparedTile and the lights, rounding every
 * value outward: cosines and offsets down, sines, chords, radii and slacks up). */
typedef struct {
    phongcl_float4 lo;             /* xyz: the box of the lit positions */
    phongcl_float4 hi;             /* xyz; w: the radius of the box's sphere */
    phongcl_float4 center;         /* xyz; w: the slack on N·P and M·P */
    phongcl_float4 normals;        /* xyz: the normal cone's axis; w: its cosine */
    phongcl_float4 normals_more;   /* x: its sine; y: |N − axis| for every N; z: axis·c − min N·P (c: center.xyz), rounded up; w: 1 when it holds every direction */
    phongcl_float4 mirrors;        /* the same for M = 2(N·V)N − V */
    phongcl_float4 mirrors_more;
    phongcl_float4 ka;             /* rgb: the largest of the pixels' materials; w: the floor of their smallest shininess */
    phongcl_float4 kd;             /* rgb; w: 1 when the cones are worked out for lights at any distance (spread normals or mirrors) */
    phongcl_float4 ks;             /* rgb; w: unused */
    phongcl_float4 kd_min;         /* rgb: the least kd; w: axis·c − max N·P (the normal cone's axis), rounded down */
} PhongclCullTile;

/* Sixteen positional lights, one per lane; lanes past the set's end have zero colours. */
typedef struct {
    phongcl_float16 x, y, z;          /* eye-space position */
    phongcl_float16 distance;         /* |position|, rounded up */
    phongcl_float16 kc, kl, kq;
    phongcl_float16 spot_x, spot_y, spot_z, spot_cos;
    phongcl_float16 spot_exponent;    /* the floor of the exponent (x^e <= x^floor(e) on [0, 1]); -1: a point light */
    phongcl_float16 ambient_r, ambient_g, ambient_b;  /* 0 where the shading kernel does not sum it per pixel */
    phongcl_float16 diffuse_r, diffuse_g, diffuse_b;
    phongcl_float16 specular_r, specular_g, specular_b;
} PhongclLightBlock;

/* Per lane and channel, what bound_tile_lights writes per (tile, block): an upper bound of what
 * the light adds at any lit pixel of the tile, and a lower bound (0 where none is worked out).
 * A lane's key is the widest of its three ranges, upper − lower. The summary, where the pass
 * asks for one, for the selection to drop a block whole (host/shading/light_culling.cpp): s0
 * the block's largest key, s1–s3 the sums of its upper bounds' channels, both rounded up,
 * and s4–s6 the sums of its lower bounds' channels, rounded down; else not written. */
typedef struct {
    phongcl_float16 r, g, b;
    phongcl_float16 lower_r, lower_g, lower_b;
    phongcl_float16 summary;
} PhongclBlockBounds;

/* The approximate powers of the highlight, x^q for x in [0, 1] (host/shading/power_approximation.h
 * models them in double for the tests and the error bounds; kernels/shade_phong.cl computes them).
 *
 * Table: Mesa's shine table, x^q at x = i/INTERVALS for i = 0 ... INTERVALS, linearly
 * interpolated in between. Stored as PHONGCL_POWER_TABLE_ENTRIES pairs (x_i^q, x_{i+1}^q - x_i^q),
 * the last with slope 0, so each lookup is one 8-byte read. */
#define PHONGCL_POWER_TABLE_INTERVALS 255
#define PHONGCL_POWER_TABLE_ENTRIES (PHONGCL_POWER_TABLE_INTERVALS + 1)

/* exp2/log2: x^q = 2^(q log2 x). log2 x = e + log2(1 + t) with x = 2^e (1 + t), 1 + t in
 * [sqrt(1/2), sqrt(2)), and log2(1 + t) = t (C0 + C1 t + ... + C5 t^5): relative error 7.4e-6.
 * 2^y = 2^n 2^f with n = rint(y), f in [-1/2, 1/2], 2^f = 1 + f (D1 + D2 f + D3 f^2 + D4 f^3):
 * relative error 2.8e-6. Both fitted for least maximum relative error (iteratively
 * reweighted least squares on 20,001 Chebyshev nodes). A relative error r in log2 x moves
 * x^q by x^q |ln x^q| r <= r/e, so the power is within about 5.5e-6 of x^q. */
#define PHONGCL_LOG2_C0 1.442701617f
#define PHONGCL_LOG2_C1 -7.212063814e-01f
#define PHONGCL_LOG2_C2 4.798119187e-01f
#define PHONGCL_LOG2_C3 -3.664920107e-01f
#define PHONGCL_LOG2_C4 3.181991899e-01f
#define PHONGCL_LOG2_C5 -2.061885726e-01f
#define PHONGCL_EXP2_D1 6.931241927e-01f
#define PHONGCL_EXP2_D2 2.402409869e-01f
#define PHONGCL_EXP2_D3 5.590642892e-02f
#define PHONGCL_EXP2_D4 9.582850780e-03f

#endif /* PHONGCL_SHARED_H */
