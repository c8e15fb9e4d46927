//! Orthographic spheres, whose images are circles: the fast path of the solid modes.
//!
//! Pass 1, per sphere (nearest first): the tiles of its image's box, skipping those it misses
//! or is wholly behind (the tile's depth bound); each remaining tile is one eight-lane test
//! per row (`lanes::disk_tile`) that finds the covered and edge pixels from the circle itself
//! and the surface depth: covered pixels in front take the sphere, edge pixels in front
//! become candidates for pass 2 (`edges`).

use super::buffer::{coord, Fragments, TILE};
use super::edges::Candidates;
use super::ellipse::SphereImage;
use super::lanes::{disk_tile, tiles_reached, DiskDepth, DiskTile, RowDepth, Simd, TileRow};
use super::spheres::{depth_margin, Fill};

/// Tile row `ty` from column `tx0` against an orthographic sphere, for `lanes::tiles_reached`
/// (which tiles it can be in front somewhere over, `Fragments::each_reached_tile`): it
/// reaches the tile's pixel squares, and its nearest depth there, c_z − √h² · inv less a
/// margin for the rounding of the per-pixel f32 depths, is not beyond the tile's bound (its
/// largest opaque depth), compared without the square root and without branches.
#[inline(always)]
fn tile_row(img: &SphereImage, fill: Fill, tx0: usize, ty: usize) -> TileRow {
    let rp = 1.0 / img.l[0];
    let y0 = coord(ty * TILE);
    let qy = img.center.y.clamp(y0, y0 + TILE as f64) - img.center.y;
    let inv = img.r * img.l[0];
    let depth = match fill {
        Fill::Constant => RowDepth::Constant((img.c.z - img.r) as f32),
        _ => RowDepth::Surface {
            near: img.c.z - depth_margin(img),
            inv2: inv * inv,
        },
    };
    TileRow {
        cx: img.center.x,
        row: rp * rp - qy * qy,
        x0: coord(tx0 * TILE),
        depth,
    }
}

/// Pass 1 of an orthographic sphere; `slot` is its place in the drawing order.
#[inline(always)]
pub(crate) fn draw_covered(
    buf: &mut Fragments,
    img: &SphereImage,
    rank: u32,
    fill: Fill,
    simd: Simd,
    edges: &mut Candidates,
    slot: usize,
) {
    edges.begin(slot);
    let Some((x0, x1, y0, y1)) = buf.pixel_box(img) else {
        return;
    };
    let (cx, cy, rp) = (img.center.x, img.center.y, 1.0 / img.l[0]);
    let depth = match fill {
        Fill::Constant => DiskDepth::Constant(img.depth(0.0, 0.0, true) as f32),
        _ => DiskDepth::Surface {
            cz: img.c.z as f32,
            inv: (img.r * img.l[0]) as f32,
        },
    };
    let (aa, rp2) = (fill == Fill::Antialiased, (rp * rp) as f32);
    let columns = (x0 / TILE, (x1 - 1) / TILE + 1);
    for ty in y0 / TILE..=(y1 - 1) / TILE {
        let v0 = (coord(ty * TILE) + 0.5 - cy) as f32;
        buf.each_reached_tile(
            ty,
            columns,
            #[inline(always)]
            |from, bounds, n| tiles_reached(simd, &tile_row(img, fill, from, ty), bounds, n),
            #[inline(always)]
            |buf, tx| {
                let (t, t0) = (buf.tile(tx, ty), tx * TILE);
                buf.touch_tile(t);
                let tile = DiskTile {
                    u0: (coord(t0) + 0.5 - cx) as f32,
                    v0,
                    rp2,
                    depth,
                    aa,
                };
                let first = buf.at(t0, ty * TILE) / TILE;
                let chunks = (&mut buf.chunks[first..first + TILE])
                    .try_into()
                    .expect("a tile's rows");
                let (bound, front) = disk_tile(simd, chunks, &tile, rank, edges.block());
                edges.keep(t, t0, ty * TILE, front);
                buf.set_tile_max(t, bound);
            },
        );
    }
}
