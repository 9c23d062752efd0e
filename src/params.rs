//! The physical and numerical parameters of a problem: dimension `d`, coefficient of
//! restitution `alpha`, truncation order `N`.
//!
//! `d` and `alpha` are held as exact rationals. A decimal typed on the command line (`0.37`)
//! is the rational it spells (`37/100`), not the nearest binary float, so that the linear
//! scheme can be solved exactly and an alpha grid `0:0.01:1` hits `1` exactly.

use crate::error::ParameterError;

/// Results of the parameter layer: a wrong parameter is a [`ParameterError`].
type Result<T> = std::result::Result<T, ParameterError>;
use dashu::integer::IBig;
use dashu::rational::RBig;
use std::fmt;
use std::str::FromStr;

/// Longest number text accepted (characters).
pub const MAX_NUMBER_LENGTH: usize = 200;
/// Largest decimal exponent accepted, `|e| <= 400`.
pub const MAX_EXPONENT: i64 = 400;
/// Largest dimension: `Γ(d/2)` and `Omega_d` stay finite in `f64` well beyond it.
pub const MAX_DIMENSION: u32 = 300;
/// Most alphas in one list or range.
pub const MAX_ALPHAS: usize = 1_000_000;

/// The refusal of a list or range longer than [`MAX_ALPHAS`].
fn too_many_alphas() -> ParameterError {
    ParameterError::new(
        "alpha",
        format!("more than {MAX_ALPHAS} alphas (a list or a range has at most that many)"),
    )
}

/// Largest truncation order (N = 36 takes about a minute and 1 GB here; the cost grows as
/// `N^6`).
pub const MAX_ORDER: usize = 40;

/// Parse an exact rational from a decimal (`-1.25e-3`, `0.5`, `3`) or a fraction (`7/10`).
///
/// Returns `None` for anything else (including `nan`, `inf`, empty strings, texts longer than
/// [`MAX_NUMBER_LENGTH`] and exponents beyond [`MAX_EXPONENT`]).
pub fn parse_rational(text: &str) -> Option<RBig> {
    let s = text.trim();
    if let Some((num, den)) = s.split_once('/') {
        let num = IBig::from_str(num.trim()).ok()?;
        let den = IBig::from_str(den.trim()).ok()?;
        if den == IBig::ZERO {
            return None;
        }
        return Some(RBig::from_parts_signed(num, den));
    }
    if s.len() > MAX_NUMBER_LENGTH {
        return None;
    }
    let (mantissa, exponent) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], i64::from_str(&s[i + 1..]).ok()?),
        None => (s, 0),
    };
    // a decimal exponent beyond this would build a gigantic integer (and no physical input
    // needs it)
    if exponent.abs() > MAX_EXPONENT {
        return None;
    }
    let (negative, digits) = match mantissa.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, mantissa.strip_prefix('+').unwrap_or(mantissa)),
    };
    let (int_part, frac_part) = digits.split_once('.').unwrap_or((digits, ""));
    if int_part.is_empty() && frac_part.is_empty() {
        return None;
    }
    if !int_part
        .bytes()
        .chain(frac_part.bytes())
        .all(|b| b.is_ascii_digit())
    {
        return None;
    }
    let all_digits = format!("{int_part}{frac_part}");
    let mut value = RBig::from(IBig::from_str(&all_digits).ok()?);
    let scale = exponent - frac_part.len() as i64;
    let ten_power = RBig::from(IBig::from(10).pow(scale.unsigned_abs() as usize));
    if scale >= 0 {
        value *= ten_power;
    } else {
        value /= ten_power;
    }
    Some(if negative { -value } else { value })
}

/// Nearest `f64` of an exact rational (correctly rounded).
pub fn to_f64(x: &RBig) -> f64 {
    x.to_f64().value()
}

