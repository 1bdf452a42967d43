/* Stage 4, shading: the summed multi-light Phong equation, 16 pixels per work-item.
 *
 * This kernel is clever on purpose; host/shading/reference_shader.cpp is the plain version
 * of the same equation, and the tests hold the two together. What is clever, and why:
 *
 * - Explicit float16 vectors, 16 neighbouring pixels per work-item, loaded from the planar
 *   G-buffer with vload16. PoCL 3.1 does not vectorize across work-items when the kernel
 *   has a loop (the light loop), so a one-pixel-per-work-item kernel runs scalar; here every
 *   arithmetic operation is one AVX-512 instruction over 16 pixels.
 * - The light loop has no data-dependent branches: f = 0 behind the surface, the spot cone
 *   and the shininess bits are selects, so all 16 lanes stay in step. It takes two lights
 *   per iteration so that their independent chains interleave (worth about 6%).
 * - Per light, L stays the unnormalized X = P_light - P with 1/|X| beside it: the dot
 *   products with L are dot products with X times 1/|X|, and with V = (0,0,1) the highlight's
 *   L.M is 2 nz N.L - L.z, one fma on N.L. 1/|X| and the attenuation's 1/den come from
 *   AVX-512's 14-bit estimates and a Newton step, not from the divider (see reciprocal_sqrt).
 * - Integer powers by repeated squaring (log2(q) + popcount(q) steps) instead of pow/powr,
 *   which cost about 500 cycles a call in PoCL. Exponents above 32 work on t = 1 - x to
 *   stay accurate (see t_square). Non-integer exponents fall back to pow or exp/log1p,
 *   which are correct and slow.
 * - Memory: the lines of the work-item PREFETCH_ITEMS ahead are prefetched, and each
 *   plane's 64 bytes are stored at once (see store_float16), which matters at few lights.
 * - The host sorts the lights by kind and compiles only the loops and terms the scene
 *   uses (see the PHONGCL_* options below), so a scene pays for nothing it does not have.
 * - Per-light terms are summed per light colour and multiplied by the material once, at the
 *   end: I = e + ka*(A' + Sa) + kd*Sd + ks*Ss with Sa = sum(att*spot*Ia),
 *   Sd = sum(att*spot*Id*max(N.L,0)), Ss = sum(att*spot*f*Is*s^q). The ambient of lights whose
 *   att*spot is 1 everywhere is constant, so the host folds it into A' once.
 *
 * Options (-D), chosen by host/shading/kernel_plan.cpp from the scene:
 *   PHONGCL_DIRECTIONAL, PHONGCL_POINT, PHONGCL_SPOT    which light loops exist
 *   PHONGCL_ATTENUATION, PHONGCL_LINEAR_ATTENUATION    attenuation of positional lights
 *   PHONGCL_SPOT_EXPONENT=e | PHONGCL_SPOT_EXPONENT_BITS=b | neither (pow)
 *   PHONGCL_SPOT_T                                     some spot exponent exceeds 32
 *   PHONGCL_SPECULAR                                   some light and material have specular
 *   PHONGCL_SHININESS=q | PHONGCL_SHININESS_BITS=b | neither (pow)
 *   PHONGCL_SPECULAR_T                                 some shininess exceeds 32
 *   PHONGCL_GRAY_SPECULAR                              every light's specular colour is gray
 *   PHONGCL_BLINN, PHONGCL_LOCAL_VIEWER, PHONGCL_DEPTH_CUE
 *   PHONGCL_LIGHTS_IN_CONSTANT, PHONGCL_MATERIALS_IN_CONSTANT
 *   PHONGCL_WRITE_COLOR, PHONGCL_WRITE_UNCLAMPED, PHONGCL_WRITE_RGBA8
 *   PHONGCL_POWER_TABLE | PHONGCL_POWER_EXP2_LOG2 | PHONGCL_POWER_SCHLICK
 *                                                      an approximate highlight power instead
 *                                                      (see "Approximate powers" below)
 *   PHONGCL_HALF_GBUFFER                               positions and normals stored as half
 *   PHONGCL_NO_POSITIONS                               no position plane: the scene reads none
 *   PHONGCL_COVERAGE_MASK                              coverage bytes instead of the material
 *                                                      plane (one material; kernels/lanes.cl)
 *   PHONGCL_LIGHT_LISTS                                each tile's lights only (light culling,
 *                                                      host/shading/light_culling.h), in the
 *                                                      dense order, so skipping a light that
 *                                                      adds exactly 0 changes no bit
 *   PHONGCL_CLAMP_SHORTCUT                             stop summing lights once every lit
 *                                                      pixel of the work-item has saturated
 *                                                      (see "The clamp shortcut" below)
 *   PHONGCL_DROPPED_MIDPOINT                           with the lists and a budget above 0: a
 *                                                      lit pixel gets half its tile's dropped
 *                                                      bounds (tile_midpoints)
 *
 * The memory spaces, the lane loads and stores and the argument list come from
 * kernels/lanes.cl, prepended by the host. bench/NOTES.md ("Each optimization") records
 * what three removed switches measured: library pow for integer powers (15x slower), no
 * unroll hint on the power loops (1.55x), one light per iteration (1.06x). The same file
 * holds light culling's bounds kernels, bound_tiles and bound_work_items, at its end.
 */

#define PREFETCH_ITEMS 8u  /* 512 bytes ahead in each plane */

/* LLVM leaves the power loops counted loops with branches unless told to unroll them. */
#define UNROLL _Pragma("unroll")
#define EXPONENT_BITS_MAX 10  /* kMaxShininess = 1000 < 2^10; spot exponents are at most 128 */

/* ---- Powers x^q, directly ------------------------------------------------------------ */

/* x^q for an integer q < 2^EXPONENT_BITS_MAX, the same in all lanes. The loop is unrolled
 * (LLVM leaves it a loop unless told), so with q a compile-time constant it becomes
 * log2(q) squarings and popcount(q) multiplications; with q known only at run time it
 * costs all ten squarings, and its branches depend on q alone, predicted once per
 * work-item. */
INLINE float16 power_uniform(float16 x, uint q) {
    float16 result = 1.0f;
    UNROLL
    for (uint bit = 0; bit < EXPONENT_BITS_MAX; ++bit) {
        if ((q >> bit) & 1u) result *= x;
        x *= x;  /* dead, and removed, past q's top bit when q is a constant */
    }
    return result;
}

#ifdef PHONGCL_SHININESS_BITS
/* The same with a per-lane q < 2^PHONGCL_SHININESS_BITS (pixels of different materials):
 * each bit multiplies in or not through a select, so the lanes stay in step. */
INLINE float16 power_lanes(float16 x, uint16 q) {
    float16 result = 1.0f;
    UNROLL
    for (uint bit = 0; bit < PHONGCL_SHININESS_BITS; ++bit) {
        result = select(result, result * x, ((q >> bit) & 1u) != 0u);
        x *= x;
    }
    return result;
}

#endif

#ifdef PHONGCL_SPOT_EXPONENT_BITS
/* The same with one exponent e < 2^PHONGCL_SPOT_EXPONENT_BITS for all lanes, branch-free:
 * spot exponents change from light to light, so branching on their bits would mispredict. */
INLINE float16 power_bits(float16 x, uint e) {
    float16 result = 1.0f;
    UNROLL
    for (uint bit = 0; bit < PHONGCL_SPOT_EXPONENT_BITS; ++bit) {
        result = ((e >> bit) & 1u) ? result * x : result;
        x *= x;
    }
    return result;
}
#endif

/* ---- Powers on t = 1 - x ---------------------------------------------------------------
 * Near x = 1, x^q loses everything to rounding: a float x carries an absolute error of up
 * to 2^-24, and x^q multiplies it by q (2e-5 at q = 300, beyond the 2^-16 the tests hold
 * the kernel to). t = 1 - x keeps its relative precision as x approaches 1, and squaring
 * becomes t -> 2t - t^2, multiplying a, b -> a + b - ab: one fma and one add each, twice
 * the cost, which the host only pays for exponents above 32. Each returns 1 - x^q. */
INLINE float16 t_square(float16 t) { return fma(-t, t, t + t); }
INLINE float16 t_multiply(float16 a, float16 b) { return fma(-a, b, a + b); }

INLINE float16 t_power_uniform(float16 t, uint q) {
    float16 result = 0.0f;  /* 1 - x^0 */
    int empty = 1;
    UNROLL
    for (uint bit = 0; bit < EXPONENT_BITS_MAX; ++bit) {
        if ((q >> bit) & 1u) {
            result = empty ? t : t_multiply(result, t);
            empty = 0;
        }
        t = t_square(t);
    }
    return result;
}

