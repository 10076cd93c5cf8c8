// The render model shared by the light pass and the march: density with crust and cuts,
// ray-box clipping, and the optical depth of a ray toward the light.
// Needs: params.glsl (whose pass has OCCUPANCY and COUNTERS slots) and
// `layout(set = PASS_SET, binding = DENSITY_BINDING) uniform sampler3D density_tex;`.

// One flag per brick of P.brick³ voxels: 0 where density is certainly 0 (src/gpu/occupancy.rs).
layout(std430, set = PASS_SET, binding = OCCUPANCY_BINDING) readonly buffer Occupancy {
    uint occupied[];
};

// Samples taken, for measuring work (only touched when COUNT_SAMPLES): per image row
// (march: primary then shadow samples) or per light-volume slice (light pass), so that no
// 32-bit counter can overflow at the sizes miga allows.
layout(std430, set = PASS_SET, binding = COUNTERS_BINDING) buffer Counters {
    uint rows[];
} counters;

uint g_shadow_samples = 0u;

// Offset-ellipse depth of q inside the ellipse of semi-axes `semi`: the d < min(a, b) with
// (q.x / (a - d))^2 + (q.y / (b - d))^2 = 1, from a guess exact on both axes and
// DOME_NEWTON_STEPS safeguarded Newton steps on 1 - 1/E(d); src/model/shape.rs `dome_depth_steps`
// mirrors it step for step (and bounds its error).
const uint DOME_NEWTON_STEPS = 3u;
float dome_depth(vec2 semi, vec2 q) {
    vec2 aq = abs(q);
    vec2 eq = aq / semi;
    float e2 = dot(eq, eq);
    float e = sqrt(e2);
    vec2 dab = semi * (1.0 - e);
    float hi = min(max(dab.x, dab.y), min(semi.x - aq.x, semi.y - aq.y));
    float lo = min(min(dab.x, dab.y), hi);
    float w = e2 > 0.0 ? eq.x * eq.x / e2 : 1.0;
    float d = clamp((1.0 - e) * (semi.y + w * (semi.x - semi.y)), lo, hi);
    for (uint i = 0u; i < DOME_NEWTON_STEPS; ++i) {
        vec2 uv = max(semi - d, vec2(1.0e-30));
        vec2 pr = aq / uv;
        float f2 = max(dot(pr, pr), 1.0e-20);
        float f = sqrt(f2);
        float slope = max(dot(pr * pr, 1.0 / uv) / (f2 * f), 1.0e-30);
        d = clamp(d - (1.0 - 1.0 / f) / slope, lo, hi);
    }
    return d;
}

// Depth of p inside the crust shape's outline (negative outside); src/model/shape.rs mirrors it.
float crust_depth(vec3 p) {
    if (CRUST_SHAPE == CRUST_CYLINDER) {
        return 0.5 - length(p.xy - vec2(0.5));
    } else if (CRUST_SHAPE == CRUST_BOX) {
        vec3 d = min(p, vec3(1.0) - p);
        return min(d.x, min(d.y, d.z));
    } else if (CRUST_SHAPE == CRUST_LOAF) {
        // Flat bottom, straight sides, a half-ellipse dome of height `dome`, crust on the ends.
        float dome = P.dome;
        // The box's six planes (y = 1 counts only in the core, below the dome's base), then
        // the dome's offset-ellipse depth above its base.
        vec3 box = min(p, vec3(1.0) - p);
        float base = min(box.x, min(box.y, box.z));
        float yc = 1.0 - dome;
        if (p.y > yc) {
            base = min(base, dome_depth(vec2(0.5, dome), vec2(p.x - 0.5, p.y - yc)));
        }
        return base;
    }
    return 3.0e38;
}

