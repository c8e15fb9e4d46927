//! The seeds of each target: the shared corpus's files of its format (`../shared/corpus`, or
//! `$SPHEREBODY_CORPUS`), read in place, and files the core writes itself for the formats the
//! corpus lacks (the default body's model, its poses and a motion, environments, meshes,
//! sections). `make fuzz` writes them out as libFuzzer's seed folders (`seeds` binary mode).

use crate::targets::AMC_SEPARATOR;
use spherebody_core::anthro::{default_body, BodyOptions};
use spherebody_core::io::environment::environment_to_json;
use spherebody_core::io::model_json::model_to_json;
use spherebody_core::io::motion_json::{motion_to_json, Motion};
use spherebody_core::io::pose_json::pose_to_json;
use spherebody_core::pose::Pose;
use std::path::{Path, PathBuf};

/// The shared corpus folder.
pub fn corpus_dir() -> PathBuf {
    match std::env::var_os("SPHEREBODY_CORPUS") {
        Some(p) => PathBuf::from(p),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus"),
    }
}

fn files(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else { return out };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(files(&p, ext));
        } else if p.extension().is_some_and(|x| x.eq_ignore_ascii_case(ext)) {
            out.push(p);
        }
    }
    out.sort();
    out
}

fn read_all(paths: &[PathBuf]) -> Vec<Vec<u8>> {
    paths.iter().filter_map(|p| std::fs::read(p).ok()).collect()
}

const TETRA_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
const TETRA_PLY: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const SECTIONS: &str = r#"{"format": "spherebody.sections", "version": 1, "closed": true, "outlines": [[[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0], [0, 0.1, 0]], [[0, 0, 0.2], [0.12, 0, 0.2], [0.12, 0.1, 0.2], [0, 0.1, 0.2]], [[0.01, 0.01, 0.3], [0.1, 0.01, 0.3], [0.05, 0.09, 0.3]]]}"#;

/// The tetrahedron as ASCII STL, and as binary STL written from what the core reads of it.
fn tetra_stl() -> Vec<Vec<u8>> {
    let mesh = spherebody_core::io::mesh_files::mesh_from_obj(TETRA_OBJ, "t.obj").expect("the tetrahedron");
    let corners = |t: &[u32; 3]| t.map(|i| mesh.vertices[i as usize].as_vec3().to_array());
    let mut text = String::from("solid t\n");
    let mut bin = [vec![0u8; 80], (mesh.triangles.len() as u32).to_le_bytes().to_vec()].concat();
    for t in &mesh.triangles {
        text += "facet normal 0 0 0\nouter loop\n";
        bin.extend([0u8; 12]);
        for c in corners(t) {
            text += &format!("vertex {} {} {}\n", c[0], c[1], c[2]);
            bin.extend(c.iter().flat_map(|x| x.to_le_bytes()));
        }
        text += "endloop\nendfacet\n";
        bin.extend([0u8; 2]);
    }
    vec![text.into_bytes(), bin]
}

/// The seeds of `target`.
pub fn seeds(target: &str) -> Vec<Vec<u8>> {
    let c = corpus_dir();
    let body = default_body(BodyOptions::default()).expect("the default body");
    let cockpit = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../python/spherebody/data/cockpit.obj");
    match target {
        "bvh" => read_all(&files(&c, "bvh")).into_iter().filter(|s| s.len() < 2 << 20).collect(),
        "asf_amc" => files(&c.join("asfamc"), "amc")
            .iter()
            .filter_map(|amc| {
                let stem = amc.file_stem()?.to_string_lossy().trim_end_matches(|ch: char| ch.is_ascii_digit()).to_string();
                let asf = std::fs::read_to_string(c.join("asfamc").join(format!("{stem}.asf"))).ok()?;
                let frames: String = std::fs::read_to_string(amc).ok()?.lines().take(400).collect::<Vec<_>>().join("\n");
                Some(format!("{asf}{AMC_SEPARATOR}{frames}\n").into_bytes())
            })
            .collect(),
        "c3d" => read_all(&files(&c.join("c3d"), "c3d")),
        "model_json" => vec![model_to_json(&body).into_bytes()],
        "pose_json" => {
            let mut bent = Pose::rest(&body);
            if let Ok(k) = body.joint_index("l_knee") {
                bent.rotation[k] = glam::DQuat::from_rotation_x(1.0);
            }
            vec![pose_to_json(&Pose::rest(&body), &body).into_bytes(), pose_to_json(&bent, &body).into_bytes()]
        }
        "motion_json" => {
            let nj = body.n_joints();
            let frames = 3;
            let mut rot = vec![0.0; frames * nj * 4];
            rot.chunks_mut(4).for_each(|q| q[0] = 1.0);
            let m = Motion { frame_time_s: 1.0 / 30.0, n_frames: frames, rotations_wxyz: rot, translations: None, twist_rad: None, template: Pose::rest(&body) };
            vec![motion_to_json(&m, &body).into_bytes()]
        }
        "environment_json" => {
            let obj = std::fs::read_to_string(&cockpit).unwrap_or_default();
            spherebody_core::io::environment::environment_from_obj(&obj, "cockpit.obj").map(|p| vec![environment_to_json(&p).into_bytes()]).unwrap_or_default()
        }
        "environment_obj" => read_all(&[cockpit]),
        "sections_json" => vec![SECTIONS.as_bytes().to_vec()],
        "mesh_obj" => vec![TETRA_OBJ.as_bytes().to_vec()],
        "mesh_stl" => tetra_stl(),
        "mesh_ply" => vec![TETRA_PLY.as_bytes().to_vec()],
        "laban_mae" => read_all(&files(&c, "laban")),
        "laban_ms" => read_all(&files(&c.join("laban").join("microsoft"), "json")),
        _ => Vec::new(),
    }
}
