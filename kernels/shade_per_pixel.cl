/* Stage 4, shading: the equation one pixel per work-item, as it is first written.
 *
 * The baseline the float16 kernel (shade_phong.cl) is measured against: one work-item per
 * pixel, a loop over the lights with a branch per light kind, and library pow. PoCL 3.1
 * does not vectorize across work-items when a kernel has a loop, so this runs one pixel at a
 * time; it is kept because it is correct (the tests check it against the reference) and
 * because its speed is the honest starting point of every ratio in bench/NOTES.md. It takes
 * the same arguments (SHADING_KERNEL_PARAMETERS of kernels/lanes.cl, power tables unused) and
 * lights (sorted by kind) as shade_phong.cl, and honours only the options for memory
 * spaces, outputs, specular model and viewer.
 */

__kernel void shade_per_pixel(SHADING_KERNEL_PARAMETERS) {
    SHADING_KERNEL_SCALARS
    const uint i = get_global_id(0);
    if (i >= pixel_count) return;
    const uint index = material_index[i];
    float3 unclamped = background.xyz;
    float3 color = background.xyz;
    if (index != PHONGCL_BACKGROUND) {
        MATERIAL_SPACE const PhongclMaterial* m = materials + min(index, material_count - 1u);
        float3 n = (float3)(normal_x[i], normal_y[i], normal_z[i]);
        float3 p = (float3)(pos_x[i], pos_y[i], pos_z[i]);
        const bool lit = all(fabs(n) <= PHONGCL_NORMAL_MAX) && max(fabs(n.x), max(fabs(n.y), fabs(n.z))) >= PHONGCL_NORMAL_MIN &&
                         all(fabs(p) <= PHONGCL_POSITION_MAX);
        /* The host folded the ambient of lights with att*spot = 1 into folded_ambient. */
        float3 intensity = m->emission.xyz + m->ambient.xyz * (lit ? folded_ambient.xyz : global_ambient.xyz);
        if (lit) {
            n = normalize(n);
            float3 v = (float3)(0.0f, 0.0f, 1.0f);
#ifdef PHONGCL_LOCAL_VIEWER
            if (any(fabs(p) > PHONGCL_AT_EYE)) v = normalize(-p);
#endif
            const uint light_count = directional_count + point_count + spot_count;
            for (uint k = 0; k < light_count; ++k) {
                LIGHT_SPACE const PhongclLight* light = lights + k;
                float3 l = light->position.xyz;
                float weight = 1.0f;
                bool ambient_varies = false;
                if (k >= directional_count) {
                    l = light->position.xyz - p;
                    const float d = length(l);
                    l = d > 0.0f ? l / d : (float3)(0.0f);
                    weight = fmin(1.0f / (light->attenuation.x + light->attenuation.y * d + light->attenuation.z * d * d),
                                  PHONGCL_ATTENUATION_MAX);
                    ambient_varies = true;
                    if (k >= directional_count + point_count) {
                        const float c = -dot(l, light->spot.xyz);
                        weight *= c >= light->spot.w ? pow(fmax(c, 0.0f), light->attenuation.w) : 0.0f;
                    }
                }
                const float n_dot_l = dot(n, l);
                float highlight = 0.0f;
                if (n_dot_l > 0.0f) {
#ifdef PHONGCL_BLINN
                    const float3 h = l + v;
                    const float h_length = length(h);
                    const float base = h_length > 0.0f ? dot(n, h) / h_length : 0.0f;
#else
                    const float base = dot(2.0f * n_dot_l * n - l, v);
#endif
                    highlight = pow(clamp(base, 0.0f, 1.0f), m->specular.w);
                }
                if (ambient_varies) intensity += weight * light->ambient.xyz * m->ambient.xyz;
                intensity += weight * (light->diffuse.xyz * m->diffuse.xyz * fmax(n_dot_l, 0.0f) +
                                       light->specular.xyz * m->specular.xyz * highlight);
            }
        }
        unclamped = intensity;
        color = clamp(intensity, 0.0f, 1.0f);
#ifdef PHONGCL_DEPTH_CUE
        const float z = lit ? p.z : -far_distance;
        const float s0 = clamp(depth_cue.x + depth_cue.y * z, depth_cue.z, depth_cue.w);
        color = depth_cue_color.xyz + s0 * (color - depth_cue_color.xyz);
#endif
    }
#ifdef PHONGCL_WRITE_UNCLAMPED
    unclamped_r[i] = unclamped.x;
    unclamped_g[i] = unclamped.y;
    unclamped_b[i] = unclamped.z;
#endif
#ifdef PHONGCL_WRITE_COLOR
    out_r[i] = color.x;
    out_g[i] = color.y;
    out_b[i] = color.z;
#endif
#ifdef PHONGCL_WRITE_RGBA8
    {
#pragma OPENCL FP_CONTRACT OFF
        const float3 scaled = color * 255.0f;
        const uint3 q = convert_uint3(scaled + 0.5f);
        out_rgba8[i] = q.x | q.y << 8 | q.z << 16 | 0xFF000000u;
    }
#endif
}
