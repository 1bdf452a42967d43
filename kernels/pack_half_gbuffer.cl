/* Stage 4, shading: the float G-buffer's positions and normals converted to half, for
 * shade_phong.cl under PHONGCL_HALF_GBUFFER.
 *
 * It stands for a rasterizer that would write half directly; ClShader runs it before the
 * shading kernel and times it apart. 16 pixels per work-item, as the shading kernel.
 *
 * - Rounding is to nearest, ties to even (vstore_half16_rte), half's 2^-11 relative error.
 * - Normals are directions: each is normalized first, so no length overflows or underflows
 *   half, and the shading kernel's renormalization sees a unit vector. A normal the
 *   usable-pixel rule of phongcl_shared.h rejects (tested on the float values, as the float
 *   kernel does) is written as (0, 0, 0), which the rule rejects again.
 * - Positions are rounded as they are: those of magnitude 65520 and above become Inf, so
 *   their pixels are unusable (emission and global ambient only). This is where the method
 *   breaks: eye-space coordinates must stay below 65504.
 *
 * Built with -cl-fp32-correctly-rounded-divide-sqrt, so the normalization n / sqrt(n.n),
 * with n.n formed by two fma, is the same float on the host, and tests can repeat it.
 */

/* PIXELS_PER_ITEM and load_float16 come from kernels/lanes.cl, which the host prepends. */

inline void store_half_lanes(__global half* plane, uint base, uint count, float16 value) {
    if (count == PIXELS_PER_ITEM) {
        vstore_half16_rte(value, 0, plane + base);
        return;
    }
    float lanes[PIXELS_PER_ITEM];
    vstore16(value, 0, lanes);
    for (uint k = 0; k < count; ++k) vstore_half_rte(lanes[k], base + k, plane);
}

__kernel void pack_half_gbuffer(__global const float* pos_x, __global const float* pos_y,
                                __global const float* pos_z, __global const float* normal_x,
                                __global const float* normal_y, __global const float* normal_z, uint pixel_count,
                                __global half* half_pos_x, __global half* half_pos_y, __global half* half_pos_z,
                                __global half* half_normal_x, __global half* half_normal_y,
                                __global half* half_normal_z) {
    const uint base = (uint)get_global_id(0) * PIXELS_PER_ITEM;
    if (base >= pixel_count) return;
    const uint count = min((uint)PIXELS_PER_ITEM, pixel_count - base);

    const float16 nx = load_float16(normal_x, base, count, 0.0f);
    const float16 ny = load_float16(normal_y, base, count, 0.0f);
    const float16 nz = load_float16(normal_z, base, count, 0.0f);
    const int16 normal_usable = (fabs(nx) <= PHONGCL_NORMAL_MAX) & (fabs(ny) <= PHONGCL_NORMAL_MAX) &
                                (fabs(nz) <= PHONGCL_NORMAL_MAX) &
                                (fmax(fabs(nx), fmax(fabs(ny), fabs(nz))) >= PHONGCL_NORMAL_MIN);
    /* Within the rule's bounds n.n lies in [2^-80, 3*2^80]: finite and normal in float. */
    const float16 length = sqrt(fma(nx, nx, fma(ny, ny, nz * nz)));
    store_half_lanes(half_normal_x, base, count, select((float16)0.0f, nx / length, normal_usable));
    store_half_lanes(half_normal_y, base, count, select((float16)0.0f, ny / length, normal_usable));
    store_half_lanes(half_normal_z, base, count, select((float16)0.0f, nz / length, normal_usable));

    store_half_lanes(half_pos_x, base, count, load_float16(pos_x, base, count, 0.0f));
    store_half_lanes(half_pos_y, base, count, load_float16(pos_y, base, count, 0.0f));
    store_half_lanes(half_pos_z, base, count, load_float16(pos_z, base, count, 0.0f));
}
