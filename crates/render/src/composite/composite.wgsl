// Pass 8, composite: the chosen view as linear HDR, and exposed, filmic
// tonemapped and sRGB-encoded for display and PNG.

@group(1) @binding(0) var depth_tex: texture_depth_2d;
@group(1) @binding(1) var normal_tex: texture_2d<f32>;
@group(1) @binding(2) var albedo_tex: texture_2d<f32>;
// The lights' diffuse and specular light (lighting.wgsl).
@group(1) @binding(3) var light_tex: texture_2d<f32>;
@group(1) @binding(4) var direct_raw_tex: texture_2d<f32>;
@group(1) @binding(5) var direct_tex: texture_2d<f32>;
@group(1) @binding(6) var indirect_raw_tex: texture_2d<f32>;
@group(1) @binding(7) var indirect_tex: texture_2d<f32>;
@group(1) @binding(8) var sky_tex: texture_2d<f32>;
// The layers (layers/): layer-1, back-face and layer-2 depth values in
// rgb; layer 2's surface as the layer-2 pass wrote it, x its normal's code
// (at full resolution, unlike its sender; valid where layer 2 is).
@group(1) @binding(9) var layer_depths_tex: texture_2d<f32>;
@group(1) @binding(10) var layer2_surface_tex: texture_2d<f32>;
// The environment's sun's diffuse light (env/sun.rs): part of `direct`.
@group(1) @binding(11) var env_sun_tex: texture_2d<f32>;

// VIEW_* (the view indices) are generated from View::ALL (util.rs).

fn indirect_enabled() -> bool {
    return frame.indirect != 0u;
}

// The linear value of the chosen view at pixel p, for every view but the
// layer views (fs_layer_* below show those). Kept free of the layer
// textures: lavapipe pays for the loads of untaken branches.
fn view_value(p: vec2<i32>) -> vec3<f32> {
    let sc = load_screen();
    let depth = textureLoad(depth_tex, p, 0);
    let geometry = has_geometry(sc, depth);
    let view = frame.shown_view;
    if view == VIEW_SKY {
        return textureLoad(sky_tex, p, 0).rgb;
    }
    if !geometry {
        if view == VIEW_FINAL {
            return textureLoad(sky_tex, p, 0).rgb;
        }
        return vec3<f32>(0.0);
    }
    let albedo = textureLoad(albedo_tex, p, 0).rgb;
    let light = textureLoad(light_tex, p, 0).rgb;
    // Already × the far-field factor with `env_shadows` (frame.rs, after
    // `direct`'s blur); the sun has its own shadow map.
    var direct = textureLoad(direct_tex, p, 0).rgb;
    if env_sun_mapped() {
        // Added after the blur, so its shadow edges stay sharp.
        direct += textureLoad(env_sun_tex, p, 0).rgb;
    }
    var indirect = vec3<f32>(0.0);
    if indirect_enabled() {
        indirect = textureLoad(indirect_tex, p, 0).rgb;
    }
    switch view {
        case VIEW_ALBEDO: { return albedo; }
        case VIEW_NORMAL: { return textureLoad(normal_tex, p, 0).xyz; }
        case VIEW_DEPTH: { return vec3<f32>(-view_z_from_depth(sc, depth)); }
        case VIEW_LIGHT: { return light; }
        case VIEW_DIRECT: { return direct; }
        case VIEW_DIRECT_RAW: {
            // Before the blur: the unoccluded light less what this pixel's
            // own set found occluded (blur.wgsl), unclamped.
            let occluded = textureLoad(direct_raw_tex, p, 0).rgb;
            return (unoccluded_light(textureLoad(normal_tex, p, 0).xyz) - occluded) * albedo;
        }
        case VIEW_INDIRECT: { return indirect; }
        case VIEW_INDIRECT_RAW: {
            if indirect_enabled() {
                // At half resolution, the texel standing for p's 2 x 2 block.
                return textureLoad(indirect_raw_tex, p / i32(frame.bounce_stride), 0).rgb * albedo;
            }
            return vec3<f32>(0.0);
        }
        case VIEW_AMBIENT: { return direct + indirect; }
        default: { return light + direct + indirect; }
    }
}

