#version 460
// The local-occlusion volume: at every voxel centre of an occlusion_res³ grid, the mean
// transmittance to the outside of the material over the fixed Fibonacci set of directions,
// V(x) = (1/n) Σ_j exp(−τ(x, ω_j)): the fraction of a constant sky that reaches x. A cell's
// interior sees the sky only through the openings of its walls, so it comes out darker than
// an open face. The march multiplies the sky's radiance by it; the multiple-scattering pass
// uses it as the sky's single-scattered source.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "params.glsl"

layout(set = PASS_SET, binding = DENSITY_BINDING) uniform sampler3D density_tex;
layout(set = PASS_SET, binding = OCCLUSION_BINDING) uniform writeonly image3D occlusion_img;

#include "model.glsl"
#include "phase.glsl"

// Optical depth past which a direction's transmittance (< 1e-4) no longer matters.
const float TAU_OPAQUE = 9.2;

void main() {
    uvec3 id = gl_GlobalInvocationID;
    uint n = P.occlusion_res;
    if (any(greaterThanEqual(id, uvec3(n)))) {
        return;
    }
    vec3 p = (vec3(id) + 0.5) / float(n);
    uint dirs = P.scatter_dirs;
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
