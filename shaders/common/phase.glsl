// The Henyey–Greenstein phase function and the fixed direction set of the occlusion and
// multiple-scattering passes. src/verify/reference/scatter.rs writes both again in f64.

const float PI = 3.14159265358979;

// 4π · p_HG(μ) for μ = cos θ between the direction light travels before and after
// scattering (Mitsuba's `hg` convention: g > 0 scatters forward). Exactly 1 for g = 0, so
// that 4π·p_HG times the paper's diffuse term is the paper's shading.
float phase_hg_4pi(float mu, float g) {
    if (!PHASE_HG) {
        return 1.0;
    }
    float d = 1.0 + g * g - 2.0 * g * mu;
    return (1.0 - g * g) / (d * sqrt(d));
}

// Direction j of n on the spherical Fibonacci lattice: equal solid angle each, z from
// 1 − 1/n down to −1 + 1/n, the azimuth turning by the golden angle π (3 − √5).
vec3 fibonacci_dir(uint j, uint n) {
    float z = 1.0 - (2.0 * float(j) + 1.0) / float(n);
    float r = sqrt(max(0.0, 1.0 - z * z));
    float phi = float(j) * (PI * (3.0 - sqrt(5.0)));
    return vec3(r * cos(phi), r * sin(phi), z);
}

// The P1 phase weight of radiance psi (RGB) with first moment m (the channels' mean, see
// shaders/scatter.comp) scattered on in travel direction −w: 1 + 3g m·w / ψ̄, the first
// two terms of 4π p_HG's Legendre series, never below 0.
float p1_gain(vec3 psi, vec3 m, vec3 w) {
    float mean = (psi.r + psi.g + psi.b) / 3.0;
    return mean > 1e-20 ? max(1.0 + 3.0 * P.phase_g * dot(m, w) / mean, 0.0) : 1.0;
}
