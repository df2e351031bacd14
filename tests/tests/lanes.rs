//! The generated functions give the same bits in the AVX2 lanes as in the baseline lanes.
//!
//! On x86-64 with AVX2 every generated function runs its sines and cosines four at a time;
//! with `HARBOR_EOM_BASELINE` set, or without AVX2, two at a time. The test computes every
//! public function of the three models over the same cases in this process and again in a
//! child process of this test binary started with `HARBOR_EOM_BASELINE=1`, and compares
//! the results bit for bit, function by function.

mod support;

use harbor_eom::{Jacobians, crane, crane_held, crane6};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;
use std::collections::BTreeMap;
use std::process::Command;
use support::*;

/// Set in the child process: print the digests instead of comparing them.
const CHILD: &str = "HARBOR_TESTS_LANES_CHILD";
const CASES: usize = 500;

/// FNV-1a over the bit patterns of the results of one function.
#[derive(Clone, Copy)]
struct Digest(u64);

impl Digest {
    fn add(&mut self, values: impl IntoIterator<Item = f64>) {
        for v in values {
            for b in v.to_bits().to_le_bytes() {
                self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
            }
        }
    }
}

/// Digest per function over the same deterministic cases.
fn digests() -> BTreeMap<&'static str, u64> {
    let mut d: BTreeMap<&'static str, Digest> = BTreeMap::new();
    let mut add = |name: &'static str, values: Vec<f64>| {
        d.entry(name)
            .or_insert(Digest(0xcbf2_9ce4_8422_2325))
            .add(values)
    };
    let mut runner = TestRunner::deterministic();
    let free = case();
    let held = (held_params(), state2(), ship());
    let six = case6();
    for _ in 0..CASES {
        let c = free.new_tree(&mut runner).expect("case").current();
        let (p, q, qd, s, u) = (&c.p, &c.q, &c.q_d, &c.s, &c.u);
        add(
            "crane::mass_matrix",
            crane::mass_matrix(p, q, s).iter().copied().collect(),
        );
        add(
            "crane::bias",
            crane::bias(p, q, qd, s).iter().copied().collect(),
        );
        add(
            "crane::coriolis",
            crane::coriolis(p, q, qd, s).iter().copied().collect(),
        );
        add(
            "crane::gravity",
            crane::gravity(p, q, s).iter().copied().collect(),
        );
        add(
            "crane::excitation",
            crane::excitation(p, q, qd, s).iter().copied().collect(),
        );
        let (m, b) = crane::mass_matrix_and_bias(p, q, qd, s);
        add(
            "crane::mass_matrix_and_bias",
            m.iter().chain(b.iter()).copied().collect(),
        );
        add(
            "crane::kinetic_energy",
            vec![crane::kinetic_energy(p, q, qd, s)],
        );
        add(
            "crane::potential_energy",
            vec![crane::potential_energy(p, q, s)],
        );
        let a = crane::accelerations(p, q, qd, s, u).expect("regular case");
        add("crane::accelerations", a.iter().copied().collect());
        add(
            "crane::jacobians",
            jacobian_values(&crane::jacobians(p, q, qd, s, u)),
        );

        let (p, (q, qd, _), s) = held.new_tree(&mut runner).expect("held case").current();
        let s = held_s(&s);
        let (p, q, qd, s) = (&p, &q, &qd, &s);
        add(
            "crane_held::mass_matrix",
            crane_held::mass_matrix(p, q, s).iter().copied().collect(),
        );
        add(
            "crane_held::bias",
            crane_held::bias(p, q, qd, s).iter().copied().collect(),
        );
        let (m, b) = crane_held::mass_matrix_and_bias(p, q, qd, s);
        add(
            "crane_held::mass_matrix_and_bias",
            m.iter().chain(b.iter()).copied().collect(),
        );
        add(
            "crane_held::kinetic_energy",
            vec![crane_held::kinetic_energy(p, q, qd, s)],
        );
        let a = crane_held::accelerations(p, q, qd, s).expect("regular case");
        add("crane_held::accelerations", a.iter().copied().collect());
        add(
            "crane_held::jacobians",
            jacobian_values(&crane_held::jacobians(p, q, qd, s)),
        );

        let c = six.new_tree(&mut runner).expect("crane6 case").current();
        let (p, q, qd, s, u) = (&c.p, &c.q, &c.q_d, &c.s, &c.u);
        add(
            "crane6::mass_matrix",
            crane6::mass_matrix(p, q, s).iter().copied().collect(),
        );
        add(
            "crane6::bias",
            crane6::bias(p, q, qd, s).iter().copied().collect(),
        );
        add(
            "crane6::coriolis",
            crane6::coriolis(p, q, qd, s).iter().copied().collect(),
        );
        add(
            "crane6::gravity",
            crane6::gravity(p, q, s).iter().copied().collect(),
        );
        add(
            "crane6::excitation",
            crane6::excitation(p, q, qd, s).iter().copied().collect(),
        );
        let (m, b) = crane6::mass_matrix_and_bias(p, q, qd, s);
        add(
            "crane6::mass_matrix_and_bias",
            m.iter().chain(b.iter()).copied().collect(),
        );
        add(
            "crane6::kinetic_energy",
            vec![crane6::kinetic_energy(p, q, qd, s)],
        );
        add(
            "crane6::potential_energy",
            vec![crane6::potential_energy(p, q, s)],
        );
        let a = crane6::accelerations(p, q, qd, s, u).expect("regular case");
        add("crane6::accelerations", a.iter().copied().collect());
        add(
            "crane6::jacobians",
            jacobian_values(&crane6::jacobians(p, q, qd, s, u)),
        );
    }
    d.into_iter().map(|(k, v)| (k, v.0)).collect()
}

