#version 460
// Pass 1: fills the light volume with the optical depth toward the light at every voxel
// centre, by a march toward the light with the shadow step.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "params.glsl"

layout(set = 0, binding = 1) uniform sampler3D density_tex;
layout(set = 0, binding = 2) uniform writeonly image3D light_img;

#define OCCUPANCY_BINDING 3
#define COUNTERS_BINDING 4
#include "model.glsl"

void main() {
    uvec3 id = gl_GlobalInvocationID;
    uint n = P.dims.z;
    if (any(greaterThanEqual(id, uvec3(n)))) {
        return;
    }
    vec3 p = (vec3(id) + 0.5) / float(n);
    imageStore(light_img, ivec3(id), vec4(optical_depth_to_light(p)));
    if (COUNT_SAMPLES) {
        atomicAdd(counters.rows[id.z], g_shadow_samples);
    }
}