#ifdef PHONGCL_SHININESS_BITS
INLINE float16 t_power_lanes(float16 t, uint16 q) {
    float16 result = 0.0f;
    UNROLL
    for (uint bit = 0; bit < PHONGCL_SHININESS_BITS; ++bit) {
        result = select(result, t_multiply(result, t), ((q >> bit) & 1u) != 0u);
        t = t_square(t);
    }
    return result;
}
#endif

#ifdef PHONGCL_SPOT_EXPONENT_BITS
INLINE float16 t_power_bits(float16 t, uint e) {
    float16 result = 0.0f;
    UNROLL
    for (uint bit = 0; bit < PHONGCL_SPOT_EXPONENT_BITS; ++bit) {
        result = ((e >> bit) & 1u) ? t_multiply(result, t) : result;
        t = t_square(t);
    }
    return result;
}
#endif

/* (1 - t)^q for a real q >= 0 through log1p, which keeps t's precision; 0^0 = 1 as pow. */
INLINE float16 t_power_real(float16 t, float16 q) {
    return select(exp(q * log1p(-t)), (float16)1.0f, q == 0.0f);
}

/* 1 - cos of the angle between a and b (unit up to rounding), as |a x b|^2 / (1 + a.b):
 * unlike 1 - a.b it keeps its relative precision as the angle closes, and the norms'
 * rounding only scales it by 1 + O(2^-23). 1 where a.b <= 0, where only max(a.b, 0) = 0
 * matters. */
INLINE float16 one_minus_cos(float16 ax, float16 ay, float16 az, float16 bx, float16 by, float16 bz,
                             float16 a_dot_b) {
    const float16 cx = fma(ay, bz, -az * by);
    const float16 cy = fma(az, bx, -ax * bz);
    const float16 cz = fma(ax, by, -ay * bx);
    const float16 sin2 = fma(cx, cx, fma(cy, cy, cz * cz));
    return select((float16)1.0f, fmin(sin2 / (1.0f + a_dot_b), 1.0f), a_dot_b > 0.0f);
}

/* ---- Approximate powers ----------------------------------------------------------------
 * The cheaper methods of the benchmarks: each replaces the highlight's s^q (the spot factor
 * keeps its exact power) by an approximation of x^q on [0, 1], the same for any real q, so
 * a non-integer shininess costs no more than an integer one. Their error bounds are worked
 * out in host/shading/power_approximation.cpp; the host defines no PHONGCL_SHININESS* or
 * PHONGCL_SPECULAR_T with them. */

/* The material's shininess as each power method wants it. */
typedef struct {
    uint uniform;      /* q when every lane has the same material */
    uint16 lanes;      /* q per lane otherwise */
    float16 real;      /* q as given */
    int same;          /* every lane has the same material */
    int16 table_start; /* where each lane's material's table starts in `tables` */
    __global const float2* tables;  /* PHONGCL_POWER_TABLE: one table per material */
} Shininess;

#ifdef PHONGCL_POWER_TABLE
/* Mesa's shine table: x^q at 256 evenly spaced x, linearly interpolated. Each lane reads its
 * interval's (value, slope) pair from its material's table: LLVM makes the lane loop
 * gathers, and a gather costs far more than the few multiplications of an integer q by
 * squaring, so the table can only pay where q is not an integer. */
INLINE float16 table_power(float16 x, const Shininess* q) {
    const float16 f = x * (float)PHONGCL_POWER_TABLE_INTERVALS;
    /* _sat takes NaN to 0 and the min keeps x = 1 in the last entry: no lane reads outside
     * its table, whatever an unusable lane computed. */
    const int16 k = min(convert_int16_sat(f), PHONGCL_POWER_TABLE_INTERVALS);
    const float16 fraction = f - convert_float16(k);
    int lane_index[PIXELS_PER_ITEM];
    vstore16(q->table_start + k, 0, lane_index);
    float value[PIXELS_PER_ITEM], slope[PIXELS_PER_ITEM];
    for (uint lane = 0; lane < PIXELS_PER_ITEM; ++lane) {
        const float2 entry = q->tables[lane_index[lane]];
        value[lane] = entry.x;
        slope[lane] = entry.y;
    }
    return fma(fraction, vload16(0, slope), vload16(0, value));
}
#endif

#ifdef PHONGCL_POWER_EXP2_LOG2
/* 2^(q log2 x) by the polynomials of kernels/phongcl_shared.h: about 25 vector instructions
 * whatever q is, so dearer than squaring for small integer q, far cheaper than pow. */
INLINE float16 exp2_log2_power(float16 x, float16 q) {
    /* log2 x = e + log2(m), the mantissa m folded into [sqrt(1/2), sqrt(2)) so that
     * log2(m) = t r(t) keeps its relative precision near x = 1, where highlights peak.
     * x >= 0 here, so its sign bit is clear. */
    const int16 bits = as_int16(x);
    const int16 mantissa = bits & 0x007FFFFF;
    const int16 fold = mantissa > 0x003504F3;  /* sqrt(2) = 0x3FB504F3: -1 where folded */
    const float16 m = as_float16(mantissa | 0x3F800000) * select((float16)1.0f, (float16)0.5f, fold);
    const float16 e = convert_float16((bits >> 23) - 127 - fold);
    const float16 t = m - 1.0f;
    float16 r = fma(t, PHONGCL_LOG2_C5, PHONGCL_LOG2_C4);
    r = fma(r, t, PHONGCL_LOG2_C3);
    r = fma(r, t, PHONGCL_LOG2_C2);
    r = fma(r, t, PHONGCL_LOG2_C1);
    r = fma(r, t, PHONGCL_LOG2_C0);
    /* y = q log2 x <= 0; below -127 the power is 0 in float anyway, and 2^-127 built from
     * its exponent bits is exactly 0, so the clamp also keeps the bits in range. */
    const float16 y = fmax(q * fma(t, r, e), -127.0f);
    /* n = rint(y) by adding 1.5 * 2^23, which leaves n in the low mantissa bits: two
     * instructions where PoCL's rint takes about fifteen. */
    const float16 shifted = y + 0x1.8p23f;
    const float16 n = shifted - 0x1.8p23f;
    const float16 f = y - n;
    float16 p = fma(f, PHONGCL_EXP2_D4, PHONGCL_EXP2_D3);
    p = fma(p, f, PHONGCL_EXP2_D2);
    p = fma(p, f, PHONGCL_EXP2_D1);
    const float16 two_to_f = fma(p, f, 1.0f);
    const float16 two_to_n = as_float16((as_int16(shifted) - (0x4B400000 - 127)) << 23);
    /* x = 0 read as 2^-127 above: 0^q is 0 for q > 0 (and 1 for q = 0, which y = 0 gives) */
    return select(two_to_f * two_to_n, (float16)0.0f, (x == 0.0f) & (q > 0.0f));
}
#endif

#ifdef PHONGCL_POWER_SCHLICK
/* Schlick's rational approximation (1994), x / (q - q x + x): exact at x = 0 and 1, one
 * division, and the highlight's width roughly right, but not its shape. */
INLINE float16 schlick_power(float16 x, float16 q) {
    return select(x / fma(q, 1.0f - x, x), (float16)1.0f, q == 0.0f);
}
#endif

/* ---- The two exponentiated factors -------------------------------------------------- */

/* max(s, 0)^q from b = max(s, 0) clamped to 1, or b = 1 - max(s, 0) under PHONGCL_SPECULAR_T. */
INLINE float16 specular_power(float16 b, const Shininess* q) {
#if defined(PHONGCL_POWER_TABLE)
    return table_power(b, q);
#elif defined(PHONGCL_POWER_EXP2_LOG2)
    return exp2_log2_power(b, q->real);
#elif defined(PHONGCL_POWER_SCHLICK)
    return schlick_power(b, q->real);
#elif defined(PHONGCL_SPECULAR_T)
#if defined(PHONGCL_SHININESS)
    return 1.0f - t_power_uniform(b, PHONGCL_SHININESS);
#elif defined(PHONGCL_SHININESS_BITS)
    return 1.0f - (q->same ? t_power_uniform(b, q->uniform) : t_power_lanes(b, q->lanes));
#else
    return t_power_real(b, q->real);  /* some shininess is not an integer: correct, and slow */
#endif
#else
#if defined(PHONGCL_SHININESS)
    return power_uniform(b, PHONGCL_SHININESS);
#elif defined(PHONGCL_SHININESS_BITS)
    return q->same ? power_uniform(b, q->uniform) : power_lanes(b, q->lanes);
#else
    return pow(b, q->real);  /* some shininess is not an integer: correct, and slow */
#endif
#endif
}

