// Scene parameters shared by every pass (std140; mirrors `GpuParams` in src/gpu/passes/params.rs)
// and the feature switches compiled in as specialization constants.

layout(constant_id = 0) const uint SHADOW_MODE = 0u; // 0 none, 1 precomputed, 2 naive
layout(constant_id = 1) const uint LIGHT_KIND = 0u;  // 0 none, 1 directional, 2 point
layout(constant_id = 2) const uint CRUST_SHAPE = 0u; // 0 none, 1 cylinder, 2 box, 3 loaf
layout(constant_id = 3) const uint NUM_CUTS = 0u;
layout(constant_id = 4) const bool SPECULAR = false;
layout(constant_id = 5) const bool SKIP_EMPTY = false; // jump over bricks the occupancy marks empty
layout(constant_id = 6) const bool COUNT_SAMPLES = false;
layout(constant_id = 7) const bool BACKLIGHT = false;   // a non-black background to add
layout(constant_id = 8) const uint NUM_BITES = 0u;      // ellipsoids taken out
layout(constant_id = 9) const bool SLICES = false;      // gaps between slices
// Clip rays to where material can be (box, cuts, crust outline); false marches the whole box.
layout(constant_id = 10) const bool CLIP_TO_MATERIAL = true;
// The light volume of a point light on six projective grids around it (the shear's), read
// through P.light_faces instead of P.light_map.
layout(constant_id = 11) const bool CUBE_GRID = false;
// Henyey–Greenstein phase with g = P.scatter.x != 0 (false: isotropic, the paper's model).
layout(constant_id = 12) const bool PHASE_HG = false;
// Add the multiple-scattering volume's in-scattered radiance (shaders/scatter.comp).
layout(constant_id = 13) const bool MULTIPLE = false;
// A sky (constant environment radiance P.sky.rgb) seen through the occlusion volume.
layout(constant_id = 14) const bool SKY = false;
// The multiple-scattering pass uses Wrenninge's octaves instead of the transfer.
layout(constant_id = 15) const bool OCTAVES = false;

const uint SHADOWS_NONE = 0u;
const uint SHADOWS_PRECOMPUTED = 1u;
const uint SHADOWS_NAIVE = 2u;
const uint LIGHT_NONE = 0u;
const uint LIGHT_DIRECTIONAL = 1u;
const uint LIGHT_POINT = 2u;
const uint CRUST_NONE = 0u;
const uint CRUST_CYLINDER = 1u;
const uint CRUST_BOX = 2u;
const uint CRUST_LOAF = 3u;
const uint MAX_CUTS = 8u;
const uint MAX_BITES = 4u;
const uint GRADIENT_LEN = 16u;
const uint CUBE_FACES = 6u;
const uint FACE_VECS = 4u;
// Largest finite half float: optical depth saturates here (exp(-65504) is 0 in any format).
const float TAU_MAX_R16F = 65504.0;

layout(std140, set = 0, binding = 0) uniform Params {
    vec4 cam_pos;      // xyz world position, w = tan(fov_y / 2)
    vec4 cam_right;    // xyz unit right, w = aspect (width / height)
    vec4 cam_up;       // xyz unit up
    vec4 cam_fwd;      // xyz unit forward
    vec4 vol_min;      // xyz world min corner of the volume's box, w = extinction k
    vec4 vol_size;     // xyz world extent, w = primary step h (world units)
    vec4 background;   // rgb, w = min_transmittance
    vec4 crumb_color;  // rgb albedo, w = ambient
    vec4 crust_color;  // rgb albedo, w = diffuse
    vec4 light_dir;    // xyz unit vector toward a directional light, w = specular
    vec4 light_pos;    // xyz world position of a point light, w = crust thickness
    vec4 light_color;  // rgb colour * intensity, w = crust density
    vec4 shadow;       // x = shadow step (world units), y = tau cap of the light format
    uvec4 dims;        // x = width, y = height, z = light-volume resolution, w = brick edge
    vec4 cuts[MAX_CUTS]; // xyz normal (volume space), w = offset: keep dot(n, p) <= w
    vec4 crust_extra;  // x = browning depth, y = loaf dome height
    vec4 slice_plane;  // xyz unit normal, w = slice count
    vec4 slice_range;  // x = lowest dot(n, p) over the cube, y = its range, z = gap width
    vec4 bites[2u * MAX_BITES]; // [2i] xyz centre, [2i + 1] xyz reciprocal radii
    vec4 gradient[GRADIENT_LEN]; // rgb crumb (0) to crust (last), linear, perceptual spacing
    // The light volume's grid: texture coordinate = (dot(light_map[i], vec4(p, 1)))_i for
    // volume point p, and its inverse. The identity, but for the shear's sheared grid.
    vec4 light_map[3];
    vec4 light_unmap[3];
    // Face f of the cube grid (+x, -x, +y, -y, +z, -z), measured from a reference point r
    // on its far side so that a light far away keeps its precision: [4f] (u0 - u_r,
    // v0 - v_r, 1/du, 1/dv), [4f + 1] (width, height, slices, 1/delta), [4f + 2] (image
    // origin xyz, slice 0's p_a), [4f + 3] (u_r, v_r, D_r, r_a); zero slices for a face left
    // out. See CubeFace in src/gpu/light_grid.rs.
    vec4 light_faces[FACE_VECS * CUBE_FACES];
    // The cube grid's tiles of 8×8 columns, numbered face after face, one workgroup each in
    // the light pass: (face, first tile) of the faces kept, two pairs per vector, and
    // (faces kept, tiles) in [3].
    uvec4 light_columns[4];
    vec4 scatter;      // x = phase g (Henyey–Greenstein), y = step of the occlusion and scatter passes
    vec4 sky;          // rgb = sky radiance
    uvec4 scatter_dims; // x = scattering volume's resolution, y = directions, z = occlusion's
} P;
