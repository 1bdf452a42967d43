/* Stage 4, shading: what every kernel that reads the G-buffer or writes an image shares.
 *
 * The host prepends this file (after kernels/phongcl_shared.h) to every program, so the
 * shading kernels and the half-precision packer load and store their 16 lanes one way, and
 * every shading kernel declares one argument list, SHADING_KERNEL_PARAMETERS, in the order of
 * phongcl_shared.h's PhongclShadingArgument, which the host sets by name.
 */

/* Where the lights and materials live: __constant when they fit half the device's constant
 * memory (the host decides, see kernel_plan.cpp), else __global. */
#ifdef PHONGCL_LIGHTS_IN_CONSTANT
#define LIGHT_SPACE __constant
#else
#define LIGHT_SPACE __global
#endif
#ifdef PHONGCL_MATERIALS_IN_CONSTANT
#define MATERIAL_SPACE __constant
#else
#define MATERIAL_SPACE __global
#endif

#define PIXELS_PER_ITEM PHONGCL_PIXELS_PER_ITEM

/* Every helper is inlined: LLVM's own limit left add_light and the exponent loops as calls
 * in the larger programs, passing float16 values through the stack (3x slower). */
#define INLINE inline __attribute__((always_inline))

/* ---- 16 lanes in, 16 lanes out ---------------------------------------------------------
 * A work-item's pixels are [base, base + count), count = 16 except in the frame's last
 * work-item, whose missing lanes are padded on load and never stored. */

INLINE float16 load_float16(__global const float* plane, uint base, uint count, float pad) {
    if (count == PIXELS_PER_ITEM) return vload16(0, plane + base);
    float lanes[PIXELS_PER_ITEM];
    for (uint k = 0; k < PIXELS_PER_ITEM; ++k) lanes[k] = k < count ? plane[base + k] : pad;
    return vload16(0, lanes);
}

/* The six position and normal planes: float, or under PHONGCL_HALF_GBUFFER half, converted
 * to float on load (vload_half needs no cl_khr_fp16), which halves their bytes. The half
 * planes come from kernels/pack_half_gbuffer.cl: normals normalized, positions rounded to
 * nearest, those beyond half's range Inf and so unusable below. */
#ifdef PHONGCL_HALF_GBUFFER
#define GBUFFER_PLANE __global const half*
INLINE float16 load_plane16(GBUFFER_PLANE plane, uint base, uint count, float pad) {
    if (count == PIXELS_PER_ITEM) return vload_half16(0, plane + base);
    float lanes[PIXELS_PER_ITEM];
    for (uint k = 0; k < PIXELS_PER_ITEM; ++k) lanes[k] = k < count ? vload_half(base + k, plane) : pad;
    return vload16(0, lanes);
}
#else
#define GBUFFER_PLANE __global const float*
#define load_plane16 load_float16
#endif

INLINE uint16 load_uint16(__global const uint* plane, uint base, uint count, uint pad) {
    if (count == PIXELS_PER_ITEM) return vload16(0, plane + base);
    uint lanes[PIXELS_PER_ITEM];
    for (uint k = 0; k < PIXELS_PER_ITEM; ++k) lanes[k] = k < count ? plane[base + k] : pad;
    return vload16(0, lanes);
}

/* The material plane, or under PHONGCL_COVERAGE_MASK (a scene of one material, see
 * host/gbuffer/gbuffer.h) a byte of coverage per pixel, 16 bytes a work-item instead of 64.
 * Either is read as the index it stands for: the pixel's material, 0 for a covered pixel of
 * the mask, PHONGCL_BACKGROUND for an uncovered one or a padded lane. */
#ifdef PHONGCL_COVERAGE_MASK
#define MATERIAL_PLANE __global const uchar*
INLINE uint16 load_material16(MATERIAL_PLANE plane, uint base, uint count) {
    uchar16 covered;
    if (count == PIXELS_PER_ITEM) {
        covered = vload16(0, plane + base);
    } else {
        uchar lanes[PIXELS_PER_ITEM];
        for (uint k = 0; k < PIXELS_PER_ITEM; ++k) lanes[k] = k < count ? plane[base + k] : (uchar)0;
        covered = vload16(0, lanes);
    }
    return select((uint16)PHONGCL_BACKGROUND, (uint16)0u, convert_uint16(covered) != 0u);
}
#else
#define MATERIAL_PLANE __global const uint*
INLINE uint16 load_material16(MATERIAL_PLANE plane, uint base, uint count) {
    return load_uint16(plane, base, count, PHONGCL_BACKGROUND);
}
#endif