/* One surface sample per lane, in eye space; n and v are unit vectors, m is v mirrored
 * about n (R.V = L.M, so Phong's highlight needs no R per light). */
typedef struct {
    float16 nx, ny, nz;
    float16 px, py, pz;
    float16 vx, vy, vz;
    float16 mx, my, mz;
    float16 n_dot_v;
    float16 two_n_dot_v;
} Surface;

INLINE float16 clamp01(float16 x) { return fmin(fmax(x, 0.0f), 1.0f); }

/* ---- Reciprocals without the divider -------------------------------------------------
 * A point light needs 1/|X| and 1/den. PoCL's rsqrt is a square root and a division, so
 * with the attenuation's division that made three divider operations per light, and on the
 * Intel Xeon those three took as long as some 15-24 of the loop's other 40 instructions
 * (bench/NOTES.md, "The dense kernel, per light": 1.25x without them). The 14-bit estimates
 * that AVX-512 has for both, refined by one Newton step on the FMA pipes, are correct to
 * about 2^-22, far inside the exact kernel's 2^-16. Without AVX-512 (another CPU, a GPU)
 * the correctly rounded operations remain. */
#if defined(__AVX512F__)
typedef float Float16Bits __attribute__((vector_size(64)));  /* the builtins' vector type */

/* 1/sqrt(x) for x in [FLT_MIN, FLT_MAX]: y = y0 (1 + e/2) with e = 1 - x y0^2. */
INLINE float16 reciprocal_sqrt(float16 x) {
    const Float16Bits bits = __builtin_bit_cast(Float16Bits, x);
    const float16 y0 = __builtin_bit_cast(float16, __builtin_ia32_rsqrt14ps512_mask(bits, bits, (ushort)0xFFFF));
    const float16 x_y0 = x * y0;
    return fma(y0, 0.5f * fma(-x_y0, y0, 1.0f), y0);
}

/* 1/x for x in [2^-126, FLT_MAX] (0 where 1/x is below FLT_MIN): y = y0 (1 + e), e = 1 - x y0. */
INLINE float16 reciprocal(float16 x) {
    const Float16Bits bits = __builtin_bit_cast(Float16Bits, x);
    const float16 y0 = __builtin_bit_cast(float16, __builtin_ia32_rcp14ps512_mask(bits, bits, (ushort)0xFFFF));
    return fma(y0, fma(-x, y0, 1.0f), y0);
}
#else
INLINE float16 reciprocal_sqrt(float16 x) { return rsqrt(x); }
INLINE float16 reciprocal(float16 x) { return 1.0f / x; }
#endif

/* ---- One light's terms -----------------------------------------------------------------
 * L is never normalized as a vector: each term keeps X, the vector toward the light, and
 * 1/|X|, and a dot product with the unit L is the dot product with X times 1/|X|, one
 * multiplication where normalizing X costs three. N.X has N.L's sign, so the tests on N.L
 * read N.X; the diffuse weight w*max(N.L, 0) is max(N.X, 0) * (w/|X|). */
typedef struct {
    float16 x, y, z;       /* toward the light; a unit vector for a directional light */
    float16 inv_length;    /* 1/|X| */
    float16 n_dot_x;       /* N.X = |X| N.L */
    float16 w;             /* att*spot */
    float16 w_inv_length;  /* w/|X|, the diffuse weight per unit of N.X */
} LightTerm;

/* The unit L, only where a form needs its components (Blinn's H, the powers on t). */
INLINE float16 unit_x(const LightTerm* t) { return t->x * t->inv_length; }
INLINE float16 unit_y(const LightTerm* t) { return t->y * t->inv_length; }
INLINE float16 unit_z(const LightTerm* t) { return t->z * t->inv_length; }

/* The highlight's base as specular_power takes it: s = R.V = L.M (Phong) or s = N.H (Blinn),
 * clamped below at 0 (lanes with N.L <= 0 are discarded after the power). */
INLINE float16 highlight_base(const Surface* s, const LightTerm* term) {
#ifdef PHONGCL_BLINN
    const float16 lx = unit_x(term), ly = unit_y(term), lz = unit_z(term);
    const float16 n_dot_l = term->n_dot_x * term->inv_length;
    /* H = (L + V)/|L + V|; the floor keeps L = -V finite. */
#ifdef PHONGCL_LOCAL_VIEWER
    const float16 hx = lx + s->vx, hy = ly + s->vy, hz = lz + s->vz;
#else
    const float16 hx = lx, hy = ly, hz = lz + 1.0f;
#endif
    const float16 h2 = fmax(fma(hx, hx, fma(hy, hy, hz * hz)), FLT_MIN);
    const float16 n_dot_h = n_dot_l + s->n_dot_v;  /* N.(L + V), not normalized */
#ifdef PHONGCL_SPECULAR_T
    /* 1 - N.H = |N x (L+V)|^2 / (|L+V|^2 + |L+V| N.(L+V)): one_minus_cos with |L+V| kept */
    const float16 h_length = h2 * rsqrt(h2);
    const float16 cx = fma(s->ny, hz, -s->nz * hy);
    const float16 cy = fma(s->nz, hx, -s->nx * hz);
    const float16 cz = fma(s->nx, hy, -s->ny * hx);
    const float16 sin2_h2 = fma(cx, cx, fma(cy, cy, cz * cz));
    return select((float16)1.0f, fmin(sin2_h2 / fma(h_length, n_dot_h, h2), 1.0f), n_dot_h > 0.0f);
#else
    return clamp01(n_dot_h * rsqrt(h2));
#endif
#else
#ifdef PHONGCL_SPECULAR_T
    const float16 lx = unit_x(term), ly = unit_y(term), lz = unit_z(term);
    const float16 l_dot_m = fma(lx, s->mx, fma(ly, s->my, lz * s->mz));
    return one_minus_cos(lx, ly, lz, s->mx, s->my, s->mz, l_dot_m);
#else
#ifdef PHONGCL_LOCAL_VIEWER
    const float16 x_dot_m = fma(term->x, s->mx, fma(term->y, s->my, term->z * s->mz));
#else
    /* With V = (0,0,1), X.M = X.(2 nz N - V) = 2 nz N.X - X.z: one fma on N.X. */
    const float16 x_dot_m = fma(s->two_n_dot_v, term->n_dot_x, -term->z);
#endif
    const float16 l_dot_m = x_dot_m * term->inv_length;
#if defined(PHONGCL_POWER_TABLE) || defined(PHONGCL_POWER_EXP2_LOG2) || defined(PHONGCL_POWER_SCHLICK)
    return clamp01(l_dot_m);  /* the approximations are fitted on [0, 1] */
#else
    /* No upper clamp: L.M exceeds 1 by a few ulp at most, which x^q for q <= 32 (larger q
     * take the powers on t) turns into at most 32 times as many, as the clamp would not undo
     * the rounding below 1 either. */
    return fmax(l_dot_m, 0.0f);
#endif
#endif
#endif
}

/* spot = max(-L.S, 0)^exponent inside the cone (-L.S >= cos cutoff), 0 outside. */
INLINE float16 spot_factor(const LightTerm* term, LIGHT_SPACE const PhongclLight* light) {
    const float sx = -light->spot.x, sy = -light->spot.y, sz = -light->spot.z;
    const float exponent = light->attenuation.w;
#if defined(PHONGCL_SPOT_T)
    const float16 lx = unit_x(term), ly = unit_y(term), lz = unit_z(term);
    const float16 c = fma(lx, sx, fma(ly, sy, lz * sz));
    const float16 t = one_minus_cos(lx, ly, lz, sx, sy, sz, c);
#if defined(PHONGCL_SPOT_EXPONENT)
    const float16 power = 1.0f - t_power_uniform(t, PHONGCL_SPOT_EXPONENT);
#elif defined(PHONGCL_SPOT_EXPONENT_BITS)
    const float16 power = 1.0f - t_power_bits(t, (uint)exponent);
#else
    const float16 power = t_power_real(t, (float16)exponent);  /* some spot exponent is not an integer */
#endif
#else
    const float16 c = fma(term->x, sx, fma(term->y, sy, term->z * sz)) * term->inv_length;
    const float16 x = clamp01(c);
#if defined(PHONGCL_SPOT_EXPONENT)
    const float16 power = power_uniform(x, PHONGCL_SPOT_EXPONENT);
#elif defined(PHONGCL_SPOT_EXPONENT_BITS)
    const float16 power = power_bits(x, (uint)exponent);
#else
    const float16 power = pow(x, (float16)exponent);  /* some spot exponent is not an integer */
#endif
#endif
    return select((float16)0.0f, power, c >= light->spot.w);
}

