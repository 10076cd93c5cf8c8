#version 460
// Pass 1, sweep variant: fills the light volume slice by slice along the light's dominant
// axis, O(N^3) work instead of the per-voxel march's O(N^3 * S). One dispatch per slice,
// starting at the slice nearest the light; every thread owns one column of the volume along
// that axis (its lateral coordinates) and, in each slice, takes the optical depth of the
// previous slice where the light ray through its voxel centre crosses it (bilinear in that
// slice: the resampling that diffuses shadows at oblique light angles), plus the optical depth
// of the short segment between the two slices (midpoint substeps no longer than the shadow
// step, clipped to the material like the march). The running optical depth is carried in f32 in a two-slice buffer, whatever the light
// volume's format. Voxels of the first slice, and voxels whose light ray leaves the box
// sideways before the previous slice, march to the light directly. Directional lights only.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "params.glsl"

layout(set = 0, binding = 1) uniform sampler3D density_tex;
layout(set = 0, binding = 2) uniform writeonly image3D light_img;
layout(std430, set = 0, binding = 3) buffer Carry {
    float tau[]; // two slices of n * n, ping-pong by the step's parity
} carry;
layout(push_constant) uniform Sweep {
    uint step; // 0 = the slice nearest the light
} S;

#define OCCUPANCY_BINDING 4
#define COUNTERS_BINDING 5
#include "model.glsl"

void main() {
    uint n = P.dims.z;
    uvec2 id = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(id, uvec2(n)))) {
        return;
    }
    // Toward the light, volume units per world length (as in optical_depth_to_light).
    vec3 w = P.light_dir.xyz / P.vol_size.xyz;
    vec3 aw = abs(w);
    int a = aw.x >= aw.y && aw.x >= aw.z ? 0 : (aw.y >= aw.z ? 1 : 2);
    int b = (a + 1) % 3;
    int c = (a + 2) % 3;
    uint slice = w[a] > 0.0 ? n - 1u - S.step : S.step;
    ivec3 voxel;
    voxel[a] = int(slice);
    voxel[b] = int(id.x);
    voxel[c] = int(id.y);
    vec3 p = (vec3(voxel) + 0.5) / float(n);
    uint cur = (S.step & 1u) * n * n;
    uint prev = n * n - cur;
    // World length from p back along the light to the previous slice's plane.
    float delta = 1.0 / (float(n) * aw[a]);
    vec3 q = p + w * delta;
    float tau;
    if (S.step == 0u || q[b] < 0.0 || q[b] > 1.0 || q[c] < 0.0 || q[c] > 1.0) {
        tau = optical_depth_to_light(p);
    } else {
        vec2 u = clamp(vec2(q[b], q[c]) * float(n) - 0.5, vec2(0.0), vec2(float(n - 1u)));
        uvec2 i0 = uvec2(floor(u));
        uvec2 i1 = min(i0 + 1u, uvec2(n - 1u));
        vec2 f = u - vec2(i0);
        float t00 = carry.tau[prev + i0.y * n + i0.x];
        float t10 = carry.tau[prev + i0.y * n + i1.x];
        float t01 = carry.tau[prev + i1.y * n + i0.x];
        float t11 = carry.tau[prev + i1.y * n + i1.x];
        tau = mix(mix(t00, t10, f.x), mix(t01, t11, f.x), f.y);
        // The segment p -> q, clipped to the material (cut faces, cylinder) like the march.
        vec2 span = material_interval(p, w);
        float s0 = max(span.x, 0.0);
        float s1 = min(span.y, delta);
        uint m = s1 > s0 ? max(1u, uint(ceil((s1 - s0) / P.shadow.x))) : 0u;
        float hs = (s1 - s0) / float(max(m, 1u));
        for (uint k = 0u; k < m; ++k) {
            tau += extinction_at(p + w * (s0 + (float(k) + 0.5) * hs)) * hs;
        }
        tau = min(tau, P.shadow.y);
    }
    carry.tau[cur + id.y * n + id.x] = tau;
    imageStore(light_img, voxel, vec4(tau));
}
