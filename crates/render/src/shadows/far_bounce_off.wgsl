// The far-field bounce turned off (`far_bounce = 0`, shadows/far_bounce.rs):
// SSDO's bounce without the maps' bindings; nothing beyond its search sends.
const FAR_BOUNCE: bool = false;

fn far_bounce_light(p: vec3<f32>, n: vec3<f32>, w: vec3<f32>, start: f32) -> vec3<f32> {
    return vec3<f32>(0.0);
}