INLINE LightTerm directional_term(const Surface* s, LIGHT_SPACE const PhongclLight* light) {
    LightTerm term;
    term.x = light->position.x;
    term.y = light->position.y;
    term.z = light->position.z;
    term.inv_length = 1.0f;  /* the host normalized it */
    term.n_dot_x = fma(s->nx, term.x, fma(s->ny, term.y, s->nz * term.z));
    term.w = 1.0f;  /* the host folded any spot factor into the colours */
    term.w_inv_length = 1.0f;
    return term;
}

INLINE LightTerm point_term(const Surface* s, LIGHT_SPACE const PhongclLight* light) {
    LightTerm term;
    term.x = light->position.x - s->px;
    term.y = light->position.y - s->py;
    term.z = light->position.z - s->pz;
    term.n_dot_x = fma(s->nx, term.x, fma(s->ny, term.y, s->nz * term.z));
    /* The floor keeps a light exactly at the surface point finite: X = 0, no diffuse. The
     * host keeps light positions within PHONGCL_POSITION_MAX, so d2 < 2^124 stays finite. */
    const float16 d2 = fmax(fma(term.x, term.x, fma(term.y, term.y, term.z * term.z)), FLT_MIN);
    const float16 inv_d = reciprocal_sqrt(d2);
    term.inv_length = inv_d;
#ifdef PHONGCL_ATTENUATION
#ifdef PHONGCL_LINEAR_ATTENUATION
    const float16 denominator = fma(light->attenuation.z, d2, fma(light->attenuation.y, d2 * inv_d, light->attenuation.x));
#else
    const float16 denominator = fma(light->attenuation.z, d2, light->attenuation.x);
#endif
    /* 1/max(den, 2^-64) is min(1/den, 2^64), the cap; the ceiling is reciprocal's domain
     * (kq d^2 may overflow, and the light's weight there is 0 either way). */
    term.w = reciprocal(fmin(fmax(denominator, 1.0f / PHONGCL_ATTENUATION_MAX), FLT_MAX));
    term.w_inv_length = term.w * inv_d;
#else
    term.w = 1.0f;
    term.w_inv_length = inv_d;
#endif
    return term;
}

INLINE LightTerm spot_term(const Surface* s, LIGHT_SPACE const PhongclLight* light) {
    LightTerm term = point_term(s, light);
    const float16 spot = spot_factor(&term, light);
    term.w *= spot;
    term.w_inv_length *= spot;
    return term;
}

/* The per-light-colour sums, each later multiplied by the material's coefficient. */
typedef struct {
    float16 a_r, a_g, a_b;  /* sum of att*spot*Ia */
    float16 d_r, d_g, d_b;  /* sum of att*spot*Id*max(N.L, 0) */
    float16 s_r, s_g, s_b;  /* sum of att*spot*f*Is*s^q */
} Sums;

INLINE void add_light(Sums* sum, const Surface* s, const Shininess* q, LIGHT_SPACE const PhongclLight* light,
                      const LightTerm* term, int ambient_varies) {
    if (ambient_varies) {
        sum->a_r = fma(term->w, light->ambient.x, sum->a_r);
        sum->a_g = fma(term->w, light->ambient.y, sum->a_g);
        sum->a_b = fma(term->w, light->ambient.z, sum->a_b);
    }
    const float16 w_diffuse = fmax(term->n_dot_x, 0.0f) * term->w_inv_length;
    sum->d_r = fma(w_diffuse, light->diffuse.x, sum->d_r);
    sum->d_g = fma(w_diffuse, light->diffuse.y, sum->d_g);
    sum->d_b = fma(w_diffuse, light->diffuse.z, sum->d_b);
#ifdef PHONGCL_SPECULAR
    /* f = 0 where N.L <= 0: no highlight from a light behind the surface */
    const float16 highlight =
        select((float16)0.0f, specular_power(highlight_base(s, term), q), term->n_dot_x > 0.0f);
    const float16 w_specular = term->w * highlight;
    sum->s_r = fma(w_specular, light->specular.x, sum->s_r);
#ifndef PHONGCL_GRAY_SPECULAR  /* else every light's Is has r = g = b: s_g and s_b are s_r */
    sum->s_g = fma(w_specular, light->specular.y, sum->s_g);
    sum->s_b = fma(w_specular, light->specular.z, sum->s_b);
#endif
#endif
}

/* The least and largest lane, by halves (a handful of shuffles, no branch). */
INLINE float min16(float16 v) {
    const float8 a = fmin(v.lo, v.hi);
    const float4 b = fmin(a.lo, a.hi);
    const float2 c = fmin(b.lo, b.hi);
    return fmin(c.x, c.y);
}
INLINE float max16(float16 v) { return -min16(-v); }

/* ---- The clamp shortcut -----------------------------------------------------------------
 * The colour is clamp(I) with I = kd*Sd + ks*Ss + ka*(A' + Sa) + e, and every light adds
 * terms >= 0 to Sd, Ss and Sa: the host's inputs hold colours, coefficients and attenuations
 * >= 0, f, the spot factor and every power of the highlight (exact, on t, or approximated from a
 * base clamped to [0, 1]) are >= 0, and the selects that drop unusable lanes at the end act on
 * the sums, not in them. Round-to-nearest float addition, multiplication and fma are
 * monotone in each operand when the others are >= 0, so a sum and every expression of the sums
 * below only grow as lights are added. Hence once a lit lane's I, computed from the partial
 * sums with exactly the operations of the end of shade_phong, is >= 1 in a channel, the final I
 * is >= 1 there too, and clamp gives exactly 1.0 either way; the depth cue and the 8-bit
 * quantization act on the clamped value. A work-item whose lit lanes are all >= 1 in all three
 * channels (its other lanes keep emission and global ambient, which no light changes) can stop
 * summing lights, in every loop, and writes the image of the dense kernel bit for bit.
 * Where it would not hold, the host leaves PHONGCL_CLAMP_SHORTCUT out (kernel_plan.cpp):
 * - with PHONGCL_WRITE_UNCLAMPED, the sum itself is written (tests define both to see where
 *   the sums stopped);
 * - where some sum could overflow to Inf: a coefficient of 0 times Inf is NaN, which the clamp
 *   turns into 0, so a later light could still change a saturated lane.
 * Under PHONGCL_GRAY_SPECULAR, Ss is s_r in every channel, as it becomes after the loops. Fast
 * math changes nothing here: the expression has no sum of three terms to reorder, and its one
 * product feeds an fma's addend, which no contraction can fuse. */
#ifdef PHONGCL_CLAMP_SHORTCUT
/* One channel of I from the partial sums, operation for operation as at the end of shade_phong. */
INLINE float16 partial_intensity(float16 kd, float16 sum_d, float16 ks, float16 sum_s, float16 ka, float ambient,
                                 float16 sum_a, float16 e) {
    return fma(kd, sum_d, ks * sum_s) + fma(ka, ambient + sum_a, e);
}

/* The least channel of the lit lanes' partial I: +Inf without a lit lane, -1 where a channel is
 * NaN (which fmin would pass over; the host's bounds keep lit lanes from NaN, and this keeps
 * such a lane from ever counting as saturated). */
INLINE float least_lit_intensity(float16 r, float16 g, float16 b, int16 lit) {
    const float16 lane = select(fmin(fmin(r, g), b), (float16)(-1.0f), isnan(r + g + b));
    return min16(select((float16)INFINITY, lane, lit));
}

#ifdef PHONGCL_GRAY_SPECULAR
#define SUM_S_G sum.s_r
#define SUM_S_B sum.s_r
#else
#define SUM_S_G sum.s_g
#define SUM_S_B sum.s_b
#endif
#define LEAST_LIT_INTENSITY()                                                                     \
    least_lit_intensity(partial_intensity(kd_r, sum.d_r, ks_r, sum.s_r, ka_r, folded_ambient.x, sum.a_r, e_r), \
                        partial_intensity(kd_g, sum.d_g, ks_g, SUM_S_G, ka_g, folded_ambient.y, sum.a_g, e_g), \
                        partial_intensity(kd_b, sum.d_b, ks_b, SUM_S_B, ka_b, folded_ambient.z, sum.a_b, e_b), lit)

