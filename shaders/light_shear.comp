#version 460
// Pass 1, shear variant: fills a light volume laid out on a grid sheared along a directional
// light (shear-warp's factorization, Lacroute & Levoy 1994), in which every column of texels
// lies on one light ray. One thread owns a column: it walks the column away from the light
// and carries the running optical depth, adding the exact segment between consecutive
// texels (midpoint substeps no longer than the shadow step, clipped to the material like the
// march), and stores it at every texel. O(N³) samples like the sweep, but nothing is
// resampled between slices, so there is no diffusion: τ at a texel is the march's τ from that
// point, to the midpoint rule's order. The march reads the grid through the affine map
// P.light_map (volume point → texture coordinate); this pass places texels by its inverse
// P.light_unmap. Image z runs along the light's dominant axis, x and y across it.
// Directional lights only.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "params.glsl"

layout(set = 0, binding = 1) uniform sampler3D density_tex;
layout(set = 0, binding = 2) uniform writeonly image3D light_img;

#define OCCUPANCY_BINDING 3
#define COUNTERS_BINDING 4
#include "model.glsl"

// Volume point of the light grid's texture coordinate t.
vec3 unmap(vec3 t) {
    vec4 h = vec4(t, 1.0);
    return vec3(dot(P.light_unmap[0], h), dot(P.light_unmap[1], h), dot(P.light_unmap[2], h));
}

void main() {
    ivec3 size = imageSize(light_img);
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= uint(size.x) || id.y >= uint(size.y)) {
        return;
    }
    int n = size.z;
    // Toward the light, volume units per world length (as in optical_depth_to_light).
    vec3 w = P.light_dir.xyz / P.vol_size.xyz;
    vec2 uv = (vec2(id) + 0.5) / vec2(size.xy);
    // World length along the light from one texel of the column to the next (positive when
    // higher slices lie toward the light).
    vec3 step_p = unmap(vec3(uv, 1.5 / float(n))) - unmap(vec3(uv, 0.5 / float(n)));
    float ds = dot(step_p, w) / dot(w, w);
    int first = ds > 0.0 ? n - 1 : 0;
    int dir = ds > 0.0 ? -1 : 1;
    float delta = abs(ds);
    // The column's point nearest the light, and where its ray holds material: the texel m
    // steps farther from the light sits at s = −m·delta.
    vec3 o = unmap(vec3(uv, (float(first) + 0.5) / float(n)));
    vec2 span = material_interval(o, w);
    float tau = 0.0;
    uint samples = 0u;
    float hi = span.y;
    for (int m = 0; m < n; ++m) {
        float lo = -float(m) * delta;
        samples += add_segment_depth(tau, o, w, max(lo, span.x), min(hi, span.y));
        tau = min(tau, P.shadow.y);
        imageStore(light_img, ivec3(ivec2(id), first + m * dir), vec4(tau));
        hi = lo;
    }
    if (COUNT_SAMPLES) {
        atomicAdd(counters.rows[id.y % uint(n)], samples);
    }
}