/// `x` in its shortest form that reads back as the same `f64`, in scientific notation where
/// its exponent is below -4 or at least 16 (as Python's `repr`): `0.5`, `1e-300`, not the
/// 302-digit fixed-point decimal of `1e-300`.
pub fn shortest(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A refused value as its message shows it: its `f64` where that is the value exactly, else the
/// exact fraction (an alpha just above 1 is not "1").
fn shown(x: &RBig) -> String {
    let nearest = to_f64(x);
    match RBig::try_from(nearest) {
        Ok(exact) if &exact == x => shortest(nearest),
        _ => x.to_string(),
    }
}

/// Spatial dimension `d >= 1` (any rational; physics cares about 2 and 3).
#[derive(Clone, Debug, PartialEq)]
pub struct Dimension(RBig);

impl Dimension {
    /// A dimension, checked to be `>= 1`.
    pub fn new(d: RBig) -> Result<Self> {
        if d < RBig::ONE || d > RBig::from(MAX_DIMENSION) {
            return Err(ParameterError::new(
                "dim",
                format!(
                    "the dimension must lie in [1, {MAX_DIMENSION}], got {}",
                    shown(&d)
                ),
            ));
        }
        Ok(Dimension(d))
    }

    /// An integer dimension.
    pub fn integer(d: u32) -> Result<Self> {
        Self::new(RBig::from(d))
    }

    /// Parse `2`, `3`, `2.5`, `5/2`.
    pub fn parse(text: &str) -> Result<Self> {
        let d = parse_rational(text).ok_or_else(|| {
            ParameterError::new(
                "dim",
                format!("'{text}' is not a number (expected e.g. 2, 3, 2.5)"),
            )
        })?;
        Self::new(d)
    }

    /// The exact value.
    pub fn value(&self) -> &RBig {
        &self.0
    }

    /// The value as `f64`.
    pub fn to_f64(&self) -> f64 {
        to_f64(&self.0)
    }
}

impl fmt::Display for Dimension {
    /// The nearest `f64`, [`shortest`].
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&shortest(self.to_f64()))
    }
}

/// Coefficient of normal restitution `alpha` in `[0, 1]`, exact.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Restitution(RBig);

impl Restitution {
    /// An alpha, checked to lie in `[0, 1]`.
    pub fn new(alpha: RBig) -> Result<Self> {
        if alpha < RBig::ZERO || alpha > RBig::ONE {
            return Err(ParameterError::new(
                "alpha",
                format!("alpha must lie in [0, 1], got {}", shown(&alpha)),
            ));
        }
        Ok(Restitution(alpha))
    }

    /// An alpha from a float (every finite `f64` is an exact binary rational).
    pub fn from_f64(alpha: f64) -> Result<Self> {
        let exact = RBig::try_from(alpha).map_err(|_| {
            ParameterError::new("alpha", format!("alpha must be a number, got {alpha}"))
        })?;
        Self::new(exact)
    }

    /// Parse one value: a decimal or a fraction.
    pub fn parse(text: &str) -> Result<Self> {
        let a = parse_rational(text).ok_or_else(|| {
            ParameterError::new("alpha", format!("'{text}' is not a number in [0, 1]"))
        })?;
        Self::new(a)
    }

    /// Parse a list: comma-separated values (`0,0.5,0.9`) or a range `start:step:stop`
    /// (`0:0.05:1`, stop included when the step lands on it exactly).
    pub fn parse_list(text: &str) -> Result<Vec<Self>> {
        let parts: Vec<&str> = text.split(':').collect();
        match parts.len() {
            1 => {
                // counted before any value is parsed
                if text.bytes().filter(|&b| b == b',').count() >= MAX_ALPHAS {
                    return Err(too_many_alphas());
                }
                text.split(',').map(Self::parse).collect()
            }
            3 => {
                let start = Self::parse(parts[0])?.0;
                let stop = Self::parse(parts[2])?.0;
                let step = parse_rational(parts[1]).ok_or_else(|| {
                    ParameterError::new(
                        "alpha",
                        format!("range step '{}' is not a number", parts[1]),
                    )
                })?;
                if step <= RBig::ZERO {
                    return Err(ParameterError::new("alpha", "range step must be positive"));
                }
                if start > stop {
                    return Err(ParameterError::new(
                        "alpha",
                        "range start must not exceed stop",
                    ));
                }
                // counted before any point is made: floor((stop - start) / step) + 1 points
                let intervals = ((&stop - &start) / &step).floor();
                if intervals >= IBig::from(MAX_ALPHAS) {
                    return Err(too_many_alphas());
                }
                let count = usize::try_from(&intervals).map_err(|_| too_many_alphas())? + 1;
                Ok((0..count)
                    .map(|k| Restitution(&start + &step * RBig::from(k)))
                    .collect())
            }
            _ => Err(ParameterError::new(
                "alpha",
                format!("'{text}' is neither a comma list nor start:step:stop"),
            )),
        }
    }

