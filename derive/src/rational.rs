//! Exact rational constants.

use std::cmp::Ordering;
use std::fmt;

/// An exact rational number `num / den`, always reduced, with `den > 0`.
///
/// Coefficients in Lagrangian mechanics stay small (halves from kinetic energy, integers from
/// differentiation), so 64-bit parts computed through 128-bit intermediates are ample; an
/// overflow is a bug in the caller's model and panics with a message rather than wrapping.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct Rational {
    num: i64,
    den: i64,
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };
    /// Minus one.
    pub const MINUS_ONE: Rational = Rational { num: -1, den: 1 };

    /// `num / den`, reduced. Panics if `den == 0`.
    pub fn new(num: i64, den: i64) -> Rational {
        Rational::from_i128(num as i128, den as i128)
    }

    /// The integer `n`.
    pub const fn int(n: i64) -> Rational {
        Rational { num: n, den: 1 }
    }

    fn from_i128(num: i128, den: i128) -> Rational {
        assert!(den != 0, "rational with zero denominator");
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        let fit = |v: i128| i64::try_from(v).expect("rational coefficient overflowed 64 bits");
        Rational {
            num: fit(n),
            den: fit(d),
        }
    }

    /// The numerator (sign carrier).
    pub fn numer(self) -> i64 {
        self.num
    }

    /// The denominator, positive.
    pub fn denom(self) -> i64 {
        self.den
    }

    /// Whether this is zero.
    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    /// Whether this is one.
    pub fn is_one(self) -> bool {
        self.num == 1 && self.den == 1
    }

    /// Whether this is an integer.
    pub fn is_integer(self) -> bool {
        self.den == 1
    }

    /// Whether this is negative.
    pub fn is_negative(self) -> bool {
        self.num < 0
    }

    /// The absolute value.
    pub fn abs(self) -> Rational {
        Rational {
            num: self.num.abs(),
            den: self.den,
        }
    }

    /// `1 / self`. Panics on zero.
    pub fn recip(self) -> Rational {
        Rational::from_i128(self.den as i128, self.num as i128)
    }

    /// `self^n` for any integer `n` (negative powers of zero panic).
    pub fn powi(self, n: i32) -> Rational {
        let base = if n < 0 { self.recip() } else { self };
        let mut acc = Rational::ONE;
        for _ in 0..n.unsigned_abs() {
            acc = acc * base;
        }
        acc
    }

    /// The nearest `f64`.
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }
}

impl std::ops::Add for Rational {
    type Output = Rational;
    fn add(self, o: Rational) -> Rational {
        Rational::from_i128(
            self.num as i128 * o.den as i128 + o.num as i128 * self.den as i128,
            self.den as i128 * o.den as i128,
        )
    }
}

impl std::ops::Sub for Rational {
    type Output = Rational;
    fn sub(self, o: Rational) -> Rational {
        self + (-o)
    }
}

impl std::ops::Mul for Rational {
    type Output = Rational;
    fn mul(self, o: Rational) -> Rational {
        Rational::from_i128(
            self.num as i128 * o.num as i128,
            self.den as i128 * o.den as i128,
        )
    }
}

impl std::ops::Div for Rational {
    type Output = Rational;
    #[allow(clippy::suspicious_arithmetic_impl)] // a / b = a * (1/b)
    fn div(self, o: Rational) -> Rational {
        self * o.recip()
    }
}

impl std::ops::Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        Rational {
            num: -self.num,
            den: self.den,
        }
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, o: &Rational) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for Rational {
    fn cmp(&self, o: &Rational) -> Ordering {
        (self.num as i128 * o.den as i128).cmp(&(o.num as i128 * self.den as i128))
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Rational {
        Rational::int(n)
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Rational as Q;

    #[test]
    fn arithmetic_is_exact_and_reduced() {
        assert_eq!(Q::new(1, 2) + Q::new(1, 3), Q::new(5, 6));
        assert_eq!(Q::new(2, -4), Q::new(-1, 2));
        assert_eq!(Q::new(3, 4) * Q::new(4, 3), Q::ONE);
        assert_eq!(Q::new(2, 3).powi(-2), Q::new(9, 4));
        assert!(Q::new(-1, 3) < Q::new(-1, 4));
    }
}
