//! One field of a plain row, read in a single pass ([`lex`]): where it
//! ends, whether it is plainly a number that [`parse_f64`] accepts, its
//! value ([`Field::value`]), and whether its text is exactly the shortest
//! round-trip form ryu writes for that value ([`Field::is_shortest_of`]),
//! so that a writer may copy the text instead of formatting the number.
//!
//! Anything the lexer is not sure of is "not plain" (`None`): the row is
//! then read the line readers' way, which gives the same values and the
//! same messages. Likewise [`Field::is_shortest_of`] answers `false` when
//! it cannot prove the identity cheaply, and the writer formats the number
//! as it always did; what it answers `true` for is exactly ryu's text.

use crate::numbers::parse_f64;

/// The largest decimal exponent a plain field may reach: a plain number
/// lies below `10^MAX_DECADE`, far inside f64's range, so it is finite.
const MAX_DECADE: i64 = 307;

/// Most exponent digits a plain field has (`1e-0400` is plain and reads
/// as 0; longer exponents go to the parser).
const MAX_EXP_DIGITS: u32 = 4;

/// Most significant digits held exactly in a `u64` mantissa.
const MAX_EXACT_DIGITS: u32 = 19;

/// 2^53: integers up to here are exact in f64 (Clinger's fast path).
const TWO_53: u64 = 1 << 53;

/// Powers of ten that are exact in f64: 10^0 ..= 10^22.
const EXACT_POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// 10^0 ..= 10^7 as integers.
const POW10_U64: [u64; 8] = [1, 10, 100, 1_000, 10_000, 100_000, 1_000_000, 10_000_000];

/// Significant digits f64 holds faithfully (DBL_DIG): a decimal of at most
/// this many digits reads as the f64 nearest it, and that f64 rounded to
/// this many digits is the decimal again.
const FAITHFUL_DIGITS: u32 = 15;

/// Significant digits of the longest shortest round-trip form.
const MAX_SHORTEST_DIGITS: u32 = 17;

/// Largest `k` for which the proof forms `x 10^k` exactly (`5^k < 2^63`).
const MAX_PROOF_SCALE: u32 = 27;

/// Largest shift the proof's integers take (they stay below 2^127).
const MAX_PROOF_SHIFT: i64 = 120;

/// `5^k` for `k = 0..=MAX_PROOF_SCALE`.
const POW5: [u64; MAX_PROOF_SCALE as usize + 1] = {
    let mut p = [1u64; MAX_PROOF_SCALE as usize + 1];
    let mut k = 1;
    while k < p.len() {
        p[k] = p[k - 1] * 5;
        k += 1;
    }
    p
};

/// Where ryu switches to the exponent form: it writes `d.ddde..` unless
/// `10^(kk-1) <= |x| < 10^kk` with `MIN_PLAIN_KK <= kk <= MAX_PLAIN_KK`
/// (ryu's `pretty::format64`).
const MIN_PLAIN_KK: i32 = -4;
/// See [`MIN_PLAIN_KK`].
const MAX_PLAIN_KK: i32 = 16;

/// A plain field: `-`? digits (`.` digits)? (`e`|`E` (`+`|`-`)? 1-4
/// digits)?, with at least one mantissa digit and a magnitude below
/// `10^MAX_DECADE`, followed by a separator, a newline or the end.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Field {
    /// Index of the byte after the field (its separator, newline or end).
    pub end: usize,
    negative: bool,
    /// The digits from the first non-zero one, as an integer (exact when
    /// `digits <= MAX_EXACT_DIGITS`); 0 for a zero. Only
    /// [`lex_number`] forms it.
    mantissa: u64,
    /// How many digits `mantissa` spans (from its first non-zero digit).
    digits: u32,
    /// The value is `mantissa * 10^exp10` (when exact).
    exp10: i32,
    /// Digits before the point (or the exponent, or the end).
    int_len: u32,
    /// Zeros at the start of the integer digits.
    int_leading_zeros: u32,
    point: bool,
    /// Digits after the point.
    frac_len: u32,
    /// An exponent is written.
    exp: bool,
    /// The exponent is written as ryu writes one: `e`, `-` only, no leading
    /// zero.
    exp_canonical: bool,
    /// The written exponent's value.
    exp_value: i32,
}

/// Bytes with this in every byte, to work on eight bytes at once.
const LO: u64 = 0x0101_0101_0101_0101;
/// The high bit of every byte.
const HI: u64 = 0x8080_8080_8080_8080;

