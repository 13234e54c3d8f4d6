// The far-field factor applied (shadows/far_field.rs FarFieldPass): right
// after `direct`'s blur and before the bounce, `direct` is multiplied by F
// in place (the pipeline blends destination × source), so the bounce's
// senders and composite read the same far-field-shadowed `direct`.

@group(1) @binding(0) var far_field_tex: texture_2d<f32>;

@fragment
fn apply_far_field(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(textureLoad(far_field_tex, vec2<i32>(frag.xy), 0).rgb, 1.0);
}