// Is p cut away by a bite or by the gap between two slices? (Cuts clip the ray instead.)
bool carved(vec3 p) {
    for (uint i = 0u; i < NUM_BITES; ++i) {
        vec3 q = (p - P.bites[2u * i].xyz) * P.bites[2u * i + 1u].xyz;
        if (dot(q, q) < 1.0) {
            return true;
        }
    }
    if (SLICES) {
        float count = P.slice_count;
        float len = P.slice_len;
        float u = (dot(P.slice_normal, p) - P.slice_lo) / len * count;
        float k = round(u);
        if (k >= 1.0 && k <= count - 1.0 && abs(u - k) * len / count < 0.5 * P.slice_gap) {
            return true;
        }
    }
    return false;
}

// Browning at `depth` inside the crust outline: 1 in the crust layer (depth < thickness),
// falling to 0 over the browning depth into the crumb.
float browning_at_depth(float depth) {
    float thickness = P.crust_thickness;
    if (depth < thickness) {
        return 1.0;
    }
    float browning = P.browning;
    return browning > 0.0 ? 1.0 - smoothstep(thickness, thickness + browning, depth) : 0.0;
}

// Is p (volume space) inside the material's outline, and how brown is it?
// Returns the density at p: 0 outside the outline or cut away, crust density in the crust;
// `crust` is 1 in the crust, falling to 0 over the browning depth into the crumb.
float material_density(vec3 p, out float crust) {
    crust = 0.0;
    for (uint i = 0u; i < NUM_CUTS; ++i) {
        if (dot(P.cuts[i].xyz, p) > P.cuts[i].w) {
            return 0.0;
        }
    }
    if (carved(p)) {
        return 0.0;
    }
    float rho = texture(density_tex, p).r;
    if (CRUST_SHAPE == CRUST_NONE) {
        return rho;
    }
    float depth = crust_depth(p);
    // A cylinder or loaf is air outside; the box's outline is the volume's own.
    if (depth < 0.0) {
        return 0.0;
    }
    crust = browning_at_depth(depth);
    return depth < P.crust_thickness ? max(rho, P.crust_density) : rho;
}

// Browning at p in [0, 1] as material_density reports it, without the density fetch (and
// 1 just outside the crust, where a crust segment's shading point may fall); 0 without a
// crust.
float browning_at(vec3 p) {
    return CRUST_SHAPE == CRUST_NONE ? 0.0 : browning_at_depth(crust_depth(p));
}

// Albedo for browning `crust` in [0, 1]: the crumb-to-crust gradient, tabulated on the CPU
// in a perceptual space, linearly interpolated between its entries.
vec3 albedo_at(float crust) {
    if (CRUST_SHAPE == CRUST_NONE) {
        return P.gradient[0].rgb;
    }
    float x = clamp(crust, 0.0, 1.0) * float(GRADIENT_LEN - 1u);
    uint i = min(uint(x), GRADIENT_LEN - 2u);
    return mix(P.gradient[i].rgb, P.gradient[i + 1u].rgb, x - float(i));
}

float extinction_at(vec3 p) {
    float crust;
    return P.extinction * material_density(p, crust);
}

// Parametric interval [t0, t1] where o + t d lies in the unit cube; t0 > t1 when it misses.
// Components of d that are exactly zero are handled without dividing by zero.
vec2 unit_box_interval(vec3 o, vec3 d) {
    float t0 = -3.0e38;
    float t1 = 3.0e38;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) {
            if (o[a] < 0.0 || o[a] > 1.0) {
                return vec2(1.0, 0.0);
            }
        } else {
            float inv = 1.0 / d[a];
            float ta = (0.0 - o[a]) * inv;
            float tb = (1.0 - o[a]) * inv;
            t0 = max(t0, min(ta, tb));
            t1 = min(t1, max(ta, tb));
        }
    }
    return vec2(t0, t1);
}

