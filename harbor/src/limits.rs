//! The ranges of every value a user gives, defined once and shared by the scenario files and
//! every subcommand, with errors that show values readably.

use std::fmt;

/// A closed or half-open range of allowed values of one setting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    /// Lowest allowed value.
    pub lo: f64,
    /// Whether `lo` itself is allowed.
    pub lo_included: bool,
    /// Highest allowed value.
    pub hi: f64,
    /// What the value is, with its unit.
    pub what: &'static str,
}

/// A value outside its range: the key, the value and the range.
#[derive(Clone, Debug, PartialEq)]
pub struct OutOfRange {
    pub key: String,
    pub value: f64,
    pub limit: Limit,
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let l = &self.limit;
        let lo = if l.lo_included { "from" } else { "above" };
        write!(
            f,
            "{} = {}: {} must be {lo} {} to {}",
            self.key,
            readable(self.value),
            l.what,
            readable(l.lo),
            readable(l.hi)
        )
    }
}

impl std::error::Error for OutOfRange {}

/// A number as a reader wants it: plain when moderate, in exponent form when very large or
/// small (never 309 digits), `NaN` and `inf` as such.
pub fn readable(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-4..1e7).contains(&a) {
        let s = format!("{v:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:e}")
    }
}

impl Limit {
    const fn closed(lo: f64, hi: f64, what: &'static str) -> Limit {
        Limit {
            lo,
            lo_included: true,
            hi,
            what,
        }
    }

    const fn positive(hi: f64, what: &'static str) -> Limit {
        Limit {
            lo: 0.0,
            lo_included: false,
            hi,
            what,
        }
    }

    /// Whether `v` is allowed.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && (v > self.lo || (self.lo_included && v == self.lo)) && v <= self.hi
    }

    /// `Ok(v)` when allowed, else the error naming `key`.
    pub fn check(&self, key: &str, v: f64) -> Result<f64, OutOfRange> {
        if self.contains(v) {
            Ok(v)
        } else {
            Err(OutOfRange {
                key: key.to_string(),
                value: v,
                limit: *self,
            })
        }
    }

    /// [`Limit::check`] for a count or a seed. The comparison is exact: every limit on
    /// integers is below 2^53, where `u64` to `f64` is exact, and a larger value converts to
    /// at least 2^53.
    pub fn check_integer(&self, key: &str, v: u64) -> Result<u64, OutOfRange> {
        self.check(key, v as f64).map(|_| v)
    }
}

