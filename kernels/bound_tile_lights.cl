/* Light culling's hot loop: host/shading/light_bounds.cpp's light_bound, one tile against 16
 * positional lights at a time, one per lane of explicit float16 vectors (PoCL vectorizes these
 * across the full register; its implicit vectorization across work-items would not survive
 * the loops below).
 *
 * The double version is the one to read; this one follows it step by step and differs only
 * where float needs it to stay an upper bound of what the shading kernel can add:
 *  - the distance to the box is shrunk by CULL_SHRINK, so attenuation is overestimated;
 *  - the offset bounds a·p_L + chord·|p_L| − min U·P are summed as a·(p_L − c) + chord·|p_L| + K,
 *    c the tile's center and K = a·c − min U·P from the host in double, so that the large
 *    a·p_L and min U·P of a far tile do not cancel in float; the rest of their rounding gets
 *    a slack of CULL_OFFSET_SLACK·(|p_L − c| + chord·|p_L|);
 *  - the cones of directions worked out here are widened by CULL_SLACK_COS/SIN (1e-4 rad),
 *    sines come from |a × d|, not sqrt(1 − cos²), which cancels near 0, and every largest
 *    cosine gets CULL_COS_MARGIN;
 *  - the result is scaled by CULL_SCALE, which covers the powers by squaring (each squaring
 *    doubles the relative error: 1024·2^-24 ≈ 6e-5 at the largest exponent);
 *  - a bound the double version would give as positive but that underflowed here becomes
 *    CULL_TINY, so "exactly 0" means the same in both: a light outside its spot cone or
 *    behind every surface;
 *  - whether a light is near enough for the cones (CULL_NEAR_RADII) is decided here in float,
 *    and the double version takes them a little farther out (PreparedTile::near_distance), so
 *    where the two decide differently it is the double bound that is the smaller. */

/* min, max and clamp as one compare and one blend: OpenCL's fmin and fmax, and PoCL's float
 * min, max and clamp, which follow them, also test each operand for NaN (two more instructions
 * each, 42 unordered compares in this kernel), and dropping them took 0.87–0.91× its time on
 * the coarse pass and about 0.9× on the fine one (bench/NOTES.md, "NaN's rules out of the light
 * bounds kernel"). Every operand below is ordered but for the quotients 0/0 of a light at a
 * distance of exactly 0 (along / d_min, v / distance, radius / distance, height / d_max):
 * there CULL_MAX(NaN, lo) is lo and CULL_MIN(NaN, hi) is hi, finite, and a select after each
 * takes that case's answer anyway (!(d_min > 0), around, d_max > 0). On ordered operands the
 * results are those of fmin and fmax but for the sign of a zero. */
#define CULL_MIN(a, b) ((a) < (b) ? (a) : (b))
#define CULL_MAX(a, b) ((a) > (b) ? (a) : (b))
#define CULL_CLAMP(x, lo, hi) CULL_MIN(CULL_MAX(x, lo), hi)

#define CULL_SHRINK (1.0f - 1e-5f)
#define CULL_OFFSET_SLACK 1e-6f
#define CULL_SLACK_COS 0.999999995f  /* cos(1e-4) */
#define CULL_SLACK_SIN 1e-4f
#define CULL_COS_MARGIN 1e-5f
#define CULL_SCALE (1.0f + 2e-4f)
#define CULL_TINY 1e-30f
#define CULL_NEAR_RADII 4.0f
/* The lower bound's margins, the other way: the farthest distance grown, N·L less an absolute
 * margin (its float rounding is absolute near 0), the result scaled down. */
#define CULL_GROW (1.0f + 1e-5f)
#define CULL_LOWER_COS_MARGIN 2e-5f
#define CULL_LOWER_SCALE (1.0f - 2e-4f)
/* The block summary's margins: 2^-20 relative, where its sums need 4 · 2^-24 and their own
 * products' rounding, and 1e-38 absolute, above the subnormals' absolute rounding. */
