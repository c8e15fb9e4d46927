//! Readers and writers of the project's own formats (model and pose JSON). Every error
//! names the file and the JSON path or line:column; writes go to a temporary file that is
//! renamed into place, so a failed write never leaves a half file.

pub mod environment;
pub mod export;
pub mod files;
pub mod model_json;
pub mod mesh_files;
pub mod motion_json;
pub mod obj;
pub mod png_out;
pub mod sections_json;
pub mod pose_json;

pub use files::{read_text, write_atomic};
