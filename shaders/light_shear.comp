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
//
// For a point light the grid is projective: six faces of a cube around the light
// (P.light_faces, CubeFrame in src/gpu/light_grid.rs), each with depth slices, packed
// into one image. A column at fixed (u, v) of a face is the ray from the light along
// (±1, u, v); the thread for it walks it outward from the light.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "params.glsl"

layout(set = PASS_SET, binding = DENSITY_BINDING) uniform sampler3D density_tex;
layout(set = PASS_SET, binding = LIGHT_BINDING) uniform writeonly image3D light_img;

#include "model.glsl"

// Volume point of the light grid's texture coordinate t.
vec3 unmap(vec3 t) {
    vec4 h = vec4(t, 1.0);
    return vec3(dot(P.light_unmap[0], h), dot(P.light_unmap[1], h), dot(P.light_unmap[2], h));
}

// One column of the cube grid around a point light: each workgroup fills a tile of 8×8
// columns, the tiles numbered face after face (P.light_columns). Its slice points are
// placed from the face's reference point (see params.glsl), so that they keep their
// precision however far the light is.
void cube_column() {
    uint tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uvec4 totals = P.light_columns[3];
    if (tile >= totals.y) {
        return;
    }
    uint kept = 0u;
    for (uint i = 1u; i < totals.x; ++i) {
        if (tile >= P.light_columns[i / 2u][2u * (i % 2u) + 1u]) {
            kept = i;
        }
    }
    uint f = P.light_columns[kept / 2u][2u * (kept % 2u)];
    tile -= P.light_columns[kept / 2u][2u * (kept % 2u) + 1u];
    vec4 g0 = P.light_faces[FACE_VECS * f];
    vec4 g1 = P.light_faces[FACE_VECS * f + 1u];
    vec4 g2 = P.light_faces[FACE_VECS * f + 2u];
    vec4 g3 = P.light_faces[FACE_VECS * f + 3u];
    int slices = int(g1.z);
    uvec2 size = uvec2(g1.xy);
    uint tiles_x = (size.x + 7u) / 8u;
    uvec2 id = uvec2(tile % tiles_x, tile / tiles_x) * 8u + gl_LocalInvocationID.xy;
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    uint a = f / 2u;
    uint b = (a + 1u) % 3u;
    uint c = (a + 2u) % 3u;
    float sgn = f % 2u == 0u ? 1.0 : -1.0;
    // u − u_r and u of the column.
    vec2 duv = g0.xy + (vec2(id) + 0.5) / g0.zw;
    vec2 uv = g3.xy + duv;
    vec3 dir = vec3(0.0);
    dir[a] = sgn;
    dir[b] = uv.x;
    dir[c] = uv.y;
    // World length per unit depth, and the ray in volume units per world length.
    float lambda = length(dir * P.vol_size);
    vec3 w = dir / lambda;
    // Slice 0's point p = r + q: q_a = slice0 − r_a, q_bc = D_r·(u − u_r) + sign·q_a·u; and
    // its depth (0 when the light is inside the box's slab: slice 0 is the light).
    float qa = sgn * (g2.w - g3.w);
    vec3 o;
    o[a] = g2.w;
    o[b] = 0.5 + g3.z * duv.x + qa * uv.x;
    o[c] = 0.5 + g3.z * duv.y + qa * uv.y;
    float d0 = g3.z + qa;
    vec2 span = material_interval(o, w);
    float step_s = lambda / g1.w;
    float tau = 0.0;
    uint samples = 0u;
    float prev = -d0 * lambda;
    for (int k = 0; k < slices; ++k) {
        float s = float(k) * step_s;
        samples += add_segment_depth(tau, o, w, max(prev, span.x), min(s, span.y));
        tau = min(tau, P.tau_cap);
        imageStore(light_img, ivec3(g2.xyz) + ivec3(ivec2(id), k), vec4(tau));
        prev = s;
    }
    if (COUNT_SAMPLES) {
        atomicAdd(counters.rows[(id.y + f * 131u) % P.light_res], samples);
    }
}

void main() {
    if (LIGHT_KIND == LIGHT_POINT) {
        cube_column();
        return;
    }
    ivec3 size = imageSize(light_img);
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= uint(size.x) || id.y >= uint(size.y)) {
        return;
    }
    int n = size.z;
    // Toward the light, volume units per world length (as in optical_depth_to_light).
    vec3 w = P.light_dir / P.vol_size;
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
        tau = min(tau, P.tau_cap);
        imageStore(light_img, ivec3(ivec2(id), first + m * dir), vec4(tau));
        hi = lo;
    }
    if (COUNT_SAMPLES) {
        atomicAdd(counters.rows[id.y % P.light_res], samples);
    }
}
