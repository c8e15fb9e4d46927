//! The default body: shape of the tree, sphere counts, masses, and that it looks like a
//! person (head on top, feet on the floor, arms at the sides) at both levels.

use spherebody_core::anthro::{default_body, BodyOptions, Sex};
use spherebody_core::model::{Direction, JointKind};
use spherebody_core::{BodyModel, Pose, State};

fn body(sex: Sex) -> BodyModel {
    default_body(BodyOptions { sex, stature_m: None, mass_kg: None }).expect("default body builds")
}

fn rest_spheres(m: &BodyModel, level: usize) -> State {
    let mut st = State::new(m, level).unwrap();
    st.update(m, &Pose::rest(m), None, true).unwrap();
    st
}

#[test]
fn twenty_segments_nineteen_joints_with_the_stage() {
    let m = body(Sex::Male);
    assert_eq!(m.n_segments(), 20, "{:?}", m.segment_names);
    assert_eq!(m.n_joints(), 19);
    assert_eq!(m.segment_names[m.stage], "stage");
    let free: Vec<&str> = (0..m.n_joints()).filter(|&j| m.joint_kind[j] == JointKind::Free).map(|j| m.joint_names[j].as_str()).collect();
    assert_eq!(free, vec!["root"]);
}

#[test]
fn sphere_counts_near_the_seed() {
    for sex in [Sex::Male, Sex::Female] {
        let m = body(sex);
        let full = m.levels[m.level_index("full").unwrap()].len();
        let coarse = m.levels[m.level_index("coarse").unwrap()].len();
        assert!((290..=330).contains(&full), "{sex:?} full {full}");
        assert!((50..=70).contains(&coarse), "{sex:?} coarse {coarse}");
    }
}

#[test]
fn mass_adds_up_and_scales() {
    let m = body(Sex::Male);
    assert!((m.total_mass_kg() - 73.0).abs() < 1e-9, "{}", m.total_mass_kg());
    let big = default_body(BodyOptions { sex: Sex::Female, stature_m: Some(1.80), mass_kg: Some(80.0) }).unwrap();
    assert!((big.total_mass_kg() - 80.0).abs() < 1e-9);
    let st = rest_spheres(&big, 0);
    let top = st.spheres.iter().map(|s| s[2] + s[3]).fold(f64::MIN, f64::max);
    assert!((top - 1.80).abs() < 0.03, "top of head at {top}");
}

#[test]
fn looks_like_a_person_at_rest() {
    for level in ["full", "coarse"] {
        let m = body(Sex::Male);
        let li = m.level_index(level).unwrap();
        let st = rest_spheres(&m, li);
        let l = &m.levels[li];
        let extent = |seg: &str, f: &dyn Fn(&[f64; 4]) -> f64| {
            let s = m.segment_index(seg).unwrap();
            let (a, b) = l.segment_range[s];
            assert!(b > a, "{level}: {seg} has spheres");
            st.spheres[a..b].iter().map(f).fold(f64::MIN, f64::max)
        };
        let top = extent("head", &|s| s[2] + s[3]);
        assert!((top - 1.741).abs() < 0.03, "{level}: top of head {top}");
        let sole = -extent("l_foot", &|s| -(s[2] - s[3]));
        assert!(sole.abs() < 0.015, "{level}: sole at {sole}");
        let shoulder_width = extent("l_upper_arm", &|s| s[1] + s[3]) + extent("r_upper_arm", &|s| -(s[1] - s[3]));
        // The coarse level's spheres may stand out by its tolerance (tens of millimetres).
        let widest = if level == "coarse" { 0.62 } else { 0.55 };
        assert!((0.38..widest).contains(&shoulder_width), "{level}: shoulders {shoulder_width}");
        let hand_low = -extent("r_hand", &|s| -(s[2] - s[3]));
        assert!((0.6..0.85).contains(&hand_low), "{level}: fingertips at {hand_low}");
        let toe = extent("r_foot", &|s| s[0] + s[3]);
        assert!((0.12..0.25).contains(&toe), "{level}: toes at {toe}");
    }
}

#[test]
fn right_hand_directions_are_the_seeds() {
    let m = body(Sex::Male);
    let t = &m.directions[m.segment_index("r_hand").unwrap()];
    assert_eq!(t.get(Direction::Back), glam::DVec3::NEG_Y);
    assert_eq!(t.get(Direction::Top), glam::DVec3::NEG_Z);
    assert_eq!(t.get(Direction::Left), glam::DVec3::X);
}

#[test]
fn subparts_are_named() {
    let m = body(Sex::Male);
    let l = &m.levels[0];
    for name in ["nose", "left ear", "right ear", "heel", "nail", "elbow", "knee"] {
        assert!(l.subpart.iter().any(|s| s.as_deref() == Some(name)), "missing subpart {name}");
    }
}

#[test]
fn building_is_deterministic() {
    let tall = || default_body(BodyOptions { sex: Sex::Female, stature_m: Some(1.9), mass_kg: None }).unwrap();
    assert_eq!(tall(), tall());
}

#[test]
fn the_committed_models_are_a_fresh_rebuild() {
    // `make model` rewrites data/default-*.json; this fails if the data or the fit changed
    // without it, or if the fit stopped being deterministic.
    for sex in [Sex::Male, Sex::Female] {
        let committed = default_body(BodyOptions { sex, ..BodyOptions::default() }).unwrap();
        let fresh = spherebody_core::anthro::build_default_body(BodyOptions { sex, ..BodyOptions::default() }).unwrap();
        assert_eq!(committed, fresh, "{}: run `make model`", sex.name());
    }
}
