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
typedef uint phongcl_uint;
#else
#include <CL/cl_platform.h>
typedef cl_float4 phongcl_float4;
typedef cl_uint phongcl_uint;
#endif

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

#endif /* PHONGCL_SHARED_H */
