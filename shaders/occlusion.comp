#version 460
// The local-occlusion volume: at every voxel centre of an occlusion_res³ grid, the mean
// transmittance to the outside of the material over the fixed Fibonacci set of directions,
// V(x) = (1/n) Σ_j exp(−τ(x, ω_j)): the fraction of a constant sky that reaches x. A cell's
// interior sees the sky only through the openings of its walls, so it comes out darker than
// an open face. The march multiplies the sky's radiance by it; the multiple-scattering pass
// uses it as the sky's single-scattered source.
//
// occlusion_method = "sweep" finds the same mean by sweeping the grid once per direction
// (short characteristics, as the ordinates of shaders/scatter.comp): T(x, ω) = T(p, ω) ·
// exp(−τ(x → p)), p where the ray x + sω crosses the slice occlusion_hop slices downstream
// (bilinear in that slice's nodes). Directions are swept in six groups by the axis and sign
// of their largest component, so that every direction of a group steps through the same
// slices; one dispatch that sorts the directions into their groups (mode 3), one per group
// and slice (mode 1), each node of the slice adding its group's transmittances to a running
// sum, then one that writes the volume (mode 2).

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

// mode 0: march every node (occlusion_method = "march"); 1: the step-th slice of direction
// group `group`; 2: the volume from the sums; 3: the table of directions by group.
layout(push_constant) uniform Step {
    uint group;
    uint step;
    uint mode;
    uint pad;
} S;

#include "params.glsl"

layout(set = PASS_SET, binding = DENSITY_BINDING) uniform sampler3D density_tex;
layout(set = PASS_SET, binding = OCCLUSION_BINDING) uniform writeonly image3D occlusion_img;
// The sweep's running sums (one float per node, x fastest); the table of directions (eight
// words, the first six each group's count, then every direction as four floats, group by
// group); and per direction of the table, a ring of occlusion_hop + 1 slices of
// transmittance (n² floats each, in the slice's own axes).
layout(std430, set = PASS_SET, binding = SWEEP_BINDING) buffer Sweep {
    float values[];
} sweep;

#include "model.glsl"
#include "phase.glsl"

// Optical depth past which a direction's transmittance (< 1e-4) no longer matters.
const float TAU_OPAQUE = 9.2;

// Mode 3, one invocation: the directions sorted by group, in the order of the set within each.
void sort_directions(uint n3) {
    uint dirs = P.occlusion_dirs;
    uint at = n3 + 8u;
    for (uint g = 0u; g < 6u; ++g) {
        uint count = 0u;
        for (uint j = 0u; j < dirs; ++j) {
            vec3 w = fibonacci_dir(j, dirs);
            vec3 dv = w / P.vol_size;
            uint a = sweep_axis(abs(dv));
            if (2u * a + uint(dv[a] > 0.0) == g) {
                sweep.values[at] = w.x;
                sweep.values[at + 1u] = w.y;
                sweep.values[at + 2u] = w.z;
                sweep.values[at + 3u] = 0.0;
                at += 4u;
                count += 1u;
            }
        }
        sweep.values[n3 + g] = uintBitsToFloat(count);
    }
}

