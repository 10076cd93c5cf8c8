#version 460
// The multiple-scattering volume: at every voxel centre x of a scatter_res³ grid, the
// radiance in-scattered at x by light that has scattered more than once, after Hillaire
// (2020)'s multiple-scattering LUT moved from an atmosphere into a voxel grid:
//   Ψ₂(x)   = (1/n) Σ_j ∫ T'(x, y) σ's(y) Ψ₁(y) ds,   y = x + s ω_j   (second order),
//   f(x)    = (1/n) Σ_j ∫ T'(x, y) σ's(y) ds                        (transfer of one order),
//   Ψms(x)  = Ψ₂(x) / (1 − f(x))                                    (all orders ≥ 2),
// over the fixed Fibonacci directions ω_j, with the isotropic single-scattered source
// Ψ₁(y) = light · T_L(y) + sky · V(y) (the sun's phase averaged out, the sky through the
// occlusion volume), and the similarity relation for anisotropy: σ's = a (1 − g) σ,
// σ't = σ − a g σ. The march adds albedo · Ψms(x). Orders ≥ 2 are thus assumed to repeat
// the second order's shape with the transfer f, which holds where the neighbourhood is
// uniformly lit (exactly in a white furnace) and fails at thin features and with a low sun.

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "params.glsl"

layout(set = 0, binding = 1) uniform sampler3D density_tex;
layout(set = 0, binding = 2) uniform sampler3D light_tex;
layout(set = 0, binding = 3) uniform sampler3D occlusion_tex;
layout(set = 0, binding = 4) uniform writeonly image3D scatter_img;

#define OCCUPANCY_BINDING 5
#define COUNTERS_BINDING 6
#include "model.glsl"
#include "light.glsl"
#include "phase.glsl"

// Past this reduced optical depth (in every channel) a direction adds nothing visible.
const float TAU_OPAQUE = 9.2;
// 1 − f never falls below this: at most 20× the second order (f → 1 only for albedo 1 in a
// closed cavity, where the series diverges).
const float MIN_ESCAPE = 0.05;

// Ψ₂ and f along one direction, accumulated into `psi` and `f`.
void march_direction(vec3 x, vec3 w, inout vec3 psi, inout vec3 f) {
    vec3 dv = w / P.vol_size.xyz;
    vec2 span = material_interval(x, dv);
    float t_start = max(span.x, 0.0);
    float t_end = span.y;
    float h = P.shadow.x;
    float g = P.scatter.x;
    float diffuse = P.crust_color.w;
    vec3 tau = vec3(0.0);
    uint n = t_end > t_start ? uint(ceil((t_end - t_start) / h)) : 0u;
    for (uint i = 0u; i < n; ++i) {
        float ta = t_start + float(i) * h;
        float seg = min(h, t_end - ta);
        vec3 q = x + dv * (ta + 0.5 * seg);
        float t_skip;
        if (in_empty_brick(q, x, dv, t_skip)) {
            i = first_step_after(t_skip, t_start, h, i) - 1u;
            continue;
        }
        g_shadow_samples += 1u;
        float crust;
        float sigma = P.vol_min.w * material_density(q, crust);
        if (sigma <= 0.0) {
            continue;
        }
        vec3 a = albedo_at(browning_at(q)) * diffuse;
        vec3 sigma_s = a * (1.0 - g) * sigma;
        vec3 sigma_t = sigma - a * g * sigma;
        vec3 x_seg = sigma_t * seg;
        // ∫ over the segment of T' σ's ds = T'(start) · (σ's / σ't) · (1 − e^(−σ't seg)).
        vec3 weight = exp(-tau) * (sigma_s / max(sigma_t, vec3(1e-30))) * (1.0 - exp(-x_seg));
        vec3 src = light_transmittance(q) * P.light_color.rgb;
        if (SKY) {
            src += texture(occlusion_tex, q).r * P.sky.rgb;
        }
        psi += weight * src;
        f += weight;
        tau += x_seg;
        if (min(tau.r, min(tau.g, tau.b)) > TAU_OPAQUE) {
            break;
        }
    }
}

void main() {
    uvec3 id = gl_GlobalInvocationID;
    uint n = P.scatter_dims.x;
    if (any(greaterThanEqual(id, uvec3(n)))) {
        return;
    }
    vec3 x = (vec3(id) + 0.5) / float(n);
    uint dirs = P.scatter_dims.y;
    vec3 psi = vec3(0.0);
    vec3 f = vec3(0.0);
    for (uint j = 0u; j < dirs; ++j) {
        march_direction(x, fibonacci_dir(j, dirs), psi, f);
    }
    psi /= float(dirs);
    f /= float(dirs);
    vec3 ms = psi / max(1.0 - f, vec3(MIN_ESCAPE));
    imageStore(scatter_img, ivec3(id), vec4(ms, 1.0));
    if (COUNT_SAMPLES) {
        atomicAdd(counters.rows[id.z], g_shadow_samples);
    }
}
