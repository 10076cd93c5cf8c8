#version 460
// Pass 1, sweep variant: fills the light volume slice by slice along the light's dominant
// axis, O(N^3) work instead of the per-voxel march's O(N^3 * S). One dispatch per slice,
// starting at the slice nearest the light; every thread owns one column of the volume along
// that axis (its lateral coordinates) and, in each slice, takes the optical depth of the
// previous slice where the light ray through its voxel centre crosses it (bicubic in that
// slice, limited: the resampling that diffuses shadows at oblique light angles), plus the
// optical depth of the short segment between the two slices (midpoint substeps no longer
// than the shadow step, clipped to the material like the march). The running optical depth
// is carried in f32 in a two-slice buffer, whatever the light volume's format. Voxels of the
// first slice, and voxels whose light ray leaves the box sideways before the previous slice,
// march to the light directly. Directional lights only.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "params.glsl"

layout(set = PASS_SET, binding = DENSITY_BINDING) uniform sampler3D density_tex;
layout(set = PASS_SET, binding = LIGHT_BINDING) uniform writeonly image3D light_img;
layout(std430, set = PASS_SET, binding = CARRY_BINDING) buffer Carry {
    float tau[]; // two slices of n * n, ping-pong by the step's parity
} carry;
layout(push_constant) uniform Sweep {
    uint step; // 0 = the slice nearest the light
} S;

#include "model.glsl"

// Catmull–Rom weights of the four taps around fraction f.
vec4 catmull_rom(float f) {
    float f2 = f * f;
    float f3 = f2 * f;
    return 0.5 * vec4(-f3 + 2.0 * f2 - f, 3.0 * f3 - 5.0 * f2 + 2.0, -3.0 * f3 + 4.0 * f2 + f, f3 - f2);
}

// The previous slice's optical depth at lateral position u (voxel units, centres at integers),
// bicubic (Catmull–Rom, clamped taps at the faces) and limited to the range of the 2×2
// voxels around u. Bilinear resampling would smear a shadow edge by about a voxel per few
// slices (its error is a diffusion, second order per slice); the cubic's is fourth order, and
// the limiter keeps τ monotone between voxels, never negative, never overshooting an edge.
float resample(uint prev, uint n, vec2 u) {
    ivec2 i = ivec2(floor(u));
    vec2 f = u - vec2(i);
    vec4 wx = catmull_rom(f.x);
    vec4 wy = catmull_rom(f.y);
    int last = int(n) - 1;
    float sum = 0.0;
    float lo = 3.0e38;
    float hi = 0.0;
    for (int y = 0; y < 4; ++y) {
        int yy = clamp(i.y - 1 + y, 0, last);
        float row = 0.0;
        for (int x = 0; x < 4; ++x) {
            int xx = clamp(i.x - 1 + x, 0, last);
            float t = carry.tau[prev + uint(yy) * n + uint(xx)];
            row += wx[x] * t;
            if ((x == 1 || x == 2) && (y == 1 || y == 2)) {
                lo = min(lo, t);
                hi = max(hi, t);
            }
        }
        sum += wy[y] * row;
    }
    return clamp(sum, lo, hi);
}

void main() {
    uint n = P.light_res;
    uvec2 id = gl_GlobalInvocationID.xy;
    if (any(greaterThanEqual(id, uvec2(n)))) {
        return;
    }
    // Toward the light, volume units per world length (as in optical_depth_to_light).
    vec3 w = P.light_dir / P.vol_size;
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
        tau = resample(prev, n, u);
        // The segment p -> q, clipped to the material (cut faces, cylinder) like the march.
        vec2 span = material_interval(p, w);
        add_segment_depth(tau, p, w, max(span.x, 0.0), min(span.y, delta));
        tau = min(tau, P.tau_cap);
    }
    carry.tau[cur + id.y * n + id.x] = tau;
    imageStore(light_img, voxel, vec4(tau));
}