/// The high bit set in each byte of `w` that is not an ASCII digit. The
/// high bits are cleared before the addition, so no byte carries into the
/// next: the answer is exact for every byte.
#[inline(always)]
fn non_digits(w: u64) -> u64 {
    let x = w ^ (LO * u64::from(b'0'));
    (((x & !HI) + LO * 0x76) | x) & HI
}

/// Eight bytes of `b` from `i`, the first in the lowest byte; `None` past
/// the end.
#[inline(always)]
fn word(b: &[u8], i: usize) -> Option<u64> {
    let s: [u8; 8] = b.get(i..i + 8)?.try_into().ok()?;
    Some(u64::from_le_bytes(s))
}

/// The value of eight ASCII digits in `w` (the first the most significant),
/// with three multiplications (the SWAR method of Lemire's fast_float).
#[inline(always)]
fn eight_digits(w: u64) -> u64 {
    eight_values(w.wrapping_sub(LO * u64::from(b'0')))
}

/// [`eight_digits`] of eight digit values (0 to 9 each, not ASCII).
#[inline(always)]
fn eight_values(mut v: u64) -> u64 {
    const MASK: u64 = 0x0000_00FF_0000_00FF;
    const MUL1: u64 = 0x000F_4240_0000_0064;
    const MUL2: u64 = 0x0000_2710_0000_0001;
    v = v.wrapping_mul(10).wrapping_add(v >> 8);
    let v1 = (v & MASK).wrapping_mul(MUL1);
    let v2 = ((v >> 16) & MASK).wrapping_mul(MUL2);
    u64::from(v1.wrapping_add(v2).wrapping_shr(32) as u32)
}

/// How many ASCII digits `b` holds from `i` on, eight bytes at a time.
#[inline(always)]
fn digits_at(b: &[u8], i: usize) -> usize {
    let mut n = 0;
    while let Some(w) = word(b, i + n) {
        let stop = non_digits(w);
        if stop != 0 {
            return n + (stop.trailing_zeros() / 8) as usize;
        }
        n += 8;
    }
    while b.get(i + n).is_some_and(u8::is_ascii_digit) {
        n += 1;
    }
    n
}

/// Reads the field of `b` that starts at `start`, up to a comma, a newline
/// (or, with `blank_sep`, a blank) or the end, and forms its value's
/// digits (see [`Field::value`]). `None` if it is not plain.
#[inline]
pub(crate) fn lex_number(b: &[u8], start: usize, blank_sep: bool) -> Option<Field> {
    lex::<true>(b, start, blank_sep)
}

/// [`lex_number`] for a field that is only checked to be a number.
#[inline]
pub(crate) fn lex_skip(b: &[u8], start: usize, blank_sep: bool) -> Option<Field> {
    lex::<false>(b, start, blank_sep)
}

/// See [`lex_number`]; `VALUE`: form the mantissa.
#[inline(always)]
fn lex<const VALUE: bool>(b: &[u8], start: usize, blank_sep: bool) -> Option<Field> {
    let mut f = Field::default();
    let mut i = start;
    if b.get(i) == Some(&b'-') {
        f.negative = true;
        i += 1;
    }
    let n = digits_at(b, i);
    f.int_len = n as u32;
    if VALUE {
        f.digits_of(b, i, i + n, true);
    }
    i += n;
    let mut c = b.get(i).copied().unwrap_or(b'\n');
    if c == b'.' {
        f.point = true;
        i += 1;
        let n = digits_at(b, i);
        f.frac_len = n as u32;
        if VALUE {
            f.digits_of(b, i, i + n, false);
        }
        i += n;
        c = b.get(i).copied().unwrap_or(b'\n');
    }
    if f.int_len + f.frac_len == 0 {
        return None;
    }
    if c == b'e' || c == b'E' {
        f.exp = true;
        f.exp_canonical = c == b'e';
        i += 1;
        let mut negative = false;
        match b.get(i) {
            Some(b'-') => {
                negative = true;
                i += 1;
            }
            Some(b'+') => {
                f.exp_canonical = false;
                i += 1;
            }
            _ => {}
        }
        let first = i;
        let mut e: i32 = 0;
        while let Some(d) = b.get(i).map(|c| c.wrapping_sub(b'0')).filter(|&d| d <= 9) {
            if i - first == MAX_EXP_DIGITS as usize {
                return None;
            }
            e = e * 10 + i32::from(d);
            i += 1;
        }
        if i == first {
            return None;
        }
        if b.get(first) == Some(&b'0') {
            f.exp_canonical = false;
        }
        f.exp_value = if negative { -e } else { e };
        c = b.get(i).copied().unwrap_or(b'\n');
    }
    if !(c == b',' || c == b'\n' || (blank_sep && c == b' ')) {
        return None;
    }
    // Below 10^(integer digits + exponent): finite while that is small.
    if i64::from(f.int_len) + i64::from(f.exp_value) > MAX_DECADE {
        return None;
    }
    f.end = i;
    // The exponent of the last digit (all of them in the mantissa when it
    // is exact).
    f.exp10 = f.exp_value - f.frac_len as i32;
    Some(f)
}

