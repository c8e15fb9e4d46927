//! RGBA pictures to planar YUV 4:2:0 (BT.601, limited range: what H.264 players assume when a
//! stream says nothing else, and what ffmpeg's swscale makes from rgb24 by default), so that
//! video frames leave the renderer ready for the encoder, converted in the parallel drawing
//! instead of one frame at a time after it.

use crate::error::{Error, Result};

// Coefficients × 2^16 (ITU-R BT.601, Y in 16..235, Cb/Cr in 16..240).
const YR: i32 = 16829; // 0.256788
const YG: i32 = 33039; // 0.504129
const YB: i32 = 6416; // 0.097906
const UR: i32 = -9714; // -0.148223
const UG: i32 = -19071; // -0.290993
const UB: i32 = 28784; // 0.439216
const VR: i32 = 28784; // 0.439216
const VG: i32 = -24103; // -0.367788
const VB: i32 = -4681; // -0.071427
const HALF: i32 = 1 << 15;

/// Bytes of a `width` × `height` YUV 4:2:0 picture (both even).
pub fn yuv420_len(width: usize, height: usize) -> usize {
    width * height * 3 / 2
}

/// Converts `rgba` (height × width × 4) into `out` (Y plane, then U, then V; chroma from the
/// mean of each 2 × 2 block).
pub fn rgba_to_yuv420p(rgba: &[u8], width: usize, height: usize, out: &mut [u8]) -> Result<()> {
    if width % 2 != 0 || height % 2 != 0 {
        return Err(Error::value(format!("YUV 4:2:0 needs even width and height, got {width}×{height}")));
    }
    if rgba.len() != width * height * 4 || out.len() != yuv420_len(width, height) {
        return Err(Error::value("YUV conversion: buffer sizes do not match the picture"));
    }
    let (y_plane, chroma) = out.split_at_mut(width * height);
    let (u_plane, v_plane) = chroma.split_at_mut(width * height / 4);
    for (p, y) in rgba.chunks_exact(4).zip(y_plane.iter_mut()) {
        let (r, g, b) = (p[0] as i32, p[1] as i32, p[2] as i32);
        *y = (((YR * r + YG * g + YB * b + HALF) >> 16) + 16) as u8;
    }
    let cw = width / 2;
    for cy in 0..height / 2 {
        let row0 = &rgba[(2 * cy) * width * 4..(2 * cy + 1) * width * 4];
        let row1 = &rgba[(2 * cy + 1) * width * 4..(2 * cy + 2) * width * 4];
        for cx in 0..cw {
            let (a, b) = (&row0[8 * cx..8 * cx + 8], &row1[8 * cx..8 * cx + 8]);
            // Sums of four pixels: coefficients / 4 by a shift of 2 more.
            let r = a[0] as i32 + a[4] as i32 + b[0] as i32 + b[4] as i32;
            let g = a[1] as i32 + a[5] as i32 + b[1] as i32 + b[5] as i32;
            let bl = a[2] as i32 + a[6] as i32 + b[2] as i32 + b[6] as i32;
            let k = cy * cw + cx;
            u_plane[k] = (((UR * r + UG * g + UB * bl + (HALF << 2)) >> 18) + 128) as u8;
            v_plane[k] = (((VR * r + VG * g + VB * bl + (HALF << 2)) >> 18) + 128) as u8;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn convert(rgb: [u8; 3]) -> (u8, u8, u8) {
        let rgba: Vec<u8> = (0..4).flat_map(|_| [rgb[0], rgb[1], rgb[2], 255]).collect();
        let mut out = vec![0u8; 6];
        rgba_to_yuv420p(&rgba, 2, 2, &mut out).unwrap();
        (out[0], out[4], out[5])
    }

    #[test]
    fn black_white_and_primaries_have_their_bt601_values() {
        assert_eq!(convert([0, 0, 0]), (16, 128, 128));
        assert_eq!(convert([255, 255, 255]), (235, 128, 128));
        assert_eq!(convert([255, 0, 0]), (81, 90, 240));
        assert_eq!(convert([0, 255, 0]), (145, 54, 34));
        assert_eq!(convert([0, 0, 255]), (41, 240, 110));
    }

    #[test]
    fn odd_sizes_and_wrong_buffers_are_refused() {
        assert!(rgba_to_yuv420p(&[0; 12], 3, 1, &mut [0; 4]).is_err());
        assert!(rgba_to_yuv420p(&[0; 12], 2, 2, &mut [0; 6]).is_err());
    }
}
