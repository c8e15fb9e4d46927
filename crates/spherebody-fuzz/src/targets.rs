//! The targets by name. Each takes any bytes; a `Result` error is a correct answer (the
//! input is bad and said so), a panic is a finding.

use spherebody_core::anthro::{default_body, BodyOptions};
use spherebody_core::capture::animation::Animation;
use spherebody_core::capture::asf::{parse_amc, parse_asf};
use spherebody_core::capture::bvh::{parse_bvh, write_bvh, BvhOptions};
use spherebody_core::capture::c3d_check::check_c3d;
use spherebody_core::capture::skeleton_body::skeleton_body;
use spherebody_core::io::environment::{environment_from_json, environment_from_obj, environment_to_json};
use spherebody_core::io::mesh_files::{mesh_from_obj, mesh_from_ply, mesh_from_stl};
use spherebody_core::io::model_json::{model_from_json, model_to_json};
use spherebody_core::io::motion_json::{motion_from_json, motion_to_json};
use spherebody_core::io::pose_json::{pose_from_json, pose_to_json};
use spherebody_core::io::sections_json::sections_from_json;
use spherebody_core::laban::mae_xml::{parse_mae_xml, write_mae_xml};
use spherebody_core::laban::ms_json::{parse_ms_json, write_ms_json};
use spherebody_core::model::BodyModel;
use std::sync::OnceLock;

/// A target: its name (also the seeds' folder and the libFuzzer selector) and its check.
pub type Target = (&'static str, fn(&[u8]));

pub const TARGETS: &[Target] = &[
    ("bvh", bvh),
    ("asf_amc", asf_amc),
    ("c3d", c3d),
    ("model_json", model_json),
    ("pose_json", pose_json),
    ("motion_json", motion_json),
    ("environment_json", environment_json),
    ("environment_obj", environment_obj),
    ("sections_json", sections_json),
    ("mesh_obj", mesh_obj),
    ("mesh_stl", mesh_stl),
    ("mesh_ply", mesh_ply),
    ("laban_mae", laban_mae),
    ("laban_ms", laban_ms),
];

/// The target of that name.
pub fn target(name: &str) -> Option<fn(&[u8])> {
    TARGETS.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
}

/// Separates the ASF part from the AMC part of an `asf_amc` input.
pub const AMC_SEPARATOR: &str = "\n#--- AMC ---\n";

fn text(data: &[u8]) -> std::borrow::Cow<'_, str> {
    String::from_utf8_lossy(data)
}

fn body() -> &'static BodyModel {
    static BODY: OnceLock<BodyModel> = OnceLock::new();
    BODY.get_or_init(|| default_body(BodyOptions::default()).expect("the default body"))
}

/// Written text that must parse back and write again unchanged.
fn same_again(first: &str, again: Result<String, spherebody_core::Error>, what: &str) {
    match again {
        Ok(second) => assert_eq!(first, second, "{what}: written, read and written again differs"),
        Err(e) => panic!("{what}: its own output does not parse: {e}\n{first}"),
    }
}

fn skeleton_checks(anim: &Animation) {
    // The file's skeleton as spheres (an error for absurd bones, never an allocation spree).
    let _ = skeleton_body(anim, 70.0);
    if anim.n_frames > 0 {
        let positions = anim.positions();
        assert_eq!(positions.len() % (3 * anim.n_frames), 0, "positions: not whole points of whole frames");
    }
}

fn bvh(data: &[u8]) {
    let Ok(c) = parse_bvh(&text(data), "f.bvh", BvhOptions { frames_mismatch_ok: true }) else { return };
    let written = write_bvh(&c);
    same_again(&written, parse_bvh(&written, "w.bvh", BvhOptions::default()).map(|c| write_bvh(&c)), "BVH");
    skeleton_checks(&Animation::from_capture(&c, 0.01));
}