    /// The exact value.
    pub fn value(&self) -> &RBig {
        &self.0
    }

    /// The value as `f64`.
    pub fn to_f64(&self) -> f64 {
        to_f64(&self.0)
    }

    /// `alpha = 1` (elastic).
    pub fn elastic() -> Self {
        Restitution(RBig::ONE)
    }
}

impl fmt::Display for Restitution {
    /// The nearest `f64`, [`shortest`]; an alpha below the `f64`'s normal range (`1e-400`,
    /// whose nearest `f64` is 0) by 17 significant digits of its exact value.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.to_f64();
        if self.0 != RBig::ZERO && !x.is_normal() {
            use dashu::float::round::mode::HalfEven;
            let decimal = self.0.to_float::<HalfEven, 10>(17).value();
            return write!(f, "{decimal:e}");
        }
        f.write_str(&shortest(x))
    }
}

/// Truncation of the Sonine series: `a_p = 0` for `p > order`; unknowns `a_2 .. a_order`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Truncation {
    order: usize,
}

impl Truncation {
    /// A truncation, checked to be `>= 2` (there is no unknown below `a_2`).
    pub fn new(order: usize) -> Result<Self> {
        if !(2..=MAX_ORDER).contains(&order) {
            return Err(ParameterError::new(
                "order",
                format!(
                    "the truncation order must lie in 2..={MAX_ORDER} (a_2 is the first unknown), got {order}"
                ),
            ));
        }
        Ok(Truncation { order })
    }

    /// The highest Sonine coefficient kept, `N`, in `2..=`[`MAX_ORDER`].
    pub fn order(&self) -> usize {
        self.order
    }

    /// Number of unknowns `a_2 .. a_N`, equal to the number of equations `p = 4, 6, .., 2N`.
    pub fn unknowns(&self) -> usize {
        self.order - 1
    }
}

impl TryFrom<u32> for Dimension {
    type Error = ParameterError;
    /// A whole dimension ([`Dimension::integer`]).
    fn try_from(d: u32) -> Result<Self> {
        Dimension::integer(d)
    }
}

impl std::str::FromStr for Dimension {
    type Err = ParameterError;
    /// `3`, `2`, `5/2`, ... ([`Dimension::parse`]).
    fn from_str(text: &str) -> Result<Self> {
        Dimension::parse(text)
    }
}

impl TryFrom<&str> for Dimension {
    type Error = ParameterError;
    fn try_from(text: &str) -> Result<Self> {
        Dimension::parse(text)
    }
}

impl TryFrom<f64> for Restitution {
    type Error = ParameterError;
    /// The exact binary value of the `f64` ([`Restitution::from_f64`]; `0.5` is 1/2, but `0.3`
    /// is the double nearest 3/10 — pass `"0.3"` for the decimal).
    fn try_from(alpha: f64) -> Result<Self> {
        Restitution::from_f64(alpha)
    }
}

impl std::str::FromStr for Restitution {
    type Err = ParameterError;
    /// A decimal or a fraction in `[0, 1]` ([`Restitution::parse`]).
    fn from_str(text: &str) -> Result<Self> {
        Restitution::parse(text)
    }
}