// Narrows [t0, t1] on o + t d to where the material can be non-zero: inside the unit cube,
// every cut's half-space and, with a cylinder or loaf crust, its outline. All are convex, so
// the result is one interval (empty when t0 > t1). Starting the march exactly on a cut face
// removes the banding a fixed step grid would leave there.
vec2 material_interval(vec3 o, vec3 d) {
    vec2 span = unit_box_interval(o, d);
    if (!CLIP_TO_MATERIAL) {
        return span;
    }
    for (uint i = 0u; i < NUM_CUTS; ++i) {
        vec3 n = P.cuts[i].xyz;
        float dn = dot(n, d);
        float s0 = P.cuts[i].w - dot(n, o);
        if (dn == 0.0) {
            if (s0 < 0.0) {
                return vec2(1.0, 0.0);
            }
        } else if (dn > 0.0) {
            span.y = min(span.y, s0 / dn);
        } else {
            span.x = max(span.x, s0 / dn);
        }
    }
    if (CRUST_SHAPE == CRUST_LOAF && P.dome > 0.0) {
        // Inside the box the loaf is the part below the dome's base (y <= yc) joined with the
        // dome's elliptic cylinder: a convex set, so the ray's interval in it is the hull of
        // its intervals in the two parts.
        float dome = P.dome;
        float yc = 1.0 - dome;
        vec2 below = vec2(-3.0e38, 3.0e38);
        if (d.y > 0.0) {
            below.y = (yc - o.y) / d.y;
        } else if (d.y < 0.0) {
            below.x = (yc - o.y) / d.y;
        } else if (o.y > yc) {
            below = vec2(1.0, 0.0);
        }
        vec2 q = vec2((o.x - 0.5) / 0.5, (o.y - yc) / dome);
        vec2 dq = vec2(d.x / 0.5, d.y / dome);
        float a = dot(dq, dq);
        float b = dot(q, dq);
        float c = dot(q, q) - 1.0;
        vec2 dome_span = vec2(1.0, 0.0);
        if (a == 0.0) {
            if (c <= 0.0) {
                dome_span = vec2(-3.0e38, 3.0e38);
            }
        } else if (b * b - a * c >= 0.0) {
            float root = sqrt(b * b - a * c);
            dome_span = vec2((-b - root) / a, (-b + root) / a);
        }
        vec2 lo = vec2(max(span.x, below.x), min(span.y, below.y));
        vec2 hi = vec2(max(span.x, dome_span.x), min(span.y, dome_span.y));
        bool has_lo = lo.x <= lo.y;
        bool has_hi = hi.x <= hi.y;
        if (!has_lo && !has_hi) {
            return vec2(1.0, 0.0);
        }
        span = has_lo && has_hi ? vec2(min(lo.x, hi.x), max(lo.y, hi.y)) : (has_lo ? lo : hi);
    }
    if (CRUST_SHAPE == CRUST_CYLINDER) {
        vec2 q = o.xy - vec2(0.5);
        float a = dot(d.xy, d.xy);
        float c = dot(q, q) - 0.25;
        if (a == 0.0) {
            if (c > 0.0) {
                return vec2(1.0, 0.0);
            }
        } else {
            float b = dot(q, d.xy);
            float disc = b * b - a * c;
            if (disc < 0.0) {
                return vec2(1.0, 0.0);
            }
            float root = sqrt(disc);
            span.x = max(span.x, (-b - root) / a);
            span.y = min(span.y, (-b + root) / a);
        }
    }
    return span;
}

// If p lies in a brick marked empty, returns true and the ray parameter where o + t d leaves
// that brick.
bool in_empty_brick(vec3 p, vec3 o, vec3 d, out float t_exit) {
    t_exit = 0.0;
    if (!SKIP_EMPTY) {
        return false;
    }
    ivec3 n = textureSize(density_tex, 0);
    int edge = int(P.brick);
    ivec3 grid = (n + edge - 1) / edge;
    ivec3 b = clamp(ivec3(floor(p * vec3(n) / float(edge))), ivec3(0), grid - 1);
    if (occupied[b.x + grid.x * (b.y + grid.y * b.z)] != 0u) {
        return false;
    }
    vec3 lo = vec3(b * edge) / vec3(n);
    vec3 hi = min(vec3((b + 1) * edge) / vec3(n), vec3(1.0));
    t_exit = 3.0e38;
    for (int a = 0; a < 3; ++a) {
        if (d[a] > 0.0) {
            t_exit = min(t_exit, (hi[a] - o[a]) / d[a]);
        } else if (d[a] < 0.0) {
            t_exit = min(t_exit, (lo[a] - o[a]) / d[a]);
        }
    }
    return true;
}