fn asf_amc(data: &[u8]) {
    let t = text(data);
    let (asf, amc) = t.split_once(AMC_SEPARATOR).unwrap_or((&t, ""));
    let Ok(sk) = parse_asf(asf, "f.asf") else { return };
    assert_eq!(parse_asf(asf, "f.asf").ok(), Some(sk.clone()), "ASF: parsing is not deterministic");
    if let Ok(anim) = parse_amc(&sk, amc, "f.amc", 1.0 / 120.0) {
        assert_eq!(anim.n_joints(), sk.bones.len());
        skeleton_checks(&anim);
    }
}

fn c3d(data: &[u8]) {
    let Ok(s) = check_c3d(data, "f.c3d") else { return };
    assert!(s.points > 0 && s.rate_hz.is_finite() && s.rate_hz > 0.0, "{s:?}");
    assert!(s.frames_present <= s.frames_declared, "{s:?}");
    // What the reader may be asked to hold is bounded by the file: 4 words a point a frame.
    assert!(s.frames_present.saturating_mul(s.points).saturating_mul(8) <= data.len(), "{s:?} in {} bytes", data.len());
}

fn model_json(data: &[u8]) {
    let Ok(m) = model_from_json(&text(data), "f.json") else { return };
    let written = model_to_json(&m);
    same_again(&written, model_from_json(&written, "w.json").map(|m| model_to_json(&m)), "model JSON");
}

fn pose_json(data: &[u8]) {
    let b = body();
    let Ok(p) = pose_from_json(&text(data), "f.json", b) else { return };
    let written = pose_to_json(&p, b);
    same_again(&written, pose_from_json(&written, "w.json", b).map(|p| pose_to_json(&p, b)), "pose JSON");
}

fn motion_json(data: &[u8]) {
    let b = body();
    let Ok(m) = motion_from_json(&text(data), "f.json", b) else { return };
    let written = motion_to_json(&m, b);
    same_again(&written, motion_from_json(&written, "w.json", b).map(|m| motion_to_json(&m, b)), "motion JSON");
}

fn environment_json(data: &[u8]) {
    let Ok(p) = environment_from_json(&text(data), "f.json") else { return };
    let written = environment_to_json(&p);
    same_again(&written, environment_from_json(&written, "w.json").map(|p| environment_to_json(&p)), "environment JSON");
}

fn environment_obj(data: &[u8]) {
    let Ok(p) = environment_from_obj(&text(data), "f.obj") else { return };
    let written = environment_to_json(&p);
    same_again(&written, environment_from_json(&written, "w.json").map(|p| environment_to_json(&p)), "environment OBJ as JSON");
}

fn mesh_checks(m: spherebody_core::Result<spherebody_core::decompose::TriMesh>) {
    let Ok(m) = m else { return };
    assert!(m.vertices.iter().all(|v| v.is_finite()));
    assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < m.vertices.len()));
    if m.triangles.len() <= 20_000 {
        let _ = m.repaired("f");
    }
}

fn sections_json(data: &[u8]) {
    mesh_checks(sections_from_json(&text(data), "f.json"));
}

fn mesh_obj(data: &[u8]) {
    mesh_checks(mesh_from_obj(&text(data), "f.obj"));
}

fn mesh_stl(data: &[u8]) {
    mesh_checks(mesh_from_stl(data, "f.stl"));
}

fn mesh_ply(data: &[u8]) {
    mesh_checks(mesh_from_ply(data, "f.ply"));
}

fn laban_mae(data: &[u8]) {
    let Ok(s) = parse_mae_xml(&text(data), "f.laban") else { return };
    let written = write_mae_xml(&s);
    same_again(&written, parse_mae_xml(&written, "w.laban").map(|s| write_mae_xml(&s)), "MAE score");
}

fn laban_ms(data: &[u8]) {
    let Ok((s, _)) = parse_ms_json(&text(data), "f.json") else { return };
    let (written, _) = write_ms_json(&s);
    same_again(&written, parse_ms_json(&written, "w.json").map(|(s, _)| write_ms_json(&s).0), "LabanotationSuite score");
}
