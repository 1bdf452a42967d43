/* Benchmarks, machine ceilings: the two kernels that measure what this device can do at best.
 *
 * Every shading rate the benchmark reports is also given as a fraction of these two numbers,
 * measured in the same run: the FMA rate (compute floor) and the copy bandwidth (memory floor).
 * Both are written so the host can check what they computed (bench/ceilings.h says how).
 */

/* Sixteen independent chains of float16 FMAs per work-item. One FMA has a latency of about
 * four cycles and a core can start two per cycle, so at least eight chains must be in flight
 * to keep both pipes busy; sixteen leave slack and still fit the 32 vector registers.
 * PoCL does not vectorize across work-items when the body has a loop, so the width comes
 * from the explicit float16 type: one 512-bit register per chain.
 */
#define PHONGCL_FMA_STEP(a) a = fma(a, m, c)

kernel void fma_peak(global float16* out, int iterations, float multiplier, float addend) {
    const size_t g = get_global_id(0);
    const float16 m = (float16)(multiplier);
    const float16 c = (float16)(addend);
    /* Lane j of chain k starts at ((16·g + k) mod 1024)/1024 + j/16384: distinct values, all
     * exact in float, so the host can replay the chains bit for bit. */
    const float16 lane = (float16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15) / 16384.0f;
    const uint first = (uint)((16 * g) % 1024);
    float16 a0 = (float16)((float)((first + 0) % 1024) / 1024.0f) + lane;
    float16 a1 = (float16)((float)((first + 1) % 1024) / 1024.0f) + lane;
    float16 a2 = (float16)((float)((first + 2) % 1024) / 1024.0f) + lane;
    float16 a3 = (float16)((float)((first + 3) % 1024) / 1024.0f) + lane;
    float16 a4 = (float16)((float)((first + 4) % 1024) / 1024.0f) + lane;
    float16 a5 = (float16)((float)((first + 5) % 1024) / 1024.0f) + lane;
    float16 a6 = (float16)((float)((first + 6) % 1024) / 1024.0f) + lane;
    float16 a7 = (float16)((float)((first + 7) % 1024) / 1024.0f) + lane;
    float16 a8 = (float16)((float)((first + 8) % 1024) / 1024.0f) + lane;
    float16 a9 = (float16)((float)((first + 9) % 1024) / 1024.0f) + lane;
    float16 a10 = (float16)((float)((first + 10) % 1024) / 1024.0f) + lane;
    float16 a11 = (float16)((float)((first + 11) % 1024) / 1024.0f) + lane;
    float16 a12 = (float16)((float)((first + 12) % 1024) / 1024.0f) + lane;
    float16 a13 = (float16)((float)((first + 13) % 1024) / 1024.0f) + lane;
    float16 a14 = (float16)((float)((first + 14) % 1024) / 1024.0f) + lane;
    float16 a15 = (float16)((float)((first + 15) % 1024) / 1024.0f) + lane;
    for (int i = 0; i < iterations; ++i) {
        PHONGCL_FMA_STEP(a0);  PHONGCL_FMA_STEP(a1);  PHONGCL_FMA_STEP(a2);  PHONGCL_FMA_STEP(a3);
        PHONGCL_FMA_STEP(a4);  PHONGCL_FMA_STEP(a5);  PHONGCL_FMA_STEP(a6);  PHONGCL_FMA_STEP(a7);
        PHONGCL_FMA_STEP(a8);  PHONGCL_FMA_STEP(a9);  PHONGCL_FMA_STEP(a10); PHONGCL_FMA_STEP(a11);
        PHONGCL_FMA_STEP(a12); PHONGCL_FMA_STEP(a13); PHONGCL_FMA_STEP(a14); PHONGCL_FMA_STEP(a15);
    }
    /* Summed left to right, lane by lane: the store keeps every chain alive, and the fixed
     * order lets the host reproduce the sum exactly. */
    out[g] = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9 + a10 + a11 + a12 + a13 + a14 + a15;
}

/* One float16 (64 bytes, a cache line) per work-item: the simplest copy, with no loop, so
 * PoCL may also vectorize across work-items; the memory system is the only limit. */
kernel void copy_bandwidth(global float16* restrict destination, global const float16* restrict source) {
    const size_t i = get_global_id(0);
    destination[i] = source[i];
}

/* The memory floors of shading itself: copy_gbuffer reads every G-buffer plane and writes the
 * float colour planes and the RGBA8 plane, the same bytes as shade_phong.cl with colour and
 * rgba8 requested, with almost no arithmetic, 16 pixels per work-item: what shading at one
 * light cannot beat. copy_gbuffer_streaming does the same with non-temporal stores, which skip
 * reading each output line before writing it: the stricter floor. The pixel count must be a
 * multiple of 16. bench/bench_shade.cpp times both.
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


/* The floor of a scene that needs only normals (directional lights, an infinite viewer, no
 * depth cue, one material; host/shading/kernel_plan.h gbuffer_planes_for): the three normal
 * planes and a coverage byte in, 13 bytes a pixel, the same 16 bytes out as copy_gbuffer. */
__kernel void copy_normals_coverage(__global const float* normal_x, __global const float* normal_y,
                                    __global const float* normal_z, __global const uchar* coverage,
                                    __global float* out_r, __global float* out_g, __global float* out_b,
                                    __global uint* out_rgba8) {
    const size_t item = get_global_id(0);
    ((__global float16*)out_r)[item] = vload16(item, normal_x);
    ((__global float16*)out_g)[item] = vload16(item, normal_y);
    ((__global float16*)out_b)[item] = vload16(item, normal_z);
    ((__global uint16*)out_rgba8)[item] = convert_uint16(vload16(item, coverage)) | 0xFF000000u;
}
