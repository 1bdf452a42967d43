/* Stage 4, shading (benchmarks): kernels that measure the machine's two floors.
 *
 * copy_gbuffer reads every G-buffer plane and writes the float colour planes and the RGBA8
 * plane, the same bytes as shade_phong.cl with colour and rgba8 requested, with almost no
 * arithmetic, 16 pixels per work-item: what shading at one light cannot beat. The pixel
 * count must be a multiple of 16.
 *
 * copy_gbuffer_streaming does the same with non-temporal stores, which skip reading each
 * output line before writing it: the stricter floor.
 *
 * fma_peak runs eight independent chains of float16 fma per work-item, enough to keep both
 * FMA pipes of a core busy through their latency: the arithmetic ceiling.
 * bench/bench_shade.cpp times both.
 */
__kernel void copy_gbuffer(__global const float* pos_x, __global const float* pos_y, __global const float* pos_z,
                           __global const float* normal_x, __global const float* normal_y,
                           __global const float* normal_z, __global const uint* material_index,
                           __global float* out_r, __global float* out_g, __global float* out_b,
                           __global uint* out_rgba8) {
    /* Aligned 64-byte stores, as shade_phong.cl makes them (PoCL's vstore16 splits them). */
    const size_t item = get_global_id(0);
    ((__global float16*)out_r)[item] = vload16(item, pos_x) + vload16(item, normal_x);
    ((__global float16*)out_g)[item] = vload16(item, pos_y) + vload16(item, normal_y);
    ((__global float16*)out_b)[item] = vload16(item, pos_z) + vload16(item, normal_z);
    ((__global uint16*)out_rgba8)[item] = vload16(item, material_index) | 0xFF000000u;
}

__kernel void copy_gbuffer_streaming(__global const float* pos_x, __global const float* pos_y,
                                     __global const float* pos_z, __global const float* normal_x,
                                     __global const float* normal_y, __global const float* normal_z,
                                     __global const uint* material_index, __global float* out_r,
                                     __global float* out_g, __global float* out_b, __global uint* out_rgba8) {
    const size_t item = get_global_id(0);
    __builtin_nontemporal_store(vload16(item, pos_x) + vload16(item, normal_x), (__global float16*)out_r + item);
    __builtin_nontemporal_store(vload16(item, pos_y) + vload16(item, normal_y), (__global float16*)out_g + item);
    __builtin_nontemporal_store(vload16(item, pos_z) + vload16(item, normal_z), (__global float16*)out_b + item);
    __builtin_nontemporal_store(vload16(item, material_index) | 0xFF000000u, (__global uint16*)out_rgba8 + item);
}

#define FMA_PEAK_STEPS 4096

__kernel void fma_peak(__global float16* out, float a, float b) {
    float16 x0 = (float16)((float)get_global_id(0)), x1 = x0 + 1.0f, x2 = x0 + 2.0f, x3 = x0 + 3.0f;
    float16 x4 = x0 + 4.0f, x5 = x0 + 5.0f, x6 = x0 + 6.0f, x7 = x0 + 7.0f;
    for (int i = 0; i < FMA_PEAK_STEPS; ++i) {
        x0 = fma(x0, a, b); x1 = fma(x1, a, b); x2 = fma(x2, a, b); x3 = fma(x3, a, b);
        x4 = fma(x4, a, b); x5 = fma(x5, a, b); x6 = fma(x6, a, b); x7 = fma(x7, a, b);
    }
    out[get_global_id(0)] = x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7;
}