/* A full work-item stores its 64 bytes with one aligned store: the planes are 64-byte
 * aligned (ClShader checks) and base is a multiple of 16, while PoCL's vstore16 writes the
 * same bytes as three partial stores. */
INLINE void store_float16(__global float* plane, uint base, uint count, float16 value) {
    if (count == PIXELS_PER_ITEM) {
        *(__global float16*)(plane + base) = value;
        return;
    }
    float lanes[PIXELS_PER_ITEM];
    vstore16(value, 0, lanes);
    for (uint k = 0; k < count; ++k) plane[base + k] = lanes[k];
}

INLINE void store_uint16(__global uint* plane, uint base, uint count, uint16 value) {
    if (count == PIXELS_PER_ITEM) {
        *(__global uint16*)(plane + base) = value;
        return;
    }
    uint lanes[PIXELS_PER_ITEM];
    vstore16(value, 0, lanes);
    for (uint k = 0; k < count; ++k) plane[base + k] = lanes[k];
}

/* Three colour planes at once, for the outputs the request names. */
INLINE void store_rgb(__global float* plane_r, __global float* plane_g, __global float* plane_b, uint base, uint count,
                      float16 r, float16 g, float16 b) {
    store_float16(plane_r, base, count, r);
    store_float16(plane_g, base, count, g);
    store_float16(plane_b, base, count, b);
}

/* The host's quantize_unorm8 (host/shading/shaded_image.h): c*255 rounded, plus 0.5 rounded,
 * truncated. Contraction into one fma would round once and differ on rare values, so it is
 * off here. */
INLINE uint16 quantize_unorm8(float16 c) {
#pragma OPENCL FP_CONTRACT OFF
    const float16 scaled = c * 255.0f;
    return convert_uint16(scaled + 0.5f);
}

INLINE void store_rgba8(__global uint* plane, uint base, uint count, float16 r, float16 g, float16 b) {
    store_uint16(plane, base, count,
                 quantize_unorm8(r) | quantize_unorm8(g) << 8 | quantize_unorm8(b) << 16 | 0xFF000000u);
}

/* The one argument list of every shading kernel (shade_phong.cl, shade_per_pixel.cl): the
 * G-buffer planes (a plane the G-buffer does not hold is NULL, and its program reads none:
 * PHONGCL_NO_POSITIONS, PHONGCL_COVERAGE_MASK), the lights, materials and power tables, the scalars, the outputs (an
 * output the request leaves out is NULL and never written), and the tiles' light lists and
 * the midpoints of what their dropped lights add (read only under PHONGCL_LIGHT_LISTS and
 * PHONGCL_DROPPED_MIDPOINT; placeholders otherwise). */
#define SHADING_KERNEL_PARAMETERS                                                                         \
    GBUFFER_PLANE pos_x, GBUFFER_PLANE pos_y, GBUFFER_PLANE pos_z,                                        \
    GBUFFER_PLANE normal_x, GBUFFER_PLANE normal_y, GBUFFER_PLANE normal_z,                               \
    MATERIAL_PLANE material_index,                                                                        \
    LIGHT_SPACE const PhongclLight* lights, MATERIAL_SPACE const PhongclMaterial* materials,              \
    __global const float2* power_tables,                                                                  \
    const PhongclShadingParameters parameters,                                                            \
    __global float* out_r, __global float* out_g, __global float* out_b,                                  \
    __global float* unclamped_r, __global float* unclamped_g, __global float* unclamped_b,                \
    __global uint* out_rgba8,                                                                             \
    __global const uint4* tile_ranges, __global const uint* tile_lights, __global const float4* tile_midpoints

/* The launch's scalars (PhongclShadingParameters) under the names the kernels use. */
#define SHADING_KERNEL_SCALARS                                                                            \
    const uint pixel_count = parameters.sizes.x, material_count = parameters.sizes.y;                     \
    const uint directional_count = parameters.light_counts.x, point_count = parameters.light_counts.y,    \
               spot_count = parameters.light_counts.z;                                                    \
    const float4 global_ambient = parameters.global_ambient, folded_ambient = parameters.folded_ambient;  \
    const float4 background = parameters.background;                                                      \
    const float4 depth_cue = parameters.depth_cue, depth_cue_color = parameters.depth_cue_color;          \
    const float far_distance = parameters.distances.x;