// The linear value of a layer view (depth2, depth-back, normal2) at pixel
// p: 0 where layer 1 is empty, as for the other data views.
fn layer_view_value(p: vec2<i32>) -> vec3<f32> {
    let sc = load_screen();
    if !has_geometry(sc, textureLoad(depth_tex, p, 0)) {
        return vec3<f32>(0.0);
    }
    switch frame.shown_view {
        case VIEW_DEPTH2: { return vec3<f32>(layer_distance(sc, textureLoad(layer_depths_tex, p, 0).b)); }
        case VIEW_DEPTH_BACK: { return vec3<f32>(layer_distance(sc, textureLoad(layer_depths_tex, p, 0).g)); }
        default: {
            // VIEW_NORMAL2: the normal's code in x, where layer 2 is
            let n = decode_normal(textureLoad(layer2_surface_tex, p, 0).x);
            return select(vec3<f32>(0.0), n, has_geometry(sc, textureLoad(layer_depths_tex, p, 0).b));
        }
    }
}

// The view distance of a layer's depth value, 0 where the layer is empty.
fn layer_distance(sc: Screen, depth: f32) -> f32 {
    return select(0.0, -view_z_from_depth(sc, depth), has_geometry(sc, depth));
}

// ACES filmic curve, Narkowicz's fit.
fn tonemap(x: vec3<f32>) -> vec3<f32> {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3<f32>(0.0), vec3<f32>(1.0));
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    return select(pow((c + 0.055) / 1.055, vec3<f32>(2.4)), c / 12.92, c <= vec3<f32>(0.04045));
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    return select(1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055, c * 12.92, c <= vec3<f32>(0.0031308));
}

// Display colour in linear terms: the sRGB target (or the manual encode
// below) turns it into sRGB bytes.
fn display_value(p: vec2<i32>, v: vec3<f32>) -> vec3<f32> {
    let view = frame.shown_view;
    var shown: vec3<f32>;
    if view == VIEW_ALBEDO {
        shown = clamp(v, vec3<f32>(0.0), vec3<f32>(1.0));
    } else if view == VIEW_NORMAL || view == VIEW_NORMAL2 {
        // Stored bytes are n · ½ + ½, so undo the sRGB encode to come.
        shown = srgb_to_linear(clamp(v * 0.5 + 0.5, vec3<f32>(0.0), vec3<f32>(1.0)));
        if !has_geometry(load_screen(), textureLoad(depth_tex, p, 0)) || all(v == vec3<f32>(0.0)) {
            shown = vec3<f32>(0.0);
        }
    } else if view == VIEW_DEPTH || view == VIEW_DEPTH2 || view == VIEW_DEPTH_BACK {
        // Near is white, the far end of the scene black.
        let g = select(0.0, clamp(1.0 - v.x / frame.max_depth, 0.0, 1.0), v.x > 0.0);
        shown = srgb_to_linear(vec3<f32>(g));
    } else {
        shown = tonemap(max(v, vec3<f32>(0.0)) * frame.exposure_scale);
    }
    if frame.encode_srgb != 0u {
        return linear_to_srgb(shown);
    }
    return shown;
}

// The rendered pixel behind display pixel `frag`: the display is the
// displayed part of the rendered frame, inside its guard band.
fn rendered_pixel(frag: vec4<f32>) -> vec2<i32> {
    return vec2<i32>(frag.xy) + frame.display_min;
}

@fragment
fn fs_display(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = rendered_pixel(frag);
    return vec4<f32>(display_value(p, view_value(p)), 1.0);
}

struct HdrOut {
    @location(0) display: vec4<f32>,
    @location(1) hdr: vec4<f32>,
};

@fragment
fn fs_display_hdr(@builtin(position) frag: vec4<f32>) -> HdrOut {
    let p = rendered_pixel(frag);
    let v = view_value(p);
    var out: HdrOut;
    out.display = vec4<f32>(display_value(p, v), 1.0);
    out.hdr = vec4<f32>(v, 1.0);
    return out;
}

// The layer views, a pipeline of their own (mod.rs).
@fragment
fn fs_layer_display(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let p = rendered_pixel(frag);
    return vec4<f32>(display_value(p, layer_view_value(p)), 1.0);
}

@fragment
fn fs_layer_display_hdr(@builtin(position) frag: vec4<f32>) -> HdrOut {
    let p = rendered_pixel(frag);
    let v = layer_view_value(p);
    var out: HdrOut;
    out.display = vec4<f32>(display_value(p, v), 1.0);
    out.hdr = vec4<f32>(v, 1.0);
    return out;
}
