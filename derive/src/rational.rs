//! Exact rational constants.

use std::cmp::Ordering;
use std::fmt;

/// An exact rational number `num / den`, always reduced, with `den > 0`.
///
/// Coefficients in Lagrangian mechanics stay small (halves from kinetic energy, integers from
/// differentiation and angle addition), so 128-bit parts with checked arithmetic are ample;
/// an overflow (a polynomial of degree in the hundreds) panics with a message rather than
/// wrapping into a wrong result.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct Rational {
    num: i128,
    den: i128,
}

const OVERFLOW: &str = "rational coefficient overflowed 128 bits";

fn checked(v: Option<i128>) -> i128 {
    v.expect(OVERFLOW)
}

fn gcd(a: i128, b: i128) -> i128 {
    let (mut a, mut b) = (a.unsigned_abs(), b.unsigned_abs());
    // Word-sized division when both fit: 128-bit division is a slow library call.
    if let (Ok(mut x), Ok(mut y)) = (u64::try_from(a), u64::try_from(b)) {
        while y != 0 {
            let t = x % y;
            x = y;
            y = t;
        }
        return x as i128;
    }
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a as i128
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
        Rational {
            num: n as i128,
            den: 1,
        }
    }

    /// `num / den` from 128-bit parts, reduced. Panics if `den == 0`.
    pub fn from_parts(num: i128, den: i128) -> Rational {
        Rational::from_i128(num, den)
    }

    fn from_i128(num: i128, den: i128) -> Rational {
        assert!(den != 0, "rational with zero denominator");
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        Rational { num: n, den: d }
    }

    /// The numerator (sign carrier).
    pub fn numer(self) -> i128 {
        self.num
    }

    /// The denominator, positive.
    pub fn denom(self) -> i128 {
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
        Rational::from_i128(self.den, self.num)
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
        if self.den == 1 && o.den == 1 {
            return Rational {
                num: checked(self.num.checked_add(o.num)),
                den: 1,
            };
        }
        // Over the least common denominator, so sums of like fractions stay small.
        let g = gcd(self.den, o.den);
        let (a, b) = (self.den / g, o.den / g);
        let num = checked(self.num.checked_mul(b))
            .checked_add(checked(o.num.checked_mul(a)))
            .expect(OVERFLOW);
        Rational::from_i128(num, checked(self.den.checked_mul(b)))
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
        if self.den == 1 && o.den == 1 {
            return Rational {
                num: checked(self.num.checked_mul(o.num)),
                den: 1,
            };
        }
        // Cross-reduce first: (a/b)(c/d) = (a/g1)(c/g2) / ((b/g2)(d/g1)).
        let g1 = gcd(self.num, o.den).max(1);
        let g2 = gcd(o.num, self.den).max(1);
        Rational::from_i128(
            checked((self.num / g1).checked_mul(o.num / g2)),
            checked((self.den / g2).checked_mul(o.den / g1)),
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
        match (self.num.checked_mul(o.den), o.num.checked_mul(self.den)) {
            (Some(a), Some(b)) => a.cmp(&b),
            // Beyond 128-bit cross products: by value, then by parts to stay a total order.
            _ => self
                .to_f64()
                .total_cmp(&o.to_f64())
                .then((self.num, self.den).cmp(&(o.num, o.den))),
        }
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