#define CULL_SUMMARY_UP (1.0f + 0x1p-20f)
#define CULL_SUMMARY_DOWN (1.0f - 0x1p-20f)
#define CULL_SUMMARY_FLOOR 1e-38f

/* The largest of the 16 lanes, and their sum in four rounds of adds. */
float cull_largest_lane(float16 x) {
    const float8 a = CULL_MAX(x.lo, x.hi);
    const float4 b = CULL_MAX(a.lo, a.hi);
    const float2 c = CULL_MAX(b.lo, b.hi);
    return CULL_MAX(c.x, c.y);
}
float cull_lane_sum(float16 x) {
    const float8 a = x.lo + x.hi;
    const float4 b = a.lo + a.hi;
    const float2 c = b.lo + b.hi;
    return c.x + c.y;
}

/* x^e for x in [0, 1] and whole e in [0, 1024] per lane, by squaring: as many squarings as
 * the largest e has bits, none when every e is 0. The loop is one chain of dependent
 * multiplies, so a fixed 11 of them made it a quarter of this kernel's time on blocks of
 * point lights, whose lanes all pass 0 here. */
float16 cull_whole_power(float16 x, float16 e) {
    float16 result = (float16)(1.0f);
    for (int16 bits = convert_int16(e); any(bits != 0); bits >>= 1) {
        result = select(result, result * x, (bits & 1) != 0);
        x = x * x;
    }
    return result;
}

/* x^e for x in [0, 1] and one whole e for every lane: as many squarings as e has bits. */
float16 cull_whole_power_uniform(float16 x, uint e) {
    float16 result = (float16)(1.0f);
    for (; e != 0u; e >>= 1, x = x * x)
        if (e & 1u) result = result * x;
    return result;
}

/* The largest cosine between the unit directions (dx, dy, dz) and any direction of the cone
 * about the axis (ax, ay, az) with the given cosine and sine: cos(max(0, angle − half-angle)). */
float16 cull_largest_cos(float16 ax, float16 ay, float16 az, float16 cone_cos, float16 cone_sin, int16 full,
                         float16 dx, float16 dy, float16 dz) {
    const float16 d = ax * dx + ay * dy + az * dz;
    const float16 cx = ay * dz - az * dy, cy = az * dx - ax * dz, cz = ax * dy - ay * dx;
    const float16 sin_d = sqrt(cx * cx + cy * cy + cz * cz);
    const float16 c = CULL_MIN(d * cone_cos + sin_d * cone_sin + CULL_COS_MARGIN, 1.0f);
    return select(c, (float16)(1.0f), full | (d >= cone_cos));
}

/* The offset bound of U·L over the tile, U the per-pixel N or M: (a·(p_L − c) + |U − a| |p_L|
 * + K + slack) / d_min, held to [0, 1]; 1 where it says nothing. (vx, vy, vz) = p_L − c. */
float16 cull_offset_cos(float4 axis, float4 more, float offset_slack, float16 vx, float16 vy, float16 vz,
                        float16 distance, float16 light_distance, float16 d_min) {
    if (more.w != 0.0f) return (float16)(1.0f);
    const float16 spread_term = more.y * light_distance;
    const float16 along = axis.x * vx + axis.y * vy + axis.z * vz + spread_term + more.z + offset_slack +
                          CULL_OFFSET_SLACK * (distance + spread_term);
    return select(CULL_CLAMP(along / d_min, 0.0f, 1.0f), (float16)(1.0f), !(d_min > 0.0f));
}

