//! Hoisting: the rope length l(t) with its rate and acceleration.
//!
//! A move from `from` to `to` starts at `start`, accelerates at `accel` up to `speed`, runs at
//! that speed, and decelerates at `accel` to stop at `to` (a trapezoidal speed profile; a
//! triangular one when the move is too short to reach `speed`). Before the start and after
//! the stop the length is constant.

/// The rope length over time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hoist {
    /// l(t) = l.
    Constant(f64),
    /// From `from` to `to` (m), starting at `start` (s), at most `speed` (m/s) and `accel`
    /// (m/s^2).
    Move {
        from: f64,
        to: f64,
        start: f64,
        speed: f64,
        accel: f64,
    },
}

impl Hoist {
    /// A move, checked: positive lengths, speed and acceleration; the error names the value.
    pub fn moving(from: f64, to: f64, start: f64, speed: f64, accel: f64) -> Result<Hoist, String> {
        for (name, v) in [
            ("from", from),
            ("to", to),
            ("speed", speed),
            ("accel", accel),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("hoist.{name} = {v}: must be positive"));
            }
        }
        if !(start.is_finite() && start >= 0.0) {
            return Err(format!("hoist.start = {start}: must be zero or positive"));
        }
        Ok(Hoist::Move {
            from,
            to,
            start,
            speed,
            accel,
        })
    }

    /// The length at the start.
    pub fn initial(&self) -> f64 {
        match *self {
            Hoist::Constant(l) => l,
            Hoist::Move { from, .. } => from,
        }
    }

    /// The shortest length over the whole run.
    pub fn shortest(&self) -> f64 {
        match *self {
            Hoist::Constant(l) => l,
            Hoist::Move { from, to, .. } => from.min(to),
        }
    }

    /// When the move ends (the start for a constant length).
    pub fn end(&self) -> f64 {
        match *self {
            Hoist::Constant(_) => 0.0,
            Hoist::Move {
                from,
                to,
                start,
                speed,
                accel,
            } => {
                let (t_ramp, t_cruise, _) = phases((to - from).abs(), speed, accel);
                start + 2.0 * t_ramp + t_cruise
            }
        }
    }

    /// (l, l', l'') at time `t`.
    pub fn at(&self, t: f64) -> [f64; 3] {
        match *self {
            Hoist::Constant(l) => [l, 0.0, 0.0],
            Hoist::Move {
                from,
                to,
                start,
                speed,
                accel,
            } => {
                let dist = (to - from).abs();
                let sign = if to >= from { 1.0 } else { -1.0 };
                let (t_ramp, t_cruise, v_top) = phases(dist, speed, accel);
                let tau = t - start;
                let (s, v, a) = if tau <= 0.0 {
                    (0.0, 0.0, 0.0)
                } else if tau < t_ramp {
                    (0.5 * accel * tau * tau, accel * tau, accel)
                } else if tau < t_ramp + t_cruise {
                    let d = tau - t_ramp;
                    (0.5 * accel * t_ramp * t_ramp + v_top * d, v_top, 0.0)
                } else if tau < 2.0 * t_ramp + t_cruise {
                    let r = 2.0 * t_ramp + t_cruise - tau;
                    (dist - 0.5 * accel * r * r, accel * r, -accel)
                } else {
                    (dist, 0.0, 0.0)
                };
                [from + sign * s, sign * v, sign * a]
            }
        }
    }
}

/// Ramp time, cruise time and top speed of a trapezoidal move over `dist`.
fn phases(dist: f64, speed: f64, accel: f64) -> (f64, f64, f64) {
    let t_full = speed / accel;
    if accel * t_full * t_full >= dist {
        // Triangular: accelerate over half the distance, then decelerate.
        let t = (dist / accel).sqrt();
        (t, 0.0, accel * t)
    } else {
        (t_full, (dist - accel * t_full * t_full) / speed, speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_move_reaches_its_end_with_bounded_speed_and_acceleration() {
        let h = Hoist::moving(8.0, 3.0, 10.0, 0.5, 0.2).unwrap();
        assert_eq!(h.at(0.0), [8.0, 0.0, 0.0]);
        let end = h.end();
        // 2.5 s ramps (0.625 m each), 3.75 m at 0.5 m/s: 7.5 s.
        assert!((end - (10.0 + 5.0 + 7.5)).abs() < 1e-12, "{end}");
        assert_eq!(h.at(end + 1.0), [3.0, 0.0, 0.0]);
        // The length is the integral of the rate: midpoint rule over a fine grid.
        let dt = 1e-3;
        let mut l = 8.0;
        let mut t = 0.0;
        while t < end + 1.0 {
            let [_, v, a] = h.at(t + 0.5 * dt);
            assert!(v.abs() <= 0.5 + 1e-12 && a.abs() <= 0.2 + 1e-12);
            l += v * dt;
            t += dt;
        }
        assert!((l - 3.0).abs() < 1e-6, "{l}");
    }

    #[test]
    fn a_short_move_is_triangular() {
        let h = Hoist::moving(8.0, 8.1, 0.0, 1.0, 0.1).unwrap();
        let top = (0..1000)
            .map(|k| h.at(k as f64 * 0.01)[1])
            .fold(0.0f64, f64::max);
        assert!(
            top < 1.0 && (top - 0.1f64.sqrt() * 0.1f64.sqrt()).abs() < 2e-3,
            "{top}"
        );
        assert!((h.at(h.end())[0] - 8.1).abs() < 1e-12);
    }

    #[test]
    fn bad_values_are_named() {
        assert!(
            Hoist::moving(8.0, -1.0, 0.0, 1.0, 1.0)
                .unwrap_err()
                .contains("hoist.to")
        );
        assert!(
            Hoist::moving(8.0, 4.0, 0.0, 0.0, 1.0)
                .unwrap_err()
                .contains("hoist.speed")
        );
    }
}
