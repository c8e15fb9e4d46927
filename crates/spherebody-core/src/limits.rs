//! The largest inputs spherebody accepts, in one place. Each is far beyond any real take or
//! model (a CMU take is about 30 joints and 10,000 frames; a detailed hand-and-face rig under
//! 300 joints) and keeps memory proportional to the input; passing one is an error naming
//! the limit, never an allocation the machine cannot make. ARCHITECTURE.md lists them.

/// Joints of a capture skeleton (BVH, ASF) or a model.
pub const MAX_JOINTS: usize = 1_000;
/// Frames of a take (BVH, AMC, motion JSON): 4.6 hours at 120 Hz.
pub const MAX_FRAMES: usize = 2_000_000;
/// Nesting of a JSON document the core reads: serde_json's own recursion limit, stated here
/// (the Python-side readers, camera JSON and format sniffing, stop near Python's recursion limit).
pub const MAX_JSON_DEPTH: usize = 128;
/// Vertices, or triangles, of a mesh (OBJ, STL, PLY).
pub const MAX_MESH_ELEMENTS: usize = 20_000_000;
/// Pixels on a side of a picture, and pixels in all (8192 x 8192).
pub const MAX_IMAGE_SIDE: usize = 16_384;
pub const MAX_IMAGE_PIXELS: usize = 1 << 26;
/// Bytes of pictures one call may return at once (`render_frames`; videos are streamed).
pub const MAX_FRAMES_BYTES: usize = 4 << 30;
/// The longest bone of a capture skeleton drawn as spheres (about 560 spheres of the largest
/// radius): a longer one is a file in other units than assumed, or not a body.
pub const MAX_BONE_M: f64 = 50.0;
/// A Labanotation performance's length.
pub const MAX_SCORE_S: f64 = 3600.0;

/// Threads one call may start: the cores, or 64 where there are fewer (results never
/// depend on the count; more than the cores only queue).
pub fn capped_threads(asked: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    asked.clamp(1, cores.max(64))
}