/* Before the next light, once `summed` lights (over all the loops) reach next_check; never
 * after the last light, where it would save nothing. A check costs some 30 vector
 * instructions, a mispredicted branch and a chain of dependent operations, about two lights'
 * worth, so it is not repeated blindly: a channel that grows linearly, I = C + g*n with C >= 0, is I_n at n lights
 * and reaches 1 no sooner than at n/I_n lights (n/I_n <= (1 - C)/g whenever I_n <= 1). Past
 * the last light, no more checks; else the next one waits for it, at least
 * PHONGCL_CLAMP_CHECK_LIGHTS more lights and at most four times as many, since real sums grow
 * unevenly (a near light adds far more than a far one) and the least lane at a check is often
 * one that has had few so far. The spacing only decides when to look; whether to stop is the
 * check's alone. bench/NOTES.md ("The clamp shortcut") measures other spacings against this. */
#define NEXT_CHECK(summed, least)                                                                 \
    next_check_after((summed), (least) >= 0.0f ? convert_uint_sat((float)(summed) / (least)) : 0u, light_total)
INLINE uint next_check_after(uint summed, uint linear_estimate, uint light_total) {
    if (linear_estimate >= light_total) return UINT_MAX;
    return min(summed + 4u * PHONGCL_CLAMP_CHECK_LIGHTS, max(summed + PHONGCL_CLAMP_CHECK_LIGHTS, linear_estimate));
}
#define STOP_IF_SATURATED(summed)                                                                 \
    if ((summed) >= next_check) {                                                                 \
        const float least = LEAST_LIT_INTENSITY();                                                \
        if (least >= 1.0f) goto lights_summed;                                                    \
        next_check = NEXT_CHECK((summed), least);                                                 \
    }
#else
#define STOP_IF_SATURATED(summed)
#endif

/* Sums `count` lights of one kind starting at `first`, two per iteration so that their
 * independent chains overlap (see the top of this file); `before` lights of other kinds came
 * first. */
#define LIGHTS_PER_ITERATION 2u
/* The same over a tile's list of light indices (PHONGCL_LIGHT_LISTS): one index load per
 * light more, in the dense loop's order and pairing. */
#define SUM_LISTED_LIGHTS(term_of, list, count, before, ambient_varies)                       \
    {                                                                                         \
        uint m = 0;                                                                           \
        for (; m + 2u <= (count); m += 2u) {                                                  \
            STOP_IF_SATURATED((before) + m)                                                   \
            LIGHT_SPACE const PhongclLight* la = lights + (list)[m];                          \
            LIGHT_SPACE const PhongclLight* lb = lights + (list)[m + 1u];                     \
            const LightTerm a = term_of(&s, la), b = term_of(&s, lb);                         \
            add_light(&sum, &s, &q, la, &a, (ambient_varies));                                \
            add_light(&sum, &s, &q, lb, &b, (ambient_varies));                                \
        }                                                                                     \
        for (; m < (count); ++m) {                                                            \
            STOP_IF_SATURATED((before) + m)                                                   \
            LIGHT_SPACE const PhongclLight* la = lights + (list)[m];                          \
            const LightTerm a = term_of(&s, la);                                              \
            add_light(&sum, &s, &q, la, &a, (ambient_varies));                                \
        }                                                                                     \
    }

#define SUM_LIGHTS(term_of, first, count, before, ambient_varies)                             \
    {                                                                                         \
        LIGHT_SPACE const PhongclLight* light = (first);                                      \
        uint m = 0;                                                                           \
        for (; LIGHTS_PER_ITERATION == 2u && m + 2u <= (count); m += 2u, light += 2) {        \
            STOP_IF_SATURATED((before) + m)                                                   \
            const LightTerm a = term_of(&s, light), b = term_of(&s, light + 1);               \
            add_light(&sum, &s, &q, light, &a, (ambient_varies));                             \
            add_light(&sum, &s, &q, light + 1, &b, (ambient_varies));                         \
        }                                                                                     \
        for (; m < (count); ++m, ++light) {                                                   \
            STOP_IF_SATURATED((before) + m)                                                   \
            const LightTerm a = term_of(&s, light);                                           \
            add_light(&sum, &s, &q, light, &a, (ambient_varies));                             \
        }                                                                                     \
    }

/* The usable-pixel rule of kernels/phongcl_shared.h, on the raw values: the lanes the
 * kernel lights (the others get emission and global ambient only). */
INLINE int16 lit_lanes(float16 px, float16 py, float16 pz, float16 nx, float16 ny, float16 nz, int16 is_background) {
    const int16 normal_usable = (fabs(nx) <= PHONGCL_NORMAL_MAX) & (fabs(ny) <= PHONGCL_NORMAL_MAX) &
                                (fabs(nz) <= PHONGCL_NORMAL_MAX) &
                                (fmax(fabs(nx), fmax(fabs(ny), fabs(nz))) >= PHONGCL_NORMAL_MIN);
    const int16 position_usable = (fabs(px) <= PHONGCL_POSITION_MAX) & (fabs(py) <= PHONGCL_POSITION_MAX) &
                                  (fabs(pz) <= PHONGCL_POSITION_MAX);
    return normal_usable & position_usable & ~is_background;
}

/* The tile of the work-item whose first pixel is `base` (see PHONGCL_TILE_SIZE). */
INLINE uint tile_of(uint base, uint4 tiles) {
    const uint row = base / tiles.x, column = base - row * tiles.x;
    return (row / tiles.z) * tiles.w + column / tiles.y;
}