/// Every number of a [`Jacobians`], in a fixed order.
fn jacobian_values(j: &Jacobians) -> Vec<f64> {
    let mut v: Vec<f64> = j.m.iter().chain(j.c_minus_f.iter()).copied().collect();
    v.extend(j.q.iter().chain(j.q_d.iter()).chain(j.u.iter()));
    for m in j.s.iter().chain(&j.m_q).chain(&j.m_s) {
        v.extend(m.iter());
    }
    v
}

#[test]
fn lanes_do_not_change_results() {
    let here = digests();
    if std::env::var_os(CHILD).is_some() {
        // A line of its own: the test harness has printed the test's name without one.
        println!();
        for (name, d) in &here {
            println!("digest {name} {d:016x}");
        }
        return;
    }
    let avx2_here = cfg!(target_arch = "x86_64")
        && std::env::var_os("HARBOR_EOM_BASELINE").is_none()
        && is_avx2();
    if !avx2_here {
        eprintln!(
            "NOTE: this process runs the baseline lanes too (no AVX2, or HARBOR_EOM_BASELINE \
             is set): the comparison below checks only that runs repeat"
        );
    }
    let exe = std::env::current_exe().expect("the test binary's path");
    let out = Command::new(exe)
        .args([
            "--exact",
            "lanes_do_not_change_results",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD, "1")
        .env("HARBOR_EOM_BASELINE", "1")
        .output()
        .expect("the test binary runs as a child");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "child failed: {stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let there: BTreeMap<String, u64> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("digest "))
        .map(|l| {
            let (name, hex) = l.split_once(' ').expect("name and digest");
            (
                name.to_string(),
                u64::from_str_radix(hex, 16).expect("hex digest"),
            )
        })
        .collect();
    assert_eq!(there.len(), here.len(), "child printed {there:?}");
    let differ: Vec<&str> = here
        .iter()
        .filter(|(name, d)| there.get(**name) != Some(d))
        .map(|(name, _)| *name)
        .collect();
    assert!(
        differ.is_empty(),
        "AVX2 and baseline lanes differ in {differ:?}"
    );
    println!(
        "{} functions x {CASES} cases: same bits with {} and with the baseline lanes",
        here.len(),
        if avx2_here {
            "AVX2"
        } else {
            "this process's lanes"
        }
    );
}

#[cfg(target_arch = "x86_64")]
fn is_avx2() -> bool {
    std::is_x86_feature_detected!("avx2")
}

#[cfg(not(target_arch = "x86_64"))]
fn is_avx2() -> bool {
    false
}
