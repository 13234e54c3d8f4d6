//! Copying textures back to the CPU (for files and tests).

use crate::device::Gpu;
use crate::views::DisplayRect;

/// Reads a whole single-layer texture's bytes, rows unpadded.
pub fn read_texture_bytes(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    aspect: wgpu::TextureAspect,
) -> Vec<u8> {
    read_layer_bytes(gpu, texture, aspect, 0, 0, None)
}

/// The bytes of the pixels of `rect` of a single-layer colour texture
/// (such as the displayed part of a frame target,
/// [`crate::FrameTargets::display`]), rows unpadded.
pub fn read_region_bytes(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    aspect: wgpu::TextureAspect,
    rect: DisplayRect,
) -> Vec<u8> {
    read_layer_bytes(gpu, texture, aspect, 0, 0, Some(rect))
}

/// The pixels of `rect` of any float colour texture of the frame (RGBA32F
/// or RGBA16F) as f32 texels.
pub fn read_float_region(gpu: &Gpu, texture: &wgpu::Texture, rect: DisplayRect) -> Vec<[f32; 4]> {
    let bytes = read_region_bytes(gpu, texture, wgpu::TextureAspect::All, rect);
    match texture.format() {
        wgpu::TextureFormat::Rgba16Float => half_texels(&bytes),
        wgpu::TextureFormat::Rgba32Float => bytemuck::cast_slice(&bytes).to_vec(),
        f => panic!("read_float_region: {f:?} is not a float colour format"),
    }
}

/// The depth values of the pixels of `rect` of a Depth32Float texture
/// (read whole: wgpu copies depth textures whole).
pub fn read_depth_region(gpu: &Gpu, texture: &wgpu::Texture, rect: DisplayRect) -> Vec<f32> {
    rect.crop(&read_depth(gpu, texture), texture.width())
}

/// One layer of one mip level of an RGBA16F array or cube texture, as f32.
pub fn read_rgba16f_layer(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    level: u32,
    layer: u32,
) -> Vec<[f32; 4]> {
    assert_eq!(texture.format(), wgpu::TextureFormat::Rgba16Float);
    half_texels(&read_layer_bytes(
        gpu,
        texture,
        wgpu::TextureAspect::All,
        level,
        layer,
        None,
    ))
}

fn read_layer_bytes(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    aspect: wgpu::TextureAspect,
    level: u32,
    layer: u32,
    rect: Option<DisplayRect>,
) -> Vec<u8> {
    let rect = rect.unwrap_or(DisplayRect::whole(
        (texture.width() >> level).max(1),
        (texture.height() >> level).max(1),
    ));
    let (w, h) = (rect.width, rect.height);
    let bpp = texture
        .format()
        .block_copy_size(Some(aspect))
        .expect("copyable format");
    let unpadded = w * bpp;
    let padded =
        unpadded.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: padded as u64 * h as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: level,
            origin: wgpu::Origin3d {
                x: rect.x,
                y: rect.y,
                z: layer,
            },
            aspect,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(h),
            },
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    gpu.queue.submit([encoder.finish()]);
    let slice = buffer.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    gpu.wait();
    let data = slice.get_mapped_range().expect("mapped readback buffer");
    let mut out = Vec::with_capacity((unpadded * h) as usize);
    for row in data.chunks_exact(padded as usize) {
        out.extend_from_slice(&row[..unpadded as usize]);
    }
    out
}

/// An RGBA32F texture as texels.
pub fn read_rgba32f(gpu: &Gpu, texture: &wgpu::Texture) -> Vec<[f32; 4]> {
    assert_eq!(texture.format(), wgpu::TextureFormat::Rgba32Float);
    bytemuck::cast_slice(&read_texture_bytes(gpu, texture, wgpu::TextureAspect::All)).to_vec()
}

/// An RGBA16F texture as f32 texels.
pub fn read_rgba16f(gpu: &Gpu, texture: &wgpu::Texture) -> Vec<[f32; 4]> {
    assert_eq!(texture.format(), wgpu::TextureFormat::Rgba16Float);
    half_texels(&read_texture_bytes(gpu, texture, wgpu::TextureAspect::All))
}

fn half_texels(bytes: &[u8]) -> Vec<[f32; 4]> {
    bytes
        .chunks_exact(8)
        .map(|t| std::array::from_fn(|c| f16_to_f32(u16::from_le_bytes([t[2 * c], t[2 * c + 1]]))))
        .collect()
}

/// Any float colour texture of the frame (RGBA32F or RGBA16F) as f32 texels.
pub fn read_float_texture(gpu: &Gpu, texture: &wgpu::Texture) -> Vec<[f32; 4]> {
    match texture.format() {
        wgpu::TextureFormat::Rgba16Float => read_rgba16f(gpu, texture),
        _ => read_rgba32f(gpu, texture),
    }
}

/// A Depth32Float texture as depth values.
pub fn read_depth(gpu: &Gpu, texture: &wgpu::Texture) -> Vec<f32> {
    bytemuck::cast_slice(&read_texture_bytes(
        gpu,
        texture,
        wgpu::TextureAspect::DepthOnly,
    ))
    .to_vec()
}

/// One layer of a Depth32Float array texture as depth values.
pub fn read_depth_layer(gpu: &Gpu, texture: &wgpu::Texture, layer: u32) -> Vec<f32> {
    bytemuck::cast_slice(&read_layer_bytes(
        gpu,
        texture,
        wgpu::TextureAspect::DepthOnly,
        0,
        layer,
        None,
    ))
    .to_vec()
}

/// IEEE half to single precision.
pub fn f16_to_f32(h: u16) -> f32 {
    let sign = ((h >> 15) as u32) << 31;
    let exp = ((h >> 10) & 0x1f) as u32;
    let mant = (h & 0x3ff) as u32;
    let bits = match (exp, mant) {
        (0, 0) => sign,
        (0, m) => {
            // Subnormal: renormalise.
            let shift = m.leading_zeros() - 21;
            let m = (m << shift) & 0x3ff;
            sign | ((113 - shift) << 23) | (m << 13)
        }
        (0x1f, 0) => sign | 0x7f80_0000,
        (0x1f, m) => sign | 0x7f80_0000 | (m << 13),
        (e, m) => sign | ((e + 112) << 23) | (m << 13),
    };
    f32::from_bits(bits)
}

#[cfg(test)]
mod tests {
    use super::f16_to_f32;

    #[test]
    fn half_floats_convert_exactly() {
        assert_eq!(f16_to_f32(0x3c00), 1.0);
        assert_eq!(f16_to_f32(0xc000), -2.0);
        assert_eq!(f16_to_f32(0x3555), 0.333_251_95);
        assert_eq!(f16_to_f32(0x0001), 5.960_464_5e-8);
        assert_eq!(f16_to_f32(0x7bff), 65504.0);
        assert!(f16_to_f32(0x7c00).is_infinite());
    }
}
