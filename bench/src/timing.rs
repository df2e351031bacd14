//! Side-by-side timing: contenders run interleaved, in a rotating order, each over its
//! own copy of the same pre-generated samples (converted to its input types before timing);
//! each run gives ns per call, the figure is the median of runs.

use std::hint::black_box;
use std::time::{Duration, Instant};

/// One pass over all samples; returns a checksum that is passed through `black_box`.
pub type Pass<'a> = Box<dyn FnMut() -> f64 + 'a>;

pub struct Contender<'a> {
    pub name: String,
    /// calls made by one pass
    pub calls: usize,
    pub pass: Pass<'a>,
}

impl<'a> Contender<'a> {
    pub fn new(name: impl Into<String>, calls: usize, pass: impl FnMut() -> f64 + 'a) -> Self {
        assert!(calls > 0);
        Contender {
            name: name.into(),
            calls,
            pass: Box::new(pass),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Stats {
    pub name: String,
    /// ns per call, one per run, sorted
    pub runs: Vec<f64>,
    /// the same in the order of the rounds (all contenders run once per round)
    pub rounds: Vec<f64>,
}

/// Median of the per-round ratios a / b: both ran in the same round, close in time, so
/// load from elsewhere on the machine mostly cancels.
pub fn paired_ratio(a: &Stats, b: &Stats) -> f64 {
    let mut r: Vec<f64> = a.rounds.iter().zip(&b.rounds).map(|(x, y)| x / y).collect();
    r.sort_by(f64::total_cmp);
    median_sorted(&r)
}

fn median_sorted(v: &[f64]) -> f64 {
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

impl Stats {
    pub fn median(&self) -> f64 {
        median_sorted(&self.runs)
    }

    pub fn min(&self) -> f64 {
        self.runs[0]
    }

    pub fn max(&self) -> f64 {
        self.runs[self.runs.len() - 1]
    }
}

#[derive(Clone, Copy, Debug)]
pub struct Config {
    /// number of timed runs per contender (the median is taken)
    pub runs: usize,
    /// wall time one run of one contender should take
    pub run_time: Duration,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            runs: 31,
            run_time: Duration::from_millis(20),
        }
    }
}

fn time_passes(pass: &mut Pass<'_>, passes: usize) -> Duration {
    let start = Instant::now();
    for _ in 0..passes {
        black_box(pass());
    }
    start.elapsed()
}

/// Times every contender; returns their statistics in the given order.
pub fn measure(contenders: &mut [Contender<'_>], cfg: Config) -> Vec<Stats> {
    assert!(cfg.runs > 0);
    // Warm up and calibrate: passes per run so that a run takes about cfg.run_time.
    let passes: Vec<usize> = contenders
        .iter_mut()
        .map(|c| {
            time_passes(&mut c.pass, 2);
            let one = time_passes(&mut c.pass, 3).as_secs_f64() / 3.0;
            ((cfg.run_time.as_secs_f64() / one.max(1e-9)).ceil() as usize).max(1)
        })
        .collect();
    let mut runs: Vec<Vec<f64>> = vec![Vec::with_capacity(cfg.runs); contenders.len()];
    let n = contenders.len();
    for r in 0..cfg.runs {
        for k in 0..n {
            let i = (k + r) % n;
            let t = time_passes(&mut contenders[i].pass, passes[i]);
            let calls = passes[i] * contenders[i].calls;
            runs[i].push(t.as_secs_f64() * 1e9 / calls as f64);
        }
    }
    contenders
        .iter()
        .zip(runs)
        .map(|(c, rounds)| {
            let mut v = rounds.clone();
            v.sort_by(f64::total_cmp);
            Stats {
                name: c.name.clone(),
                runs: v,
                rounds,
            }
        })
        .collect()
}