// Mode 1: node (u, v) of the S.step-th slice of group S.group, counted from the face its
// directions leave by.
void sweep_step(uvec2 uv) {
    uint n = P.occlusion_res;
    if (uv.x >= n || uv.y >= n) {
        return;
    }
    uint a = S.group / 2u;
    bool forward = (S.group & 1u) != 0u;
    uint b = (a + 1u) % 3u;
    uint c = (a + 2u) % 3u;
    ivec3 node;
    node[a] = forward ? int(n - 1u - S.step) : int(S.step);
    node[b] = int(uv.x);
    node[c] = int(uv.y);
    vec3 x = (vec3(node) + 0.5) / float(n);
    uint dirs = P.occlusion_dirs;
    uint hop = P.occlusion_hop;
    uint ring = hop + 1u;
    uint n3 = n * n * n;
    uint slice = n * n;
    uint rings = n3 + 8u + 4u * dirs;
    uint first = 0u;
    for (uint g = 0u; g < S.group; ++g) {
        first += floatBitsToUint(sweep.values[n3 + g]);
    }
    uint count = floatBitsToUint(sweep.values[n3 + S.group]);
    float sum = 0.0;
    for (uint j = first; j < first + count; ++j) {
        uint e = n3 + 8u + 4u * j;
        vec3 w = vec3(sweep.values[e], sweep.values[e + 1u], sweep.values[e + 2u]);
        vec3 dv = w / P.vol_size;
        vec3 adv = abs(dv);
        // World length to the slice downstream, and where the ray crosses it in that
        // slice's node coordinates; past the outer nodes (within half a spacing of a side
        // face) and within `hop` slices of the exit face the node marches its own ray.
        float t_down = float(hop) / (float(n) * adv[a]);
        vec2 at = vec2(uv) + float(hop) * vec2(dv[b], dv[c]) / adv[a];
        bool inside = all(greaterThanEqual(at, vec2(0.0))) && all(lessThanEqual(at, vec2(float(n - 1u))));
        float t;
        if (S.step < hop || !inside) {
            t = exp(-optical_depth_along(x, w, 3.0e38, TAU_OPAQUE, P.scatter_step));
        } else {
            // The segment, inside the box, in equal midpoint steps no longer than the pass's
            // step (extinction is 0 wherever the material is not, so no clipping is needed).
            float steps = ceil(t_down / P.scatter_step);
            float h = t_down / steps;
            float tau = 0.0;
            for (float k = 0.5; k < steps; k += 1.0) {
                tau += extinction_at(x + dv * (k * h));
            }
            tau *= h;
            g_shadow_samples += uint(steps);
            ivec2 lo = clamp(ivec2(floor(at)), ivec2(0), ivec2(max(int(n) - 2, 0)));
            vec2 fr = at - vec2(lo);
            uint base = rings + (j * ring + (S.step - hop) % ring) * slice;
            float t_far = 0.0;
            for (int k = 0; k < 4; ++k) {
                ivec2 o = ivec2(k & 1, k >> 1);
                float wgt = bilinear_weight(fr, o);
                uint i = uint(min(lo.y + o.y, int(n) - 1)) * n + uint(min(lo.x + o.x, int(n) - 1));
                t_far += wgt * sweep.values[base + i];
            }
            t = exp(-tau) * t_far;
        }
        sweep.values[rings + (j * ring + S.step % ring) * slice + uv.y * n + uv.x] = t;
        sum += t;
    }
    uint voxel = (uint(node.z) * n + uint(node.y)) * n + uint(node.x);
    sweep.values[voxel] = (S.group == 0u ? 0.0 : sweep.values[voxel]) + sum;
    if (COUNT_SAMPLES) {
        atomicAdd(counters.rows[uint(node.z)], g_shadow_samples);
    }
}

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (S.mode == 1u) {
        sweep_step(id.xy);
        return;
    }
    uint n = P.occlusion_res;
    if (S.mode == 3u) {
        if (all(equal(id, uvec3(0u)))) {
            sort_directions(n * n * n);
        }
        return;
    }
    if (any(greaterThanEqual(id, uvec3(n)))) {
        return;
    }
    if (S.mode == 2u) {
        float v = sweep.values[(id.z * n + id.y) * n + id.x] / float(P.occlusion_dirs);
        imageStore(occlusion_img, ivec3(id), vec4(v));
        return;
    }
    vec3 p = (vec3(id) + 0.5) / float(n);
    uint dirs = P.occlusion_dirs;
    float v = 0.0;
    for (uint j = 0u; j < dirs; ++j) {
        float tau = optical_depth_along(p, fibonacci_dir(j, dirs), 3.0e38, TAU_OPAQUE, P.scatter_step);
        v += exp(-tau);
    }
    imageStore(occlusion_img, ivec3(id), vec4(v / float(dirs)));
    if (COUNT_SAMPLES) {
        atomicAdd(counters.rows[id.z], g_shadow_samples);
    }
}