impl Field {
    /// Adds the digits `b[from..to]` to the mantissa; leading zeros (before
    /// any non-zero digit) are skipped, and counted if `int`.
    #[inline(always)]
    fn digits_of(&mut self, b: &[u8], mut from: usize, to: usize, int: bool) {
        if self.digits == 0 {
            let zeros = b
                .get(from..to)
                .map_or(0, |d| d.iter().take_while(|&&c| c == b'0').count());
            if int {
                self.int_leading_zeros = zeros as u32;
            }
            from += zeros;
        }
        let n = to - from;
        self.digits += n as u32;
        if self.digits > MAX_EXACT_DIGITS {
            return;
        }
        let mut m = self.mantissa;
        while let Some(w) = word(b, from).filter(|_| from + 8 <= to) {
            m = m * 100_000_000 + eight_digits(w);
            from += 8;
        }
        let rest = to - from;
        match word(b, from) {
            // The last 1 to 7 digits with one load: their values moved to
            // the top of the word, zeros (leading zeros of the value)
            // below them.
            Some(w) if rest > 0 => {
                let v = w.wrapping_sub(LO * u64::from(b'0')) << (8 * (8 - rest));
                m = m * POW10_U64[rest] + eight_values(v);
            }
            _ => {
                for &c in b.get(from..to).unwrap_or_default() {
                    m = m * 10 + u64::from(c - b'0');
                }
            }
        }
        self.mantissa = m;
    }
}

impl Field {
    /// True if the mantissa holds every significant digit exactly.
    #[inline]
    fn exact(&self) -> bool {
        self.digits <= MAX_EXACT_DIGITS
    }

    /// The number the field spells, which is its `token` (the field's
    /// bytes): exactly what [`parse_f64`] gives for it, the f64 nearest
    /// the decimal (ties to even). Formed from the mantissa when that is
    /// cheap and provably right ([`decimal_to_f64`]); the parser otherwise.
    #[inline]
    pub fn value(&self, token: &[u8]) -> Option<f64> {
        if self.exact() {
            if let Some(v) = decimal_to_f64(self.mantissa, self.exp10) {
                return Some(if self.negative { -v } else { v });
            }
        }
        parse_f64(std::str::from_utf8(token).ok()?).ok()
    }

    /// [`Field::value`] and [`Field::is_shortest_of`] that value, together:
    /// for a mantissa past 2^53 the check that formed the value has found
    /// the distance the proof needs.
    #[inline]
    pub fn value_and_shortest(&self, token: &[u8]) -> Option<(f64, bool)> {
        if !self.exact() || self.mantissa == 0 {
            let x = self.value(token)?;
            return Some((x, self.is_shortest_of(x)));
        }
        let Some((y, distance)) = decimal_to_f64_checked(self.mantissa, self.exp10) else {
            let x = self.value(token)?;
            return Some((x, self.is_shortest_of(x)));
        };
        let x = if self.negative { -y } else { y };
        let shortest = match distance {
            // No trailing zero (S is the mantissa, at the same scale) and
            // the 16 or 17 digits that need step 3.
            Some(d) if !self.mantissa.is_multiple_of(10) && self.digits <= MAX_SHORTEST_DIGITS => {
                let n = self.digits;
                let kk = n as i32 + self.exp10;
                self.ryu_layout(n, self.exp10, kk) && y.is_normal() && ryu_writes(d, self.mantissa)
            }
            _ => self.is_shortest_of(x),
        };
        Some((x, shortest))
    }