/// Wave heading chi (deg): the direction the waves travel.
pub const HEADING: Limit = Limit::closed(-360.0, 360.0, "the wave heading (deg)");
/// Significant wave height (m): beyond the largest seas on record.
pub const HS: Limit = Limit::positive(30.0, "the significant wave height (m)");
/// Mean wave period T1 (s).
pub const T1: Limit = Limit::closed(1.0, 40.0, "the mean wave period T1 (s)");
/// Modal wave period Tp (s).
pub const TP: Limit = Limit::closed(1.0, 50.0, "the modal wave period Tp (s)");
/// Simulated duration (s): up to a day of sea.
pub const DURATION: Limit = Limit::positive(86_400.0, "the duration (s)");
/// RK4 step (s).
pub const STEP: Limit = Limit::closed(1e-5, 1.0, "the integration step (s)");
/// Relative tolerance of the adaptive integrator.
pub const RTOL: Limit = Limit::closed(1e-14, 0.1, "the relative tolerance");
/// Absolute tolerance of the adaptive integrator.
pub const ATOL: Limit = Limit::closed(1e-16, 1.0, "the absolute tolerance");
/// Largest adaptive step (s).
pub const MAX_STEP: Limit = Limit::closed(1e-5, 10.0, "the largest adaptive step (s)");
/// Output interval (s).
pub const OUTPUT_INTERVAL: Limit = Limit::closed(1e-4, 3600.0, "the output interval (s)");
/// Number of wave components.
pub const COMPONENTS: Limit = Limit::closed(1.0, 100_000.0, "the number of wave components");
/// Sway damping ratio.
pub const DAMPING: Limit = Limit::closed(0.0, 2.0, "the sway damping ratio zeta");
/// Rope length (m).
pub const ROPE: Limit = Limit::positive(1000.0, "the rope length (m)");
/// Masses (kg).
pub const MASS: Limit = Limit::positive(1e8, "a mass (kg)");
/// Crane dimensions (m).
pub const LENGTH: Limit = Limit::positive(1000.0, "a crane dimension (m)");
/// Positions along the ship (m).
pub const POSITION: Limit = Limit::closed(-1000.0, 1000.0, "a position on the ship (m)");
/// Gravity (m/s^2).
pub const GRAVITY: Limit = Limit::positive(100.0, "the gravitational acceleration (m/s^2)");
/// Gains of a PD law.
pub const GAIN: Limit = Limit::closed(0.0, 1e12, "a gain");
/// Initial sway angles (deg): the equations are singular at 90 deg.
pub const SWAY_ANGLE: Limit = Limit::closed(-89.0, 89.0, "an initial sway angle (deg)");
/// Initial angular rates (deg/s).
pub const ANGULAR_RATE: Limit = Limit::closed(-1000.0, 1000.0, "an initial angular rate (deg/s)");
/// Initial speeds (m/s).
pub const SPEED: Limit = Limit::closed(-100.0, 100.0, "an initial speed (m/s)");
/// Hoisting speed (m/s).
pub const HOIST_SPEED: Limit = Limit::positive(10.0, "the hoisting speed (m/s)");
/// Hoisting acceleration (m/s^2).
pub const HOIST_ACCEL: Limit = Limit::positive(20.0, "the hoisting acceleration (m/s^2)");
/// Start time of a move (s).
pub const START: Limit = Limit::closed(0.0, 86_400.0, "a start time (s)");
/// Seeds per case in studies.
pub const SEEDS: Limit = Limit::closed(1.0, 1000.0, "the number of seeds");
/// The seed of the random wave phases: the integers that JSON readers holding numbers as
/// doubles read back unchanged (up to 2^53 - 1), since every output records its seed.
pub const SEED: Limit = Limit::closed(0.0, 9_007_199_254_740_991.0, "the seed");
/// Heading increment of a sweep (deg); it must also divide 360.
pub const HEADING_STEP: Limit = Limit::closed(0.1, 360.0, "the heading increment (deg)");
/// Length of a time-domain realization of the ship motion (s).
pub const TIME_DOMAIN: Limit = Limit::positive(1e7, "the time-domain duration (s)");
/// Sampling interval of a time-domain realization of the ship motion (s).
pub const SAMPLE_INTERVAL: Limit = Limit::closed(1e-3, 60.0, "the sampling interval (s)");
/// Samples of a time-domain realization beyond which it is refused (minutes of computing).
pub const MAX_SAMPLES: f64 = 1e8;
/// Polynomial order of the Savitzky-Golay smoother: second derivatives need at least 2.
pub const SMOOTHER_ORDER: Limit = Limit::closed(2.0, 6.0, "the smoother's polynomial order");
/// Half window of the Savitzky-Golay smoother (samples).
pub const SMOOTHER_HALF_WINDOW: Limit =
    Limit::closed(1.0, 100_000.0, "the smoother's half window (samples)");

/// The largest acceptable sway angle of a control design (deg).
pub const CONTROL_ANGLE: Limit = Limit::positive(90.0, "a largest acceptable sway angle (deg)");
/// The largest acceptable drive speed of a control design (m/s).
pub const DRIVE_SPEED: Limit = Limit::positive(100.0, "a drive speed (m/s)");
/// A drive's force limit in g times its moving mass.
pub const FORCE_G: Limit = Limit::positive(10.0, "a drive force limit (g of the moving mass)");
/// The natural frequency of a travel servo (rad/s).
pub const SERVO_FREQUENCY: Limit = Limit::positive(100.0, "a servo frequency (rad/s)");
/// Output rows beyond which a time series is not written (about 2 GB of CSV): raise the
/// output interval instead.
pub const MAX_OUTPUT_ROWS: f64 = 1e7;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_readable() {
        assert_eq!(readable(1e308), "1e308");
        assert_eq!(readable(0.88), "0.88");
        assert_eq!(readable(400.0), "400");
        assert_eq!(readable(-360.0), "-360");
        assert_eq!(readable(1e-9), "1e-9");
        let e = HEADING.check("sea.heading", 400.0).unwrap_err().to_string();
        assert_eq!(
            e,
            "sea.heading = 400: the wave heading (deg) must be from -360 to 360"
        );
        let e = HS.check("--hs", 1e300).unwrap_err().to_string();
        assert!(e.contains("1e300") && e.len() < 120, "{e}");
        assert!(HS.check("hs", 0.0).is_err() && HS.check("hs", 30.0).is_ok());
    }

    #[test]
    fn integers_are_compared_exactly() {
        let top = 9_007_199_254_740_991u64;
        assert_eq!(SEED.check_integer("--seed", top), Ok(top));
        assert!(SEED.check_integer("--seed", top + 1).is_err());
        let e = SEED
            .check_integer("--seed", u64::MAX)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("--seed = 1.8446744073709552e19: the seed"),
            "{e}"
        );
        assert!(SEEDS.check_integer("--seeds", 0).is_err());
        assert_eq!(SEEDS.check_integer("--seeds", 1000), Ok(1000));
    }
}
