//! Untangling takes a body's parts out of each other with small turns of the limb joints,
//! leaves a body that is not tangled as it is, and never turns a joint past its stops.

use glam::{DQuat, DVec3};
use spherebody_core::anthro::{default_body, BodyOptions};
use spherebody_core::collide::stops::check_stops;
use spherebody_core::collide::{collide, rotations_of, Kind, Options, Posed};
use spherebody_core::untangle::{limb_joints, untangle, UntangleOptions};
use spherebody_core::{BodyModel, Pose, State};

fn overlaps(m: &BodyModel, rotations: &[DQuat]) -> usize {
    let mut p = Pose::rest(m);
    p.rotation.copy_from_slice(rotations);
    let mut st = State::new(m, 0).unwrap();
    st.update(m, &p, None, true).unwrap();
    let rot = rotations_of(&st);
    collide(&[Posed::from_state(m, &st, &rot)], &[], &Options::default()).iter().filter(|c| c.kind == Kind::Overlap).count()
}

fn set(m: &BodyModel, q: &mut [DQuat], joint: &str, rotation: DQuat) {
    q[m.joint_index(joint).unwrap()] = rotation;
}

#[test]
fn crossed_thighs_and_an_arm_in_the_chest_come_apart() {
    let m = default_body(BodyOptions::default()).unwrap();
    let mut q = vec![DQuat::IDENTITY; m.n_joints()];
    // Each thigh swung 14° across the midline (adduction), an arm swung into the chest.
    set(&m, &mut q, "l_hip", DQuat::from_rotation_x(-0.25));
    set(&m, &mut q, "r_hip", DQuat::from_rotation_x(0.25));
    set(&m, &mut q, "r_shoulder", DQuat::from_rotation_y(-0.9) * DQuat::from_rotation_x(0.45));
    assert!(overlaps(&m, &q) > 0);
    let opts = UntangleOptions { level: 0, movable: limb_joints(&m), max_iterations: 30, margin_m: 0.002, regularise: spherebody_core::untangle::REGULARISE };
    let mut out = q.clone();
    let rep = untangle(&m, &Pose::rest(&m), &mut out, &[], 1, &opts).unwrap();
    assert_eq!(overlaps(&m, &out), 0, "{rep:?}");
    assert!(rep[0].overlaps_before > 0 && rep[0].overlaps_after == 0 && rep[0].iterations > 0);
    // Small turns, and only of limb joints.
    assert!(rep[0].turn_rad < 0.35, "{rep:?}");
    for (j, name) in m.joint_names.iter().enumerate() {
        if ["lumbar", "thoracic", "cervical", "atlanto_occipital", "root"].contains(&name.as_str()) {
            assert_eq!(out[j], q[j], "{name} moved");
        }
    }
    assert!(check_stops(&m, &out).is_empty(), "{:?}", check_stops(&m, &out));
}

#[test]
fn an_untangled_body_is_left_as_it_is() {
    let m = default_body(BodyOptions::default()).unwrap();
    let mut q = vec![DQuat::IDENTITY; m.n_joints()];
    set(&m, &mut q, "l_knee", DQuat::from_rotation_y(0.8));
    let opts = UntangleOptions { level: 0, movable: limb_joints(&m), max_iterations: 30, margin_m: 0.002, regularise: spherebody_core::untangle::REGULARISE };
    let mut out = q.clone();
    let rep = untangle(&m, &Pose::rest(&m), &mut out, &[DVec3::ZERO; 20][..m.n_joints()], 1, &opts).unwrap();
    assert_eq!(out, q);
    assert_eq!((rep[0].iterations, rep[0].overlaps_before), (0, 0));
}