    /// True if the field's text is exactly the shortest round-trip form
    /// ryu writes for `x`, the field's value ([`crate::numbers::fmt_f64`]).
    /// False when it is not, or when that cannot be shown cheaply.
    ///
    /// The proof, for a field whose significant digits are the integer `S`
    /// of `n` digits (trailing zeros dropped) at scale `10^e`:
    ///
    /// 1. the text is laid out as ryu lays out `S` at that scale: `-` only
    ///    as a sign, no leading zeros, a point always (`.0` after a whole
    ///    number), the exponent form only outside `1e-5 <= |x| < 1e16`,
    ///    no trailing zeros, the exponent as `e`, `-`, digits;
    /// 2. if `n <= 15`, that is all: ryu's shortest form of `x` has at most
    ///    `n` digits (the text is one such), and two decimals of at most 15
    ///    digits that read as the same normal f64 are the same number
    ///    (rounding that f64 to 15 digits gives either back);
    /// 3. else (16 or 17 digits, `0 <= k = -e <= 27`), with integers only:
    ///    `x = M 2^E` exactly, so `x 10^k = M 5^k 2^(E+k)`; `D`, the
    ///    integer nearest it, must be `S`, closer than half a unit (no
    ///    tie), strictly inside `x`'s rounding interval (half an ulp either
    ///    side; a quarter below a power of two), and no multiple of ten
    ///    units may lie in that interval, closed. Then no shorter decimal
    ///    reads as `x` and `D` is the closest of its length: ryu writes it,
    ///    whichever way it treats the interval's ends.
    #[inline]
    pub fn is_shortest_of(&self, x: f64) -> bool {
        if !self.exact() {
            return false;
        }
        if self.mantissa == 0 {
            // ryu writes a zero as `0.0`.
            return self.int_len == 1 && self.point && self.frac_len == 1 && !self.exp;
        }
        // S: the mantissa without its trailing zeros.
        let (mut digits, mut tz) = (self.mantissa, 0u32);
        while digits.is_multiple_of(10) {
            digits /= 10;
            tz += 1;
        }
        let n = self.digits - tz;
        let e = self.exp10 + tz as i32;
        let kk = n as i32 + e;
        if !self.ryu_layout(n, e, kk) {
            return false;
        }
        let ax = x.abs();
        if !ax.is_normal() {
            return false;
        }
        if n <= FAITHFUL_DIGITS {
            return true;
        }
        if n > MAX_SHORTEST_DIGITS {
            return false;
        }
        nearest_is(ax, digits, e)
    }

    /// Step 1 of [`Field::is_shortest_of`]: the text is ryu's layout of `n`
    /// significant digits whose last is at `10^e`, `10^(kk-1) <= |x| <
    /// 10^kk`.
    #[inline]
    fn ryu_layout(&self, n: u32, e: i32, kk: i32) -> bool {
        let plain_range = (MIN_PLAIN_KK..=MAX_PLAIN_KK).contains(&kk);
        if self.exp {
            // d.ddde-X or de-X: one non-zero digit before the point, the
            // rest after it, none of them a trailing zero.
            !plain_range
                && self.exp_canonical
                && self.int_len == 1
                && self.int_leading_zeros == 0
                && self.point == (n > 1)
                && self.frac_len == n - 1
                && self.exp_value == kk - 1
        } else if !self.point || !plain_range {
            false
        } else if kk > 0 {
            // ddd.ddd, or ddd000.0 for a whole number.
            let frac = if e >= 0 { 1 } else { e.unsigned_abs() };
            self.int_leading_zeros == 0 && self.int_len == kk as u32 && self.frac_len == frac
        } else {
            // 0.000ddd: the one zero before the point, -kk after it.
            self.int_len == 1
                && self.int_leading_zeros == 1
                && self.frac_len == kk.unsigned_abs() + n
        }
    }
}

/// The f64 nearest `m 10^e` (ties to even), when it can be formed
/// cheaply and shown right; `None` sends the caller to the parser.
///
/// * `m` = 0: zero.
/// * `m <= 2^53` and `|e| <= 22`: Clinger's fast path, `m` times or over
///   the exact `10^|e|`, one correctly rounded operation.
/// * `m > 2^53` (17 to 19 digits) and `-22 <= e < 0`: the candidate `y =
///   m / 10^k` (two roundings, so within about an ulp of the answer) is
///   checked with integers and moved an ulp at a time until it is the f64
///   nearest `m / 10^k`: with `y = My 2^Ey`, both sides scaled by
///   `2^sh`, `sh = 2 - Ey - k`, the distance `m 2^sh - 4 My 5^k` must be
///   below half an ulp, `2 5^k` (below a power of two, `5^k` on the lower
///   side); exactly half an ulp goes to the even mantissa.
#[inline]
fn decimal_to_f64(m: u64, e: i32) -> Option<f64> {
    decimal_to_f64_checked(m, e).map(|(y, _)| y)
}

