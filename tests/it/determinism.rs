//! Determinism: the same scenario run twice (also on two threads at once) gives identical decoded
//! logs, and its final body transforms hash to a committed value.
//!
//! Re-minting the golden hash: a deliberate change to the physics (Rapier version, friction
//! model, timestep) changes it. Run `cargo test --test it determinism -- --nocapture`, read the
//! `final transforms hash` line, put it in `GOLDEN` below, and say why in the commit message.

use super::{root, scratch};
use tabletop::scenario::{load_scenario, run_scenario, RunOptions};

/// FNV-1a over the bit patterns of every part's final (x, y, θ), in placement order.
fn transforms_hash(poses: &[(String, tabletop::geometry::Pose)]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for (name, p) in poses {
        for b in name.bytes().chain(
            [p.x, p.y, p.theta]
                .iter()
                .flat_map(|v| v.to_bits().to_le_bytes()),
        ) {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

const SCENARIO: &str = "scenarios/corner_drop.toml";
const GOLDEN: u64 = 0x7852_5a00_8cd6_6085;

fn run_once(tag: &str) -> (Vec<tabletop::log::DecodedMessage>, u64) {
    run_file(SCENARIO, tag)
}

fn run_file(scenario: &str, tag: &str) -> (Vec<tabletop::log::DecodedMessage>, u64) {
    let sc = load_scenario(&root().join(scenario)).unwrap();
    let dir = scratch(tag);
    let r = run_scenario(&sc, &RunOptions { log_dir: dir }, None).unwrap();
    (
        tabletop::log::decode_all(&r.log).unwrap(),
        transforms_hash(&r.final_poses),
    )
}

#[test]
fn same_scenario_twice_gives_identical_decoded_logs() {
    let (a, ha) = run_once("det-a");
    let (b, hb) = run_once("det-b");
    assert!(!a.is_empty());
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x, y);
    }
    assert_eq!(ha, hb);
}

/// Seeded robot errors and delays, and seeded gusts: a caging transport repeats message for
/// message.
#[test]
fn cage_transport_twice_gives_identical_decoded_logs() {
    let (a, ha) = run_file("scenarios/cage_s_nonconvex.toml", "det-cage-a");
    let (b, hb) = run_file("scenarios/cage_s_nonconvex.toml", "det-cage-b");
    assert!(a.iter().any(|m| m.topic == "/cage") && a.iter().any(|m| m.topic == "/disturbance"));
    assert_eq!(a, b);
    assert_eq!(ha, hb);
}

#[test]
fn runs_on_two_threads_agree() {
    let t1 = std::thread::spawn(|| run_once("det-t1"));
    let t2 = std::thread::spawn(|| run_once("det-t2"));
    let (a, ha) = t1.join().unwrap();
    let (b, hb) = t2.join().unwrap();
    assert_eq!(a, b);
    assert_eq!(ha, hb);
}

#[test]
fn final_transforms_match_the_committed_hash() {
    let (_, h) = run_once("det-golden");
    println!("final transforms hash: {h:#018x}");
    assert_eq!(
        h, GOLDEN,
        "physics changed: see this module's doc to re-mint deliberately"
    );
}