__kernel void shade_phong(SHADING_KERNEL_PARAMETERS) {
    SHADING_KERNEL_SCALARS
    const uint base = (uint)get_global_id(0) * PIXELS_PER_ITEM;
    if (base >= pixel_count) return;
    const uint count = min((uint)PIXELS_PER_ITEM, pixel_count - base);

    /* The work-item PREFETCH_ITEMS ahead on this thread reads from here: asking for its
     * lines now keeps more memory requests in flight than the out-of-order window does for a
     * kernel this long (OpenCL's prefetch() is a no-op in PoCL; clang's builtin is not). */
    {
        const uint ahead = min(base + PREFETCH_ITEMS * PIXELS_PER_ITEM, pixel_count - 1u);
#ifndef PHONGCL_NO_POSITIONS
        __builtin_prefetch(pos_x + ahead, 0, 0);
        __builtin_prefetch(pos_y + ahead, 0, 0);
        __builtin_prefetch(pos_z + ahead, 0, 0);
#endif
        __builtin_prefetch(normal_x + ahead, 0, 0);
        __builtin_prefetch(normal_y + ahead, 0, 0);
        __builtin_prefetch(normal_z + ahead, 0, 0);
        __builtin_prefetch(material_index + ahead, 0, 0);
    }

    /* The material (or coverage) first: lanes past the end are padded as background pixels
     * and never stored. */
    const uint16 index = load_material16(material_index, base, count);
    const int16 is_background = index == PHONGCL_BACKGROUND;

    /* A work-item that no surface covers (a sixth to a half of a mesh frame's) writes the
     * background and skips the light loop, and the other planes' loads: the branch is the
     * same for all 16 lanes. */
    if (all(is_background)) {
        const float16 r = background.x, g = background.y, b = background.z;
#ifdef PHONGCL_WRITE_UNCLAMPED
        store_rgb(unclamped_r, unclamped_g, unclamped_b, base, count, r, g, b);
#endif
#ifdef PHONGCL_WRITE_COLOR
        store_rgb(out_r, out_g, out_b, base, count, r, g, b);
#endif
#ifdef PHONGCL_WRITE_RGBA8
        store_rgba8(out_rgba8, base, count, r, g, b);
#endif
        return;
    }

    float16 nx = load_plane16(normal_x, base, count, 0.0f);
    float16 ny = load_plane16(normal_y, base, count, 0.0f);
    float16 nz = load_plane16(normal_z, base, count, 1.0f);
#ifdef PHONGCL_NO_POSITIONS
    /* The scene reads no position (no positional light, local viewer or depth cue), and the
     * rasterizer zeroed the normal wherever the position would be unusable: the origin
     * passes the position test and feeds nothing else. */
    const float16 px = 0.0f, py = 0.0f, pz = 0.0f;
#else
    float16 px = load_plane16(pos_x, base, count, 0.0f);
    float16 py = load_plane16(pos_y, base, count, 0.0f);
    float16 pz = load_plane16(pos_z, base, count, 0.0f);
#endif

    /* The usable-pixel rule of kernels/phongcl_shared.h, on the raw values. Unusable lanes
     * compute whatever NaN or Inf their values give (at full speed: only denormals are slow,
     * and those are flushed); the selects at the end discard it. */
    const int16 lit = lit_lanes(px, py, pz, nx, ny, nz, is_background);

    Surface s;
    const float16 inv_n = rsqrt(fma(nx, nx, fma(ny, ny, nz * nz)));
    s.nx = nx * inv_n;
    s.ny = ny * inv_n;
    s.nz = nz * inv_n;
    s.px = px;
    s.py = py;
    s.pz = pz;
#ifdef PHONGCL_LOCAL_VIEWER
    {
        const int16 at_eye = (fabs(px) <= PHONGCL_AT_EYE) & (fabs(py) <= PHONGCL_AT_EYE) & (fabs(pz) <= PHONGCL_AT_EYE);
        const float16 inv_p = rsqrt(fmax(fma(px, px, fma(py, py, pz * pz)), FLT_MIN));
        s.vx = select(-px * inv_p, (float16)0.0f, at_eye);
        s.vy = select(-py * inv_p, (float16)0.0f, at_eye);
        s.vz = select(-pz * inv_p, (float16)1.0f, at_eye);
    }
    s.n_dot_v = fma(s.nx, s.vx, fma(s.ny, s.vy, s.nz * s.vz));
    s.two_n_dot_v = 2.0f * s.n_dot_v;
    /* M = 2(N.V)N - V */
    s.mx = fma(2.0f * s.n_dot_v, s.nx, -s.vx);
    s.my = fma(2.0f * s.n_dot_v, s.ny, -s.vy);
    s.mz = fma(2.0f * s.n_dot_v, s.nz, -s.vz);
#else
    /* V = (0,0,1), written out: the compiler may not drop x*0 or x + 0 itself (x could be
     * Inf, or -0). */
    s.vx = 0.0f;
    s.vy = 0.0f;
    s.vz = 1.0f;
    s.n_dot_v = s.nz;
    s.two_n_dot_v = 2.0f * s.nz;
    s.mx = 2.0f * s.nz * s.nx;
    s.my = 2.0f * s.nz * s.ny;
    s.mz = fma(2.0f * s.nz, s.nz, -1.0f);
#endif

    /* The material of each lane; neighbouring pixels usually share one, and then it is one
     * scalar load per coefficient instead of a 16-lane gather. */
    const uint16 table_index = min(index, material_count - 1u);
    float16 ka_r, ka_g, ka_b, kd_r, kd_g, kd_b, ks_r, ks_g, ks_b, e_r, e_g, e_b;
    Shininess q;
    q.same = all(table_index == table_index.s0);
    if (q.same) {
        MATERIAL_SPACE const PhongclMaterial* m = materials + table_index.s0;
        ka_r = m->ambient.x; ka_g = m->ambient.y; ka_b = m->ambient.z;
        kd_r = m->diffuse.x; kd_g = m->diffuse.y; kd_b = m->diffuse.z;
        ks_r = m->specular.x; ks_g = m->specular.y; ks_b = m->specular.z;
        e_r = m->emission.x; e_g = m->emission.y; e_b = m->emission.z;
        q.real = m->specular.w;
    } else {
        uint lane_index[PIXELS_PER_ITEM];
        float c[13][PIXELS_PER_ITEM];
        vstore16(table_index, 0, lane_index);
        for (uint k = 0; k < PIXELS_PER_ITEM; ++k) {
            MATERIAL_SPACE const PhongclMaterial* m = materials + lane_index[k];
            c[0][k] = m->ambient.x; c[1][k] = m->ambient.y; c[2][k] = m->ambient.z;
            c[3][k] = m->diffuse.x; c[4][k] = m->diffuse.y; c[5][k] = m->diffuse.z;
            c[6][k] = m->specular.x; c[7][k] = m->specular.y; c[8][k] = m->specular.z;
            c[9][k] = m->emission.x; c[10][k] = m->emission.y; c[11][k] = m->emission.z;
            c[12][k] = m->specular.w;
        }
        ka_r = vload16(0, c[0]); ka_g = vload16(0, c[1]); ka_b = vload16(0, c[2]);
        kd_r = vload16(0, c[3]); kd_g = vload16(0, c[4]); kd_b = vload16(0, c[5]);
        ks_r = vload16(0, c[6]); ks_g = vload16(0, c[7]); ks_b = vload16(0, c[8]);
        e_r = vload16(0, c[9]); e_g = vload16(0, c[10]); e_b = vload16(0, c[11]);
        q.real = vload16(0, c[12]);
    }
    q.uniform = (uint)q.real.s0;
    q.lanes = convert_uint16(q.real);
    q.table_start = convert_int16(table_index) * PHONGCL_POWER_TABLE_ENTRIES;
    q.tables = power_tables;

    Sums sum;
    sum.a_r = sum.a_g = sum.a_b = 0.0f;
    sum.d_r = sum.d_g = sum.d_b = 0.0f;
    sum.s_r = sum.s_g = sum.s_b = 0.0f;
#ifdef PHONGCL_ATTENUATION
#define POINT_AMBIENT_VARIES 1
#else
#define POINT_AMBIENT_VARIES 0  /* ambient folded by the host */
#endif
#ifdef PHONGCL_CLAMP_SHORTCUT
    uint next_check = PHONGCL_CLAMP_CHECK_LIGHTS;
#endif
#ifdef PHONGCL_LIGHT_LISTS
    /* Only the lights the host kept for this work-item's tile (host/shading/light_culling.h). */
    const uint tile = tile_of(base, parameters.tiles);
    const uint4 range = tile_ranges[tile];
    __global const uint* listed = tile_lights + range.x;
#ifdef PHONGCL_CLAMP_SHORTCUT
    const uint light_total = range.y + range.z + range.w;
#endif
#ifdef PHONGCL_DIRECTIONAL
    SUM_LISTED_LIGHTS(directional_term, listed, range.y, 0u, 0)
#endif
#ifdef PHONGCL_POINT
    SUM_LISTED_LIGHTS(point_term, listed + range.y, range.z, range.y, POINT_AMBIENT_VARIES)
#endif
#ifdef PHONGCL_SPOT
    SUM_LISTED_LIGHTS(spot_term, listed + range.y + range.z, range.w, range.y + range.z, 1)
#endif
#else
#ifdef PHONGCL_CLAMP_SHORTCUT
    const uint light_total = directional_count + point_count + spot_count;
#endif
#ifdef PHONGCL_DIRECTIONAL
    SUM_LIGHTS(directional_term, lights, directional_count, 0u, 0)
#endif
#ifdef PHONGCL_POINT
    SUM_LIGHTS(point_term, lights + directional_count, point_count, directional_count, POINT_AMBIENT_VARIES)
#endif
#ifdef PHONGCL_SPOT
    SUM_LIGHTS(spot_term, lights + directional_count + point_count, spot_count, directional_count + point_count, 1)
#endif
#endif
#ifdef PHONGCL_CLAMP_SHORTCUT
lights_summed:;
#endif

#ifdef PHONGCL_GRAY_SPECULAR
    sum.s_g = sum.s_b = sum.s_r;  /* the same sums of the same products, bit for bit */
#endif

    /* Unusable lanes keep emission and global ambient only. */
    const float16 ambient_r = select((float16)global_ambient.x, folded_ambient.x + sum.a_r, lit);
    const float16 ambient_g = select((float16)global_ambient.y, folded_ambient.y + sum.a_g, lit);
    const float16 ambient_b = select((float16)global_ambient.z, folded_ambient.z + sum.a_b, lit);
#if defined(PHONGCL_LIGHT_LISTS) && defined(PHONGCL_DROPPED_MIDPOINT)
    /* What the tile's dropped lights add here lies in a range of width W <= 2E; its middle in
     * their place leaves at most W/2 <= E (lit lanes only: the others get nothing from any
     * light). */
    const float4 midpoint = tile_midpoints[tile];
    const float16 lit_r = fma(kd_r, sum.d_r, fma(ks_r, sum.s_r, midpoint.x));
    const float16 lit_g = fma(kd_g, sum.d_g, fma(ks_g, sum.s_g, midpoint.y));
    const float16 lit_b = fma(kd_b, sum.d_b, fma(ks_b, sum.s_b, midpoint.z));
#else
    const float16 lit_r = fma(kd_r, sum.d_r, ks_r * sum.s_r);
    const float16 lit_g = fma(kd_g, sum.d_g, ks_g * sum.s_g);
    const float16 lit_b = fma(kd_b, sum.d_b, ks_b * sum.s_b);
#endif
    const float16 intensity_r = select((float16)0.0f, lit_r, lit) + fma(ka_r, ambient_r, e_r);
    const float16 intensity_g = select((float16)0.0f, lit_g, lit) + fma(ka_g, ambient_g, e_g);
    const float16 intensity_b = select((float16)0.0f, lit_b, lit) + fma(ka_b, ambient_b, e_b);

#ifdef PHONGCL_WRITE_UNCLAMPED
    store_rgb(unclamped_r, unclamped_g, unclamped_b, base, count,
              select(intensity_r, (float16)background.x, is_background),
              select(intensity_g, (float16)background.y, is_background),
              select(intensity_b, (float16)background.z, is_background));
#endif

    float16 color_r = clamp01(intensity_r), color_g = clamp01(intensity_g), color_b = clamp01(intensity_b);
#ifdef PHONGCL_DEPTH_CUE
    /* s0 = clamp(sb + (z0 - zb)(sf - sb)/(zf - zb)) is affine in pos_z: the host folded it
     * into depth_cue.x + depth_cue.y*pos_z, held to [depth_cue.z, depth_cue.w].
     * C' = s0*C + (1 - s0)*C_atm = C_atm + s0*(C - C_atm). */
    const float16 cue_z = select((float16)(-far_distance), pz, lit);  /* unusable: at the far plane */
    const float16 s0 = fmin(fmax(fma(cue_z, depth_cue.y, depth_cue.x), depth_cue.z), depth_cue.w);
    color_r = fma(s0, color_r - depth_cue_color.x, depth_cue_color.x);
    color_g = fma(s0, color_g - depth_cue_color.y, depth_cue_color.y);
    color_b = fma(s0, color_b - depth_cue_color.z, depth_cue_color.z);
#endif
    color_r = select(color_r, (float16)background.x, is_background);
    color_g = select(color_g, (float16)background.y, is_background);
    color_b = select(color_b, (float16)background.z, is_background);

#ifdef PHONGCL_WRITE_COLOR
    store_rgb(out_r, out_g, out_b, base, count, color_r, color_g, color_b);
#endif
#ifdef PHONGCL_WRITE_RGBA8
    store_rgba8(out_rgba8, base, count, color_r, color_g, color_b);
#endif
}


