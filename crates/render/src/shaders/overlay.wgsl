// Unlit overlays: screen-space wide lines, round point markers and coloured triangles.
// Appended to common.wgsl. Keep the layouts in sync with `gpu_data::LineInstance`,
// `gpu_data::PointInstance` and `gpu_data::OverlayVertex`.

@group(0) @binding(0) var<uniform> frame: Frame;

// Corner `i` (0..6) of a two-triangle quad as (along 0..1, side -1..1).
fn quad_corner(i: u32) -> vec2<f32> {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, -1.0),
        vec2<f32>(1.0, -1.0),
        vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, -1.0),
        vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 1.0),
    );
    return corners[i];
}

struct LineIn {
    @location(0) start: vec3<f32>,
    @location(1) width_px: f32,
    @location(2) end: vec3<f32>,
    @location(3) color: vec4<f32>,
};

struct ColorOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_line(@builtin(vertex_index) index: u32, line: LineIn) -> ColorOut {
    var a = frame.view_proj * vec4<f32>(towards_camera(line.start), 1.0);
    var b = frame.view_proj * vec4<f32>(towards_camera(line.end), 1.0);
    // Clip the segment against a plane just in front of the eye so both ends project.
    let min_w = 1e-3;
    if a.w < min_w && b.w >= min_w {
        a = mix(a, b, (min_w - a.w) / (b.w - a.w));
    } else if b.w < min_w && a.w >= min_w {
        b = mix(b, a, (min_w - b.w) / (a.w - b.w));
    }
    let half_px = frame.viewport.xy * 0.5;
    let a_px = a.xy / a.w * half_px;
    let b_px = b.xy / b.w * half_px;
    let delta = b_px - a_px;
    var dir = vec2<f32>(1.0, 0.0);
    if dot(delta, delta) > 1e-8 {
        dir = normalize(delta);
    }
    let corner = quad_corner(index);
    var p = select(a, b, corner.x > 0.5);
    let perp = vec2<f32>(-dir.y, dir.x);
    let offset_px = perp * corner.y * line.width_px * 0.5;
    p = vec4<f32>(p.xy + offset_px / half_px * p.w, p.z, p.w);
    var out: ColorOut;
    out.clip = p;
    // Lines entirely behind the eye collapse to nothing.
    if a.w < min_w && b.w < min_w {
        out.clip = vec4<f32>(0.0, 0.0, -1.0, 1.0);
    }
    out.color = line.color;
    return out;
}

struct PointIn {
    @location(0) center: vec3<f32>,
    @location(1) size_px: f32,
    @location(2) color: vec4<f32>,
};

struct PointOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) offset: vec2<f32>,
};

@vertex
fn vs_point(@builtin(vertex_index) index: u32, point: PointIn) -> PointOut {
    let c = quad_corner(index);
    let offset = vec2<f32>(c.x * 2.0 - 1.0, c.y);
    var clip = frame.view_proj * vec4<f32>(towards_camera(point.center), 1.0);
    let half_px = frame.viewport.xy * 0.5;
    clip = vec4<f32>(clip.xy + offset * point.size_px * 0.5 / half_px * clip.w, clip.z, clip.w);
    var out: PointOut;
    out.clip = clip;
    out.color = point.color;
    out.offset = offset;
    return out;
}

@fragment
fn fs_point(in: PointOut) -> @location(0) vec4<f32> {
    let r = length(in.offset);
    if r > 1.0 {
        discard;
    }
    // A dark rim keeps light markers readable on light backgrounds.
    let rim = select(1.0, 0.25, r > 0.7);
    return encode_output(vec4<f32>(in.color.rgb * rim, in.color.a));
}

struct TriangleIn {
    @location(0) position: vec3<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_triangle(v: TriangleIn) -> ColorOut {
    var out: ColorOut;
    out.clip = frame.view_proj * vec4<f32>(towards_camera(v.position), 1.0);
    out.color = v.color;
    return out;
}

@fragment
fn fs_color(in: ColorOut) -> @location(0) vec4<f32> {
    return encode_output(in.color);
}
