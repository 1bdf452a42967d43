/* Stage 4, shading (benchmarks): the memory floor of a shading kernel.
 *
 * Reads every G-buffer plane and writes the float colour planes and the RGBA8 plane, the
 * same bytes as shade_phong.cl with colour and rgba8 requested, with almost no arithmetic,
 * 16 pixels per work-item. bench/bench_shade.cpp times it to bound what shading at one light
 * can cost. The pixel count must be a multiple of 16.
 */
__kernel void copy_gbuffer(__global const float* pos_x, __global const float* pos_y, __global const float* pos_z,
                           __global const float* normal_x, __global const float* normal_y,
                           __global const float* normal_z, __global const uint* material_index,
                           __global float* out_r, __global float* out_g, __global float* out_b,
                           __global uint* out_rgba8) {
    const size_t item = get_global_id(0);
    vstore16(vload16(item, pos_x) + vload16(item, normal_x), item, out_r);
    vstore16(vload16(item, pos_y) + vload16(item, normal_y), item, out_g);
    vstore16(vload16(item, pos_z) + vload16(item, normal_z), item, out_b);
    vstore16(vload16(item, material_index) | 0xFF000000u, item, out_rgba8);
}
