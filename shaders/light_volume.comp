#version 460
// Pass 1: fills the light volume with the optical depth toward the light at every voxel
// centre, by a march toward the light with the shadow step. Voxels that no march can read
// (farther than one voxel diagonal outside a cut or the crust's cylinder or loaf) are not
// marched.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "params.glsl"

layout(set = PASS_SET, binding = DENSITY_BINDING) uniform sampler3D density_tex;
layout(set = PASS_SET, binding = LIGHT_BINDING) uniform writeonly image3D light_img;

#include "model.glsl"

// The march samples the light volume only where material can be, and a trilinear sample
// reads voxels less than one voxel away along each axis: a voxel farther than `margin` (one
// voxel diagonal) outside a cut's half-space or the crust's cylinder or loaf is never read.
bool never_read(vec3 p, float margin) {
    for (uint i = 0u; i < NUM_CUTS; ++i) {
        vec3 n = P.cuts[i].xyz;
        if (dot(n, p) - P.cuts[i].w > margin * length(n)) {
            return true;
        }
    }
    if (CRUST_SHAPE == CRUST_LOAF) {
        // Outside the dome crust_depth is (1 − e)·min(dome, ½) for the scaled radius e of
        // the dome's ellipse, and the distance to the ellipse is at least (e − 1)·min(½, dome).
        return crust_depth(p) < -margin;
    }
    return CRUST_SHAPE == CRUST_CYLINDER && length(p.xy - vec2(0.5)) > 0.5 + margin;
}

void main() {
    uvec3 id = gl_GlobalInvocationID;
    uint n = P.light_res;
    if (any(greaterThanEqual(id, uvec3(n)))) {
        return;
    }
    vec3 p = (vec3(id) + 0.5) / float(n);
    if (CLIP_TO_MATERIAL && never_read(p, sqrt(3.0) / float(n))) {
        imageStore(light_img, ivec3(id), vec4(0.0));
        return;
    }
    imageStore(light_img, ivec3(id), vec4(optical_depth_to_light(p)));
    if (COUNT_SAMPLES) {
        atomicAdd(counters.rows[id.z], g_shadow_samples);
    }
}