/* ---- Light culling's first step ---------------------------------------------------------
 * What the host needs to bound every light's contribution to a tile (light_culling.cpp):
 * per work-item, the box of its lit pixels' positions, the box of their normals as
 * shade_phong normalizes them (the same expression under the same build options, so the
 * same floats), and its materials' largest coefficients and smallest shininess. It lives
 * in this file so that it is built, and reads the G-buffer, exactly as the shading does. */
/* A box of vectors, lane by lane. */
typedef struct {
    float16 lo_x, lo_y, lo_z, hi_x, hi_y, hi_z;
} LaneBox;

INLINE void empty_box(LaneBox* b) {
    b->lo_x = b->lo_y = b->lo_z = INFINITY;
    b->hi_x = b->hi_y = b->hi_z = -INFINITY;
}

/* The least and the largest of each lane's running value and its new one where `lit`: one
 * masked compare and one blend each. A lit pixel's values are finite (lit_lanes), so there is
 * no NaN for fmin and fmax to test for, which cost a third more instructions. */
INLINE float16 lower_where(float16 running, float16 value, int16 lit) {
    return select(running, value, lit & (value < running));
}
INLINE float16 higher_where(float16 running, float16 value, int16 lit) {
    return select(running, value, lit & (value > running));
}

/* Widens each lane's box by its (x, y, z) where `lit`. */
INLINE void widen_box(LaneBox* b, float16 x, float16 y, float16 z, int16 lit) {
    b->lo_x = lower_where(b->lo_x, x, lit);
    b->lo_y = lower_where(b->lo_y, y, lit);
    b->lo_z = lower_where(b->lo_z, z, lit);
    b->hi_x = higher_where(b->hi_x, x, lit);
    b->hi_y = higher_where(b->hi_y, y, lit);
    b->hi_z = higher_where(b->hi_z, z, lit);
}

/* Running extremes of the values a tile's bounds are made of, lane by lane: each lane keeps
 * its own minimum and maximum over the groups of 16 pixels it is given, and the 16 lanes are
 * reduced once, at the end. min and max round nothing, so the order of the groups changes
 * no value. */
typedef struct {
    LaneBox positions, normals, mirrors;  /* P, the unit N, M = 2(N.V)N - V */
    float16 offset_lo, offset_hi;         /* N.P */
    float16 m_offset_lo;                  /* M.P */
    float4 ka, kd, ks;  /* the largest coefficients; ks.w the least shininess with a highlight */
    float4 kd_min;      /* the least diffuse coefficients */
    /* Where the scene has at most 32 materials: each lane's materials as bits, folded into
     * the coefficients once, at the end. Else folded as they come, one group at a time. */
    uint16 seen_materials;
    uint previous_material;
    int any_lit;
} BoundsAccumulator;

/* The scenes whose materials fit the bits of BoundsAccumulator.seen_materials. */
#define BOUNDS_MATERIAL_BITS 32u

INLINE void start_bounds(BoundsAccumulator* a) {
    empty_box(&a->positions);
    empty_box(&a->normals);
    empty_box(&a->mirrors);
    a->offset_lo = a->m_offset_lo = INFINITY;
    a->offset_hi = -INFINITY;
    a->ka = a->kd = (float4)(0.0f);
    a->kd_min = (float4)(INFINITY);
    a->ks = (float4)(0.0f, 0.0f, 0.0f, INFINITY);
    a->seen_materials = (uint16)(0u);
    a->previous_material = 0xFFFFFFFFu;
    a->any_lit = 0;
}

/* Widens the coefficients by one material's. */
INLINE void fold_material(BoundsAccumulator* a, MATERIAL_SPACE const PhongclMaterial* m) {
    a->ka = fmax(a->ka, m->ambient);
    a->kd = fmax(a->kd, m->diffuse);
    a->kd_min = fmin(a->kd_min, m->diffuse);
    /* Only a material with a highlight bounds the shininess: a matte one's q = 0 would
     * otherwise make every tile's highlight bound 1. */
    const int shiny = any(m->specular.xyz != (float3)(0.0f));
    a->ks = (float4)(fmax(a->ks.xyz, m->specular.xyz), shiny ? fmin(a->ks.w, m->specular.w) : a->ks.w);
}

/* Folds the materials the lanes have seen as bits (none where they were folded as they came). */
INLINE void fold_seen_materials(BoundsAccumulator* a, MATERIAL_SPACE const PhongclMaterial* materials) {
    const uint8 s8 = a->seen_materials.lo | a->seen_materials.hi;
    const uint4 s4 = s8.lo | s8.hi;
    const uint2 s2 = s4.lo | s4.hi;
    for (uint bits = s2.x | s2.y; bits != 0u; bits &= bits - 1u)
        fold_material(a, materials + (31u - clz(bits & (0u - bits))));  /* the lowest bit's */
}

/* Adds the `count` pixels from `base`: their lit ones only, with the normals as shade_phong
 * normalizes them and M as it forms it (the same expressions under the same build options,
 * so the same floats). */
