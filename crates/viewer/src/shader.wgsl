// Instanced, lit meshes and unlit lines of the 3D view. Colours are in
// display (sRGB) space and written as such to an Rgba8Unorm target.

struct Globals {
    view_proj: mat4x4<f32>,
    // Direction toward the light, world, w unused.
    light: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let m = mat4x4<f32>(v.m0, v.m1, v.m2, v.m3);
    var out: VertexOut;
    out.clip = g.view_proj * m * vec4<f32>(v.position, 1.0);
    // Inverse-transpose of the linear part for non-uniform scales.
    let l = mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
    let c = mat3x3<f32>(cross(l[1], l[2]), cross(l[2], l[0]), cross(l[0], l[1]));
    out.normal = c * v.normal;
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    // Alpha 0 marks unlit geometry (grid lines, markers drawn as lines).
    if (in.color.a < 0.5) {
        return vec4<f32>(in.color.rgb, 1.0);
    }
    let n = normalize(in.normal);
    let diffuse = max(dot(n, g.light.xyz), 0.0);
    let fill = max(dot(n, -g.light.xyz), 0.0) * 0.15;
    return vec4<f32>(in.color.rgb * (0.38 + 0.55 * diffuse + fill), 1.0);
}

struct LineIn {
    @location(0) position: vec3<f32>,
    @location(1) color: vec3<f32>,
};

// Lines: world positions with a per-vertex colour, unlit.
@vertex
fn vs_line(v: LineIn) -> VertexOut {
    var out: VertexOut;
    out.clip = g.view_proj * vec4<f32>(v.position, 1.0);
    out.normal = vec3<f32>(0.0, 1.0, 0.0);
    out.color = vec4<f32>(v.color, 0.0);
    return out;
}
