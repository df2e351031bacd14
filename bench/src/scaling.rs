//! Our side of the derive + emit scaling benchmark: `model::chain(k)` through Lagrange's
//! method (`System::equations_of_motion`) and Rust emission (`derive::emit_system`).
//!
//! Each K runs in a fresh process (the engine hash-conses expressions in a process-wide
//! arena, so a second derivation in the same process would reuse the first one's work), with
//! a wall-time limit after which the child is stopped.

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// One derivation of the chain of `k` links, timed.
#[derive(Clone, Debug, PartialEq)]
pub struct OursRow {
    pub k: usize,
    /// model built and M, c derived (s)
    pub derive_s: f64,
    /// `mass_matrix_and_bias` alone emitted and formatted (s): what the peers generate
    pub emit_s: f64,
    /// the whole generated module (every function, doc comments) emitted and formatted (s),
    /// after `emit_s`
    pub module_s: f64,
    /// arithmetic operations after CSE of `mass_matrix_and_bias` (M and c in one function)
    pub arithmetic: usize,
    /// sin/cos evaluations of `mass_matrix_and_bias` (`sin_cos` counts two)
    pub trig: usize,
    /// the same before CSE
    pub arithmetic_before_cse: usize,
}

impl OursRow {
    fn to_line(&self) -> String {
        format!(
            "ours-row {} {:e} {:e} {:e} {} {} {}",
            self.k,
            self.derive_s,
            self.emit_s,
            self.module_s,
            self.arithmetic,
            self.trig,
            self.arithmetic_before_cse
        )
    }

    fn parse(line: &str) -> Option<Self> {
        let mut it = line.strip_prefix("ours-row ")?.split_whitespace();
        Some(OursRow {
            k: it.next()?.parse().ok()?,
            derive_s: it.next()?.parse().ok()?,
            emit_s: it.next()?.parse().ok()?,
            module_s: it.next()?.parse().ok()?,
            arithmetic: it.next()?.parse().ok()?,
            trig: it.next()?.parse().ok()?,
            arithmetic_before_cse: it.next()?.parse().ok()?,
        })
    }
}

/// Derives and emits the chain of `k` links in this process; the line to print.
pub fn run_one(k: usize) -> String {
    let t0 = Instant::now();
    let sys = model::chain(k);
    let eom = sys.equations_of_motion().expect("the chain derives");
    let t1 = Instant::now();
    let (source, mc) = derive::emit_mass_matrix_and_bias(&sys, &eom).expect("the chain emits");
    let t2 = Instant::now();
    let module = derive::emit_system(&sys, &eom, "").expect("the chain emits");
    let t3 = Instant::now();
    std::hint::black_box((&source, &module.source));
    OursRow {
        k,
        derive_s: (t1 - t0).as_secs_f64(),
        emit_s: (t2 - t1).as_secs_f64(),
        module_s: (t3 - t2).as_secs_f64(),
        arithmetic: mc.after_cse.arithmetic(),
        trig: mc.after_cse.trig,
        arithmetic_before_cse: mc.before_cse.arithmetic(),
    }
    .to_line()
}

/// The outcome of one child process.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    Done(OursRow),
    /// stopped after the limit
    TimedOut(Duration),
    Failed(String),
}

/// Runs `exe --ours-one k` and waits at most `limit`.
pub fn run_child(exe: &std::path::Path, k: usize, limit: Duration) -> Outcome {
    let mut child = match Command::new(exe)
        .arg("--ours-one")
        .arg(k.to_string())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
    {
        Ok(c) => c,
        Err(e) => return Outcome::Failed(format!("spawn: {e}")),
    };
    let start = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(status)) => {
                let mut out = String::new();
                if let Some(mut s) = child.stdout.take() {
                    let _ = s.read_to_string(&mut out);
                }
                if !status.success() {
                    return Outcome::Failed(format!("child exited with {status}"));
                }
                return out
                    .lines()
                    .find_map(OursRow::parse)
                    .map(Outcome::Done)
                    .unwrap_or_else(|| Outcome::Failed("no result line".into()));
            }
            Ok(None) if start.elapsed() > limit => {
                let _ = child.kill();
                let _ = child.wait();
                return Outcome::TimedOut(limit);
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(e) => return Outcome::Failed(format!("wait: {e}")),
        }
    }
}