INLINE void add_to_bounds(BoundsAccumulator* a, GBUFFER_PLANE pos_x, GBUFFER_PLANE pos_y, GBUFFER_PLANE pos_z,
                          GBUFFER_PLANE normal_x, GBUFFER_PLANE normal_y, GBUFFER_PLANE normal_z,
                          MATERIAL_PLANE material_index, MATERIAL_SPACE const PhongclMaterial* materials,
                          uint material_count, uint base, uint count) {
    const float16 px = load_plane16(pos_x, base, count, 0.0f);
    const float16 py = load_plane16(pos_y, base, count, 0.0f);
    const float16 pz = load_plane16(pos_z, base, count, 0.0f);
    const float16 nx = load_plane16(normal_x, base, count, 0.0f);
    const float16 ny = load_plane16(normal_y, base, count, 0.0f);
    const float16 nz = load_plane16(normal_z, base, count, 1.0f);
    const uint16 index = load_material16(material_index, base, count);
    const int16 lit = lit_lanes(px, py, pz, nx, ny, nz, index == PHONGCL_BACKGROUND);
    if (!any(lit)) return;
    a->any_lit = 1;

    const float16 inv_n = rsqrt(fma(nx, nx, fma(ny, ny, nz * nz)));
    const float16 ux = nx * inv_n, uy = ny * inv_n, uz = nz * inv_n;
    widen_box(&a->positions, px, py, pz, lit);
    widen_box(&a->normals, ux, uy, uz, lit);
    /* N.P, the offset of each pixel's tangent plane: over a floor, however it is tilted,
     * N.(P_light - P) is the light's height, which an axis-aligned box cannot tell. */
    const float16 offset = fma(ux, px, fma(uy, py, uz * pz));
    a->offset_lo = lower_where(a->offset_lo, offset, lit);
    a->offset_hi = higher_where(a->offset_hi, offset, lit);

    /* M = 2(N.V)N - V as shade_phong forms it (R.V = L.M), and M.P, which bound the
     * highlight of a far light as N and N.P bound its N.L. */
#ifdef PHONGCL_LOCAL_VIEWER
    const int16 at_eye = (fabs(px) <= PHONGCL_AT_EYE) & (fabs(py) <= PHONGCL_AT_EYE) & (fabs(pz) <= PHONGCL_AT_EYE);
    const float16 inv_p = rsqrt(fmax(fma(px, px, fma(py, py, pz * pz)), FLT_MIN));
    const float16 vx = select(-px * inv_p, (float16)0.0f, at_eye);
    const float16 vy = select(-py * inv_p, (float16)0.0f, at_eye);
    const float16 vz = select(-pz * inv_p, (float16)1.0f, at_eye);
    const float16 n_dot_v = fma(ux, vx, fma(uy, vy, uz * vz));
    const float16 mx = fma(2.0f * n_dot_v, ux, -vx), my = fma(2.0f * n_dot_v, uy, -vy), mz = fma(2.0f * n_dot_v, uz, -vz);
#else
    const float16 mx = 2.0f * uz * ux, my = 2.0f * uz * uy, mz = fma(2.0f * uz, uz, -1.0f);
#endif
    const float16 mirror_offset = fma(mx, px, fma(my, py, mz * pz));
    widen_box(&a->mirrors, mx, my, mz, lit);
    a->m_offset_lo = lower_where(a->m_offset_lo, mirror_offset, lit);

    /* With few materials, a bit per lane: no reduction across lanes and no branch, where a
     * per-group reduction took a third of bound_tiles's time on the benchmark's floor. */
    if (material_count <= BOUNDS_MATERIAL_BITS) {
        a->seen_materials |= select((uint16)(0u), (uint16)(1u) << min(index, material_count - 1u), lit);
        return;
    }
    /* Else neighbouring pixels usually share one material: then one read (none when the
     * last group's was the same), else one per lit lane. */
    const uint16 lit_index = select((uint16)0xFFFFFFFFu, min(index, material_count - 1u), lit);
    const uint8 m8 = min(lit_index.lo, lit_index.hi);
    const uint4 m4 = min(m8.lo, m8.hi);
    const uint2 m2 = min(m4.lo, m4.hi);
    const uint lowest = min(m2.x, m2.y);
    const int uniform = all((lit_index == lowest) | (lit == 0));
    uint lane_index[PIXELS_PER_ITEM];
    vstore16(lit_index, 0, lane_index);
    for (uint k = 0; k < (uniform ? 1u : PIXELS_PER_ITEM); ++k) {
        const uint material = uniform ? lowest : lane_index[k];
        if (material == 0xFFFFFFFFu || material == a->previous_material) continue;
        a->previous_material = material;
        fold_material(a, materials + material);
    }
}

/* The record: the lanes reduced, the materials seen as bits folded in. */
INLINE PhongclItemBounds finish_bounds(BoundsAccumulator* a, MATERIAL_SPACE const PhongclMaterial* materials) {
    fold_seen_materials(a, materials);
    PhongclItemBounds out;
    if (!a->any_lit) {
        out.position_min = (float4)(0.0f);  /* w = 0: nothing here is lit */
        return out;
    }
    const LaneBox* p = &a->positions;
    const LaneBox* n = &a->normals;
    const LaneBox* m = &a->mirrors;
    out.position_min = (float4)(min16(p->lo_x), min16(p->lo_y), min16(p->lo_z), 1.0f);
    out.position_max = (float4)(max16(p->hi_x), max16(p->hi_y), max16(p->hi_z), 0.0f);
    out.normal_min = (float4)(min16(n->lo_x), min16(n->lo_y), min16(n->lo_z), min16(a->offset_lo));
    out.normal_max = (float4)(max16(n->hi_x), max16(n->hi_y), max16(n->hi_z), max16(a->offset_hi));
    out.mirror_min = (float4)(min16(m->lo_x), min16(m->lo_y), min16(m->lo_z), min16(a->m_offset_lo));
    out.mirror_max = (float4)(max16(m->hi_x), max16(m->hi_y), max16(m->hi_z), 0.0f);
    out.ambient_max = a->ka;
    out.diffuse_max = a->kd;
    out.specular_max = a->ks;
    out.diffuse_min = (float4)(a->kd_min.xyz, 0.0f);
    return out;
}

/* One record per work-item of shade_phong; the host merges them into tiles (each work-item
 * belongs to the tile of its first pixel, so this holds for any frame width). */
__kernel void bound_work_items(GBUFFER_PLANE pos_x, GBUFFER_PLANE pos_y, GBUFFER_PLANE pos_z,
                               GBUFFER_PLANE normal_x, GBUFFER_PLANE normal_y, GBUFFER_PLANE normal_z,
                               MATERIAL_PLANE material_index, MATERIAL_SPACE const PhongclMaterial* materials,
                               const PhongclShadingParameters parameters, __global PhongclItemBounds* bounds) {
    const uint item = (uint)get_global_id(0);
    const uint pixel_count = parameters.sizes.x, material_count = parameters.sizes.y;
    const uint base = item * PIXELS_PER_ITEM;
    if (base >= pixel_count) return;
    BoundsAccumulator a;
    start_bounds(&a);
    add_to_bounds(&a, pos_x, pos_y, pos_z, normal_x, normal_y, normal_z, material_index, materials, material_count,
                  base, min((uint)PIXELS_PER_ITEM, pixel_count - base));
    bounds[item] = finish_bounds(&a, materials);
}

/* One record per tile, for a frame whose width and tile side are multiples of 16: then each
 * of shade_phong's work-items is one row of one tile, and a work-item here walks a whole
 * tile, row by row, reducing its lanes once. The records equal bound_work_items's merged by
 * tile (min and max are exact), at a sixteenth of the reductions and of the bytes written.
 * grid: the frame's width and height, the tile side, the tiles per row. */
__kernel void bound_tiles(GBUFFER_PLANE pos_x, GBUFFER_PLANE pos_y, GBUFFER_PLANE pos_z,
                          GBUFFER_PLANE normal_x, GBUFFER_PLANE normal_y, GBUFFER_PLANE normal_z,
                          MATERIAL_PLANE material_index, MATERIAL_SPACE const PhongclMaterial* materials,
                          const PhongclShadingParameters parameters, __global PhongclItemBounds* bounds,
                          const uint4 grid, const uint tile_count) {
    const uint tile = (uint)get_global_id(0);
    if (tile >= tile_count) return;
    const uint material_count = parameters.sizes.y;
    const uint width = grid.x, height = grid.y, side = grid.z;
    const uint x0 = (tile % grid.w) * side, y0 = (tile / grid.w) * side;
    const uint x1 = min(width, x0 + side), y1 = min(height, y0 + side);
    BoundsAccumulator a;
    start_bounds(&a);
    for (uint y = y0; y < y1; ++y)
        for (uint x = x0; x < x1; x += PIXELS_PER_ITEM) {
            /* Rows of a tile are a frame's width apart, which the hardware's prefetchers do
             * not follow: ask for the lines two rows down now. */
            const uint ahead = min(y + 2u, height - 1u) * width + x;
            __builtin_prefetch(pos_x + ahead, 0, 0);
            __builtin_prefetch(pos_y + ahead, 0, 0);
            __builtin_prefetch(pos_z + ahead, 0, 0);
            __builtin_prefetch(normal_x + ahead, 0, 0);
            __builtin_prefetch(normal_y + ahead, 0, 0);
            __builtin_prefetch(normal_z + ahead, 0, 0);
            __builtin_prefetch(material_index + ahead, 0, 0);
            add_to_bounds(&a, pos_x, pos_y, pos_z, normal_x, normal_y, normal_z, material_index, materials,
                          material_count, y * width + x, min((uint)PIXELS_PER_ITEM, x1 - x));
        }
    bounds[tile] = finish_bounds(&a, materials);
}