/// How far the decimal `S 10^-k` lies from `x`, in the units of the proof
/// of [`Field::is_shortest_of`] (see [`nearest_is`]): `delta = V - S U`
/// with `V = 4 M 5^k` (`x = M 2^E`) and `U = 2^sh`, `sh = 2 - E - k`.
#[derive(Debug, Clone, Copy)]
struct Distance {
    delta: i128,
    sh: i64,
    p5: i128,
    /// `x` is a power of two (its interval is narrower below).
    power_of_two: bool,
}

/// [`decimal_to_f64`], and for a mantissa past 2^53 the [`Distance`] of
/// `m 10^e` from the answer that its check found on the way.
#[inline]
fn decimal_to_f64_checked(m: u64, e: i32) -> Option<(f64, Option<Distance>)> {
    if m == 0 {
        return Some((0.0, None));
    }
    let k = usize::try_from(-i64::from(e)).ok();
    if m <= TWO_53 {
        let x = m as f64;
        let v = match k {
            Some(k) => EXACT_POW10.get(k).map(|&p| x / p),
            None => EXACT_POW10.get(usize::try_from(e).ok()?).map(|&p| x * p),
        };
        return v.map(|v| (v, None));
    }
    let k = k.filter(|&k| (1..EXACT_POW10.len()).contains(&k))?;
    let mut y = m as f64 / EXACT_POW10[k];
    let p5 = i128::from(POW5[k]);
    // At most two steps from two roundings; a third settles a tie.
    for _ in 0..4 {
        let bits = y.to_bits();
        let biased = (bits >> 52) as i64;
        if !(1..0x7ff).contains(&biased) {
            return None;
        }
        let fraction = bits & ((1 << 52) - 1);
        let my = i128::from(fraction | (1 << 52));
        let sh = 2 - (biased - 1075) - k as i64;
        if !(0..=63).contains(&sh) {
            return None;
        }
        let diff = (i128::from(m) << sh) - 4 * my * p5;
        let above = 2 * p5;
        let below = if fraction == 0 { p5 } else { above };
        // Exactly halfway to a neighbour, the even mantissa wins.
        let odd = my & 1 == 1;
        if diff > above || (diff == above && odd) {
            y = f64::from_bits(bits + 1);
        } else if -diff > below || (-diff == below && odd) {
            y = f64::from_bits(bits - 1);
        } else {
            let d = Distance {
                delta: -diff,
                sh,
                p5,
                power_of_two: fraction == 0,
            };
            return Some((y, Some(d)));
        }
    }
    None
}

/// Step 3 of [`Field::is_shortest_of`] for `x > 0` normal: the decimal
/// nearest `x` at scale `10^e` is `s`, and it is ryu's shortest form.
#[inline]
fn nearest_is(x: f64, s: u64, e: i32) -> bool {
    let Some(k) = u32::try_from(-i64::from(e))
        .ok()
        .filter(|&k| k <= MAX_PROOF_SCALE)
    else {
        return false;
    };
    let bits = x.to_bits();
    let biased = (bits >> 52) as i64;
    let fraction = bits & ((1 << 52) - 1);
    // Below 2^-1021 the spacing below a power of two is not half the
    // spacing above; such values never reach here with k <= 27 anyway.
    if biased < 2 {
        return false;
    }
    let m = u128::from(fraction | (1 << 52));
    let exp2 = biased - 1075;
    // Everything in units of 2^(E + k - 2) / 5^k... that is: V = 4 M 5^k
    // is x 10^k scaled by 2^sh, one decimal unit is U = 2^sh, and half an
    // ulp is 2 * 5^k.
    let sh = 2 - exp2 - i64::from(k);
    if !(1..=MAX_PROOF_SHIFT).contains(&sh) {
        return false;
    }
    let p5 = u128::from(POW5[k as usize]);
    let v = 4 * m * p5;
    // S must be the integer nearest V / U (checked below); first that it
    // is one of the two next to it, so that S U cannot overflow.
    let d = v >> sh;
    let s = u128::from(s);
    if s != d && s != d + 1 {
        return false;
    }
    let delta = v as i128 - (s << sh) as i128;
    ryu_writes(
        Distance {
            delta,
            sh,
            p5: p5 as i128,
            power_of_two: fraction == 0,
        },
        s as u64,
    )
}