// The index of the first step (of size h from t0) whose midpoint lies at or beyond t, and
// at least i + 1 so that a march always advances.
uint first_step_after(float t, float t0, float h, uint i) {
    float j = ceil((t - t0) / h - 0.5);
    return max(uint(max(j, 0.0)), i + 1u);
}

// Adds to `tau` the optical depth of o + w s over s in [s0, s1] (nothing when s1 <= s0), by
// the midpoint rule with substeps no longer than the shadow step; returns the substeps taken.
// The sweep and the shear integrate their texel-to-texel segments with it.
uint add_segment_depth(inout float tau, vec3 o, vec3 w, float s0, float s1) {
    // A segment shorter than 1e-4 of a shadow step is skipped: it adds at most that
    // fraction of one step's optical depth, and it is what is left where a cut face
    // coincides with a slice of the grid, where rounding alone would decide whether a whole
    // substep is taken.
    if (s1 - s0 <= 1e-4 * P.shadow_step) {
        return 0u;
    }
    uint m = max(1u, uint(ceil((s1 - s0) / P.shadow_step)));
    float hs = (s1 - s0) / float(m);
    for (uint k = 0u; k < m; ++k) {
        tau += extinction_at(o + w * (s0 + (float(k) + 0.5) * hs)) * hs;
    }
    return m;
}

vec3 to_world(vec3 p) {
    return P.vol_min + p * P.vol_size;
}

// Direction toward the light (world, unit) and the distance to it from volume point p.
vec3 toward_light(vec3 p, out float dist) {
    if (LIGHT_KIND == LIGHT_POINT) {
        vec3 d = P.light_pos - to_world(p);
        dist = length(d);
        return dist > 0.0 ? d / dist : vec3(0.0, 0.0, 1.0);
    }
    dist = 3.0e38;
    return P.light_dir;
}

// Optical depth from volume point p along the unit world direction w out to world distance
// `dist` (or the box exit), by the midpoint rule with step h, the last step clipped to the
// exit; stops at `cap`. Shared by the light pass and naive shadows (the shadow step) and the
// occlusion pass (its own step), so all march the same way.
float optical_depth_along(vec3 p, vec3 w, float dist, float cap, float h) {
    vec3 dv = w / P.vol_size;
    vec2 span = material_interval(p, dv);
    float t_start = max(span.x, 0.0);
    float t_end = min(span.y, dist);
    float tau = 0.0;
    uint n = t_end > t_start ? uint(ceil((t_end - t_start) / h)) : 0u;
    for (uint i = 0u; i < n; ++i) {
        float ta = t_start + float(i) * h;
        float seg = min(h, t_end - ta);
        vec3 q = p + dv * (ta + 0.5 * seg);
        float t_skip;
        if (in_empty_brick(q, p, dv, t_skip)) {
            i = first_step_after(t_skip, t_start, h, i) - 1u;
            continue;
        }
        g_shadow_samples += 1u;
        tau += extinction_at(q) * seg;
        if (tau > cap) {
            return cap;
        }
    }
    return tau;
}

// Optical depth from volume point p to the light (or to the box exit). Used by the light
// pass at every light voxel and by naive shadows at every primary sample.
float optical_depth_to_light(vec3 p) {
    float dist;
    vec3 w = toward_light(p, dist);
    return optical_depth_along(p, w, dist, P.tau_cap, P.shadow_step);
}