__kernel void bound_tile_lights(__global const PhongclCullTile* tiles, __global const PhongclLightBlock* blocks,
                                __global const uint4* pairs, const uint pair_count, const int blinn,
                                const float power_error, __global PhongclBlockBounds* out, const int summarize) {
    const uint p = get_global_id(0);
    if (p >= pair_count) return;
    const uint4 pair = pairs[p];
    const PhongclCullTile t = tiles[pair.x];
    __global const PhongclLightBlock* b = blocks + pair.w;

    const float16 qx = CULL_CLAMP(b->x, t.lo.x, t.hi.x) - b->x;
    const float16 qy = CULL_CLAMP(b->y, t.lo.y, t.hi.y) - b->y;
    const float16 qz = CULL_CLAMP(b->z, t.lo.z, t.hi.z) - b->z;
    const float16 d_min = sqrt(qx * qx + qy * qy + qz * qz) * CULL_SHRINK;
    const float16 denominator = b->kc + b->kl * d_min + b->kq * d_min * d_min;
    float16 weight = select((float16)(PHONGCL_ATTENUATION_MAX),
                            CULL_MIN(1.0f / denominator, PHONGCL_ATTENUATION_MAX), denominator > 0.0f);

    const float16 vx = b->x - t.center.x, vy = b->y - t.center.y, vz = b->z - t.center.z;
    const float16 distance = sqrt(vx * vx + vy * vy + vz * vz);  // from the tile's center
    float16 n_dot_l = cull_offset_cos(t.normals, t.normals_more, t.center.w, vx, vy, vz, distance, b->distance, d_min);
    float16 highlight_base = cull_offset_cos(t.mirrors, t.mirrors_more, t.center.w, vx, vy, vz, distance, b->distance, d_min);

    const float radius = t.hi.w;
    const int16 spot = b->spot_exponent >= 0.0f;
    // A scalar comparison gives 1 where a vector one gives -1 (all bits, what select reads).
    const int16 near = (d_min < CULL_NEAR_RADII * radius) | (int16)(-(t.kd.w != 0.0f));
    int16 outside_cone = (int16)(0);
    int16 positive_weight = weight > 0.0f;  // before a spot factor that may underflow
    if (any(spot | near)) {
        // The cone of directions from the box (its sphere) to the light, widened by the slack.
        const int16 around = !(distance > radius);  // inside the sphere: every direction
        const float16 ux = vx / distance, uy = vy / distance, uz = vz / distance;
        const float16 sin_a = CULL_MIN(radius / distance, 1.0f);
        const float16 cos_a = sqrt(CULL_MAX(1.0f - sin_a * sin_a, 0.0f));
        const float16 cos_w = cos_a * CULL_SLACK_COS - sin_a * CULL_SLACK_SIN;
        const float16 sin_w = sin_a * CULL_SLACK_COS + cos_a * CULL_SLACK_SIN;
        const int16 every = around | (sin_w < 0.0f) | (cos_w <= -1.0f);

        // −L·S over the directions from the light to the box; zero outside the spot's cone.
        const float16 c = CULL_MIN(cull_largest_cos(-ux, -uy, -uz, cos_w, sin_w, every, b->spot_x, b->spot_y, b->spot_z) +
                                  CULL_COS_MARGIN,
                              1.0f);
        outside_cone = spot & (c < b->spot_cos);
        const float16 spot_exponent = select((float16)(0.0f), b->spot_exponent, spot);  // point lanes: -1
        const float16 spot_factor =
            select((float16)(1.0f), cull_whole_power(CULL_MAX(c, 0.0f), spot_exponent), spot & (spot_exponent != 0.0f));
        weight = select(weight, weight * spot_factor, spot);
        positive_weight &= ~spot | (c > 0.0f) | (b->spot_exponent == 0.0f);

        // N·L and R·V over the tile's cones widened by the directions to the light.
        const float16 axis_x = select(ux, (float16)(0.0f), around), axis_y = select(uy, (float16)(0.0f), around);
        const float16 axis_z = select(uz, (float16)(1.0f), around);
        const float4 cones[2] = {t.normals, t.mirrors};
        const float4 mores[2] = {t.normals_more, t.mirrors_more};
        float16 by_cone[2];
        for (int k = 0; k < 2; ++k) {
            const float16 widened_cos = cones[k].w * cos_w - mores[k].x * sin_w;
            const float16 widened_sin = mores[k].x * cos_w + cones[k].w * sin_w;
            const int16 widened_full =
                every | (int16)(-(mores[k].w != 0.0f)) | (widened_sin < 0.0f) | (widened_cos <= -1.0f);
            by_cone[k] = cull_largest_cos((float16)(cones[k].x), (float16)(cones[k].y), (float16)(cones[k].z),
                                          widened_cos, widened_sin, widened_full, axis_x, axis_y, axis_z);
        }
        n_dot_l = select(n_dot_l, CULL_MIN(n_dot_l, by_cone[0]), near);
        highlight_base = select(highlight_base, CULL_MIN(highlight_base, by_cone[1]), near);
    }

    float16 highlight = (float16)(1.0f);  // Blinn's N·H is bounded by 1 only
    if (!blinn) {
        highlight = cull_whole_power_uniform(CULL_CLAMP(highlight_base, 0.0f, 1.0f), (uint)(t.ka.w));
        highlight = CULL_MIN(highlight + power_error, 1.0f);
    }
    const int16 lit = n_dot_l > 0.0f;
    const float16 zero = (float16)(0.0f);
    float16 r = b->ambient_r * t.ka.x + select(zero, b->diffuse_r * t.kd.x * n_dot_l + b->specular_r * t.ks.x * highlight, lit);
    float16 g = b->ambient_g * t.ka.y + select(zero, b->diffuse_g * t.kd.y * n_dot_l + b->specular_g * t.ks.y * highlight, lit);
    float16 bl = b->ambient_b * t.ka.z + select(zero, b->diffuse_b * t.kd.z * n_dot_l + b->specular_b * t.ks.z * highlight, lit);
    const float16 scale = weight * CULL_SCALE;
    r *= scale;
    g *= scale;
    bl *= scale;
    // Where the double version gives a positive bound that underflowed here: each channel
    // whose terms have all their factors positive (the highlight's base is, even where its
    // power underflowed). Rare, so worked out only when some lane is that small.
    if (any((r < CULL_TINY) | (g < CULL_TINY) | (bl < CULL_TINY))) {
        const int16 highlight_positive = lit & ((highlight_base > 0.0f) | (int16)(-(blinn != 0)));
        const int16 r_adds = (b->ambient_r * t.ka.x > 0.0f) | (lit & (b->diffuse_r * t.kd.x > 0.0f)) |
                             (highlight_positive & (b->specular_r * t.ks.x > 0.0f));
        const int16 g_adds = (b->ambient_g * t.ka.y > 0.0f) | (lit & (b->diffuse_g * t.kd.y > 0.0f)) |
                             (highlight_positive & (b->specular_g * t.ks.y > 0.0f));
        const int16 b_adds = (b->ambient_b * t.ka.z > 0.0f) | (lit & (b->diffuse_b * t.kd.z > 0.0f)) |
                             (highlight_positive & (b->specular_b * t.ks.z > 0.0f));
        r = select(r, (float16)(CULL_TINY), positive_weight & r_adds & (r < CULL_TINY));
        g = select(g, (float16)(CULL_TINY), positive_weight & g_adds & (g < CULL_TINY));
        bl = select(bl, (float16)(CULL_TINY), positive_weight & b_adds & (bl < CULL_TINY));
    }
    r = select(r, zero, outside_cone);
    g = select(g, zero, outside_cone);
    bl = select(bl, zero, outside_cone);
    out[p].r = r;
    out[p].g = g;
    out[p].b = bl;

    /* light_lower_bound: for point lights, the diffuse term with the attenuation at the box's
     * farthest point and N·L from the light's least height over the pixels' tangent planes,
     * a·(p_L − c) − |N − a| |p_L| + (a·c − max N·P), over that distance; never above the
     * upper bound. kd_min.w is −Inf where the normals spread over every direction. */
    float16 lower_r = zero, lower_g = zero, lower_b = zero;
    if (t.kd_min.w > -INFINITY) {
        const float16 fx = CULL_MAX(fabs(b->x - t.lo.x), fabs(b->x - t.hi.x));
        const float16 fy = CULL_MAX(fabs(b->y - t.lo.y), fabs(b->y - t.hi.y));
        const float16 fz = CULL_MAX(fabs(b->z - t.lo.z), fabs(b->z - t.hi.z));
        const float16 d_max = sqrt(fx * fx + fy * fy + fz * fz) * CULL_GROW;
        const float16 spread_term = t.normals_more.y * b->distance;
        const float16 height = t.normals.x * vx + t.normals.y * vy + t.normals.z * vz - spread_term + t.kd_min.w -
                               t.center.w - CULL_OFFSET_SLACK * (distance + spread_term);
        const float16 lower_cos = CULL_MIN(height / d_max, 1.0f) - CULL_LOWER_COS_MARGIN;
        const float16 far_denominator = b->kc + b->kl * d_max + b->kq * d_max * d_max;
        const float16 far_weight = select((float16)(PHONGCL_ATTENUATION_MAX),
                                          CULL_MIN(1.0f / far_denominator, PHONGCL_ATTENUATION_MAX), far_denominator > 0.0f);
        const int16 counts = (b->spot_exponent < 0.0f) & (height > 0.0f) & (lower_cos > 0.0f) & (d_max > 0.0f);
        const float16 w = select(zero, lower_cos * far_weight * CULL_LOWER_SCALE, counts);
        lower_r = CULL_MIN(b->diffuse_r * t.kd_min.x * w, r);
        lower_g = CULL_MIN(b->diffuse_g * t.kd_min.y * w, g);
        lower_b = CULL_MIN(b->diffuse_b * t.kd_min.z * w, bl);
    }
    out[p].lower_r = lower_r;
    out[p].lower_g = lower_g;
    out[p].lower_b = lower_b;

    /* The block's summary, only where the pass asks for it (the coarse pass, whose blocks of
     * neighbours mostly go whole; the fine pass would only pay for its writes): its largest key and the sums of each channel's upper bounds,
     * above what double makes of the same floats, and of its lower bounds, below. A key in
     * float is the exact width rounded once (within 2^-24 of it); each of the four rounds of
     * adds adds 2^-24; below the normal range the roundings are absolute, which
     * CULL_SUMMARY_FLOOR covers. */
    if (summarize) {
        float16 summary = zero;
        summary.s0 = cull_largest_lane(CULL_MAX(r - lower_r, CULL_MAX(g - lower_g, bl - lower_b))) * CULL_SUMMARY_UP +
                     CULL_SUMMARY_FLOOR;
        summary.s1 = cull_lane_sum(r) * CULL_SUMMARY_UP + CULL_SUMMARY_FLOOR;
        summary.s2 = cull_lane_sum(g) * CULL_SUMMARY_UP + CULL_SUMMARY_FLOOR;
        summary.s3 = cull_lane_sum(bl) * CULL_SUMMARY_UP + CULL_SUMMARY_FLOOR;
        summary.s4 = CULL_MAX(cull_lane_sum(lower_r) * CULL_SUMMARY_DOWN - CULL_SUMMARY_FLOOR, 0.0f);
        summary.s5 = CULL_MAX(cull_lane_sum(lower_g) * CULL_SUMMARY_DOWN - CULL_SUMMARY_FLOOR, 0.0f);
        summary.s6 = CULL_MAX(cull_lane_sum(lower_b) * CULL_SUMMARY_DOWN - CULL_SUMMARY_FLOOR, 0.0f);
        out[p].summary = summary;
    }
}