/// Step 3's conditions on the distance of `S` from `x` ([`Distance`]): `S`
/// is the integer nearest `V / U` (closer than half a unit: no tie), it
/// lies strictly inside `x`'s rounding interval `(V - below, V + above)`,
/// and the multiples of ten units next to it, `(S - r10) U` and `(S - r10
/// + 10) U`, lie strictly outside `[V - below, V + above]`.
#[inline]
fn ryu_writes(d: Distance, s: u64) -> bool {
    let unit = 1i128 << d.sh;
    let above = 2 * d.p5;
    let below = if d.power_of_two { d.p5 } else { above };
    let r10 = i128::from(s % 10);
    let delta = d.delta;
    2 * delta.abs() < unit
        && delta < below
        && -delta < above
        && delta - below + r10 * unit > 0
        && (10 - r10) * unit - delta - above > 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numbers::fmt_f64;
    use crate::testing::finite;
    use proptest::prelude::*;

    /// `t` read as one plain field, if it is one.
    fn field(t: &str) -> Option<Field> {
        let f = lex_number(t.as_bytes(), 0, false).filter(|f| f.end == t.len());
        // The check alone accepts the same fields.
        let g = lex_skip(t.as_bytes(), 0, false).filter(|f| f.end == t.len());
        assert_eq!(f.is_some(), g.is_some(), "{t}");
        f
    }

    fn is_plain_number(t: &str) -> bool {
        field(t).is_some()
    }

    #[test]
    fn plain_numbers() {
        for t in [
            "0",
            "-0.0",
            "1.",
            ".5",
            "-.5",
            "12.5e-3",
            "1E5",
            "1e+05",
            "1e-0400",
            "0.5e306",
            "1234567890123456789",
            "123456789012345678901234567890",
            "5e-324",
            "1e306",
            "007",
        ] {
            assert!(is_plain_number(t), "{t}");
            assert!(parse_f64(t).is_ok(), "{t}");
        }
        for t in [
            "", "-", ".", "e5", "1e", "1e+", "+1", "1D3", "1e00001", "1..2", "1.2.3", "--1",
            "1e308", "10e307", "inf", "nan", " 1", "1 ", "1\r", "1-", "1e-", "-e1", ".e1",
        ] {
            assert!(!is_plain_number(t), "{t}");
        }
        // The separators that end a field.
        let end = |b: &[u8], at, blank| lex_number(b, at, blank).map(|f| f.end);
        assert_eq!(end(b"1.5,2", 0, false), Some(3));
        assert_eq!(end(b"1.5\n", 0, false), Some(3));
        assert_eq!(end(b"1.5 2", 0, false), None);
        assert_eq!(end(b"1.5 2", 0, true), Some(3));
        assert_eq!(end(b"x,-2e1,", 2, false), Some(6));
        assert_eq!(end(b"123456789.123456789,", 0, false), Some(19));
        // Eight digits at a time, and the digits' values.
        for t in [
            "12345678",
            "1234567812345678.5",
            "0.000123456789012",
            "98765432.1",
        ] {
            let f = field(t).unwrap();
            assert_eq!(f.value(t.as_bytes()), parse_f64(t).ok(), "{t}");
        }
    }

    /// The field `t`'s value is the parser's, bit for bit.
    fn value_is_the_parsers(t: &str) {
        let f = field(t).unwrap();
        let want = parse_f64(t).unwrap();
        assert_eq!(
            f.value(t.as_bytes()).map(f64::to_bits),
            Some(want.to_bits()),
            "{t}"
        );
    }

    #[test]
    fn values_are_the_parsers() {
        for t in [
            "0",
            "-0",
            "-0.0",
            "0.1",
            "1.",
            ".5",
            "-.5",
            "12.5e-3",
            "1E5",
            "1e+05",
            "1e-0400",
            "0.5e306",
            "9007199254740993",
            "1234567890123456789",
            "123456789012345678901234567890",
            "0.30000000000000004",
            "5e-324",
            "2.2250738585072014e-308",
            "1e22",
            "1e23",
            "4.35e-23",
            "0.000000000000000000000000001",
        ] {
            value_is_the_parsers(t);
        }
    }

    /// Whether the proof calls `t` the shortest form of the number it
    /// spells; `None` if `t` is no plain field.
    fn proved(t: &str) -> Option<bool> {
        let f = field(t)?;
        let x = f.value(t.as_bytes())?;
        let kept = f.is_shortest_of(x);
        // The combined path gives the same value and the same answer.
        let (y, both) = f.value_and_shortest(t.as_bytes())?;
        assert_eq!((y.to_bits(), both), (x.to_bits(), kept), "{t}");
        Some(kept)
    }

    /// The proof's one promise: what it calls the shortest form is what
    /// ryu writes for the number.
    fn promise(t: &str) -> bool {
        let kept = proved(t) == Some(true);
        if kept {
            let x = parse_f64(t).unwrap();
            assert_eq!(fmt_f64(x), t, "kept {t:?}, but ryu writes {}", fmt_f64(x));
        }
        kept
    }

    #[test]
    fn the_shortest_form_is_recognised() {
        for t in [
            "0.0",
            "-0.0",
            "1.0",
            "0.001",
            "0.00001",
            "1e-7",
            "-2.5e-6",
            "43.548293569516154",
            "-14512.616445854723",
            "0.00999",
            "1234.0",
            "12340000000.0",
            "9007199254740994.0",
            "0.1",
            "0.30000000000000004",
            "1.7976931348623157e308",
            "386.089",
            "1e16",
            "1.5e-6",
            "0.000015",
        ] {
            let x = parse_f64(t).unwrap();
            assert_eq!(fmt_f64(x), t, "the list holds shortest forms");
            // Beyond 1e307 no field is plain (the parser reads it); 15
            // digits or fewer are proved at any scale.
            let want = (t != "1.7976931348623157e308").then_some(true);
            assert_eq!(proved(t), want, "{t}");
        }
        // 17 digits at a scale beyond 10^-27 are beyond the proof's
        // integers: formatted, not copied.
        assert_eq!(proved("6.6665352479450375e-12"), Some(false));
        // Spellings ryu does not write, of numbers it writes otherwise.
        for t in [
            "1.50",
            "1.5e0",
            "0.10000000000000001",
            "1E-7",
            "1e-07",
            "1e+16",
            "01.5",
            "1.",
            ".5",
            "1",
            "1.0e5",
            "10.0e1",
            "100000000000000000.0",
            "0.30000000000000005",
            "43.5482935695161540",
            "5e-1",
            "0.000001",
            "00.1",
            "0.0e0",
            "0.00",
            "1234.00",
            "15e-7",
        ] {
            assert_ne!(proved(t), Some(true), "{t}");
            promise(t);
        }
    }

    /// True if `x`'s exact decimal expansion, cut after as many significant
    /// digits as its shortest form `s` has, continues with exactly `5`:
    /// `x` is halfway between two decimals of that length. (Rust prints a
    /// fixed number of decimals exactly.)
    fn is_tie(x: f64, s: &str) -> bool {
        let digits = |t: &str| -> String {
            let m = t.split(['e', 'E']).next().unwrap_or("");
            let d: String = m.chars().filter(char::is_ascii_digit).collect();
            d.trim_start_matches('0').to_string()
        };
        let n = digits(s).trim_end_matches('0').len();
        let exact = digits(&format!("{:.1100}", x.abs()));
        let rest = exact.get(n..).unwrap_or("").trim_end_matches('0');
        rest == "5"
    }

    /// A small generator of doubles spread over many decades (the test
    /// must not depend on a seed it cannot print).
    fn spread(n: usize) -> impl Iterator<Item = f64> {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        (0..n).map(move |i| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let mantissa = (state >> 11) as f64 / (1u64 << 53) as f64;
            let decade = (i % 26) as i32 - 8;
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            sign * (1.0 + 9.0 * mantissa) * 10f64.powi(decade)
        })
    }

    #[test]
    fn every_shortest_form_in_reach_is_proved_and_only_those() {
        let (mut tried, mut kept) = (0, 0);
        for x in spread(40_000) {
            let s = fmt_f64(x);
            // Within the proof's reach: 10^-e exact in its integers.
            if (1e-5..1e16).contains(&x.abs()) {
                tried += 1;
                if promise(&s) {
                    kept += 1;
                } else {
                    // Only an exact tie (x halfway between two decimals of
                    // the shortest form's length) is left undecided.
                    assert!(is_tie(x, &s), "{s} not proved");
                }
            } else {
                promise(&s);
            }
            // Texts that read back to x (or to a neighbour) but are not
            // what ryu writes: 17 and 16 significant digits, the last digit
            // moved, the last digit dropped.
            let int_digits = (x.abs().log10().floor() as i32 + 1).max(1);
            for sig in [16, 17] {
                let decimals = (sig - int_digits).clamp(0, 40) as usize;
                promise(&format!("{x:.decimals$}"));
            }
            if let Some(last) = s.bytes().rposition(|c| c.is_ascii_digit()) {
                for step in [1u8, 9] {
                    let mut b = s.clone().into_bytes();
                    b[last] = b'0' + (b[last] - b'0' + step) % 10;
                    promise(std::str::from_utf8(&b).unwrap());
                }
                let mut cut = s.clone();
                cut.remove(last);
                promise(&cut);
            }
        }
        // The ties are rare: about 1 % of these values.
        assert!(kept * 100 >= tried * 98, "{kept} of {tried} proved");
    }

    #[test]
    fn the_interval_ends_are_respected() {
        // Powers of two, where the interval below is half the one above,
        // and their neighbours; integers near 2^53, where a unit is an ulp.
        let mut xs = Vec::new();
        for p in -16..53 {
            let x = 2f64.powi(p);
            xs.extend([
                x,
                f64::from_bits(x.to_bits() - 1),
                f64::from_bits(x.to_bits() + 1),
            ]);
        }
        for i in 0..64u64 {
            xs.push(((1u64 << 53) - 32 + i) as f64);
            xs.push(((1u64 << 52) - 32 + i) as f64 + 0.5);
        }
        for x in xs {
            for t in [fmt_f64(x), fmt_f64(-x)] {
                promise(&t);
            }
        }
    }

    #[test]
    fn long_mantissas_are_rounded_as_the_parser_rounds_them() {
        // Ties: 2^53 + 1 is halfway between two f64, and so is every odd
        // multiple of half an ulp; neighbours of powers of two.
        for t in [
            "9007199254740993",
            "9007199254740995",
            "9007199254740993.0",
            "900719925474099.35",
            "18014398509481986e-1",
            "4503599627370496.5",
            "4503599627370497.5",
            "1125899906842624.125",
            "1125899906842624.375",
            "0.99999999999999999",
            "1.0000000000000001",
            "12345678901234567890e-19",
            "18446744073709551615e-5",
            "579664155835619.75",
        ] {
            value_is_the_parsers(t);
        }
    }

    proptest! {
        #[test]
        fn a_plain_number_parses_to_its_value(
            t in "-?[0-9]{0,20}(\\.[0-9]{0,20})?([eE][-+]?[0-9]{0,5})?",
        ) {
            if let Some(f) = field(&t) {
                let want = parse_f64(&t);
                prop_assert!(want.is_ok(), "{}", t);
                let got = f.value(t.as_bytes()).map(f64::to_bits);
                prop_assert_eq!(got, want.ok().map(f64::to_bits), "{}", t);
            }
        }

        #[test]
        fn long_decimals_read_as_the_parser_reads_them(
            m in 9_007_199_254_740_993u64..=u64::MAX,
            k in 0usize..30,
        ) {
            // 17 to 20 digits, with an exponent and with a point.
            let d = m.to_string();
            let (int, frac) = d.split_at(d.len().saturating_sub(k).max(1));
            for t in [format!("{m}e-{k}"), format!("{int}.{frac}")] {
                let f = field(&t).unwrap();
                let want = parse_f64(&t).unwrap().to_bits();
                prop_assert_eq!(f.value(t.as_bytes()).map(f64::to_bits), Some(want), "{}", t);
            }
        }

        #[test]
        fn midpoints_go_to_the_even_neighbour(i in (1u64 << 52)..(1u64 << 53), j in 0u32..4) {
            // Halfway between the f64 i 2^-j and the next, (2i + 1) 2^-(j+1),
            // written exactly: (2i + 1) 5^(j+1) 10^-(j+1), and one unit of
            // its last digit either side.
            let m = (2 * i + 1) * 5u64.pow(j + 1);
            for m in [m - 1, m, m + 1] {
                let t = format!("{m}e-{}", j + 1);
                let f = field(&t).unwrap();
                let want = parse_f64(&t).unwrap().to_bits();
                prop_assert_eq!(f.value(t.as_bytes()).map(f64::to_bits), Some(want), "{}", t);
            }
        }

        #[test]
        fn a_proved_token_is_the_shortest_form(x in finite(), digits in 1usize..19) {
            promise(&fmt_f64(x));
            promise(&format!("{x:.digits$e}"));
            promise(&format!("{x:.digits$}"));
            promise(&format!("{x:e}"));
            promise(&format!("{x}"));
        }

        #[test]
        fn shortest_forms_in_reach_are_proved(x in finite()) {
            let s = fmt_f64(x);
            prop_assert!(is_plain_number(&s) || x.abs() >= 1e306, "{}", s);
            if (1e-5..1e16).contains(&x.abs()) && !is_tie(x, &s) {
                prop_assert_eq!(proved(&s), Some(true), "{}", s);
            }
        }
    }
}