impl TryFrom<&str> for Restitution {
    type Error = ParameterError;
    fn try_from(text: &str) -> Result<Self> {
        Restitution::parse(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        assert_eq!(
            parse_rational("0.37").unwrap(),
            RBig::from_parts(37.into(), 100u8.into())
        );
        assert_eq!(
            parse_rational("-1.5e-1").unwrap(),
            RBig::from_parts((-3).into(), 20u8.into())
        );
        assert_eq!(
            parse_rational("7/10").unwrap(),
            RBig::from_parts(7.into(), 10u8.into())
        );
        assert_eq!(parse_rational("2").unwrap(), RBig::from(2));
        assert!(parse_rational("nan").is_none());
        assert!(parse_rational("").is_none());
        assert!(parse_rational("1/0").is_none());
    }

    /// A refused value is shown as what it is: an `f64` where it is one, else exactly (not
    /// rounded into the range it lies outside of).
    #[test]
    fn refused_values_are_shown_exactly() {
        let message = |r: Result<Restitution>| r.unwrap_err().to_string();
        assert!(message(Restitution::parse("1.5")).ends_with("got 1.5"));
        assert!(
            message(Restitution::parse("1.00000000000000000001"))
                .ends_with("got 100000000000000000001/100000000000000000000")
        );
        assert!(
            message(Restitution::parse("-1e-30"))
                .ends_with("got -1/1000000000000000000000000000000")
        );
        let dim = Dimension::parse("0.99999999999999999999")
            .unwrap_err()
            .to_string();
        assert!(
            dim.ends_with("got 99999999999999999999/100000000000000000000"),
            "{dim}"
        );
    }

    /// Printed in the shortest form that reads back (the CSV's alpha column): `1e-300` was a
    /// 302-character decimal.
    #[test]
    fn values_print_in_their_shortest_form() {
        let shown = |t: &str| Restitution::parse(t).unwrap().to_string();
        assert_eq!(shown("1e-300"), "1e-300");
        assert_eq!(shown("0.5"), "0.5");
        assert_eq!(shown("1"), "1");
        assert_eq!(shown("0"), "0");
        assert_eq!(shown("0.0001"), "0.0001");
        assert_eq!(shown("0.00001"), "1e-5");
        assert_eq!(shown("0.999999999999"), "0.999999999999");
        assert_eq!(shown("1/3"), "0.3333333333333333");
        // below the f64's range: not "0"
        assert_eq!(shown("1e-400"), "1e-400");
        assert_eq!(shown("3e-320"), "3e-320");
        assert_eq!(shown("1e-330").len(), "1e-330".len());
        for t in ["1e-300", "0.00001", "1/3", "0.1"] {
            let x = Restitution::parse(t).unwrap().to_f64();
            assert_eq!(shown(t).parse::<f64>().unwrap(), x, "{t} reads back");
        }
        assert_eq!(Dimension::parse("5/2").unwrap().to_string(), "2.5");
    }

    #[test]
    fn ranges_include_stop() {
        let grid = Restitution::parse_list("0:0.01:1").unwrap();
        assert_eq!(grid.len(), 101);
        assert_eq!(grid[100], Restitution::elastic());
        assert!(Restitution::parse_list("0,1.5").is_err());
        assert!(Restitution::parse_list("0:0:1").is_err());
        // the stop is kept only where a point lands on it
        assert_eq!(Restitution::parse_list("0:0.3:1").unwrap().len(), 4);
        assert_eq!(Restitution::parse_list("0.5:1:0.5").unwrap().len(), 1);
    }

    /// A list and a range have the same cap and message: exactly [`MAX_ALPHAS`] points are
    /// accepted, one more is refused (a range is counted before its points are made: the
    /// range `0:1e-300:1` took 1.25 s and 243 MB to be refused).
    #[test]
    fn lists_and_ranges_share_one_cap() {
        let err = Restitution::parse_list("0:1e-300:1").unwrap_err();
        assert_eq!(err.parameter, "alpha");
        assert!(err.message.starts_with("more than 1000000 alphas"), "{err}");
        let grid = Restitution::parse_list("0:0.000001:0.999999").unwrap();
        assert_eq!(grid.len(), MAX_ALPHAS);
        assert!(Restitution::parse_list("0:0.000001:1").is_err());
        let list = vec!["0.5"; MAX_ALPHAS + 1].join(",");
        assert_eq!(
            Restitution::parse_list(&list).unwrap_err().message,
            err.message
        );
    }
}
