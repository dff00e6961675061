//! Plain decimals as the fast path of [`super::CsvRows`] reads them ([`super::fast`]): digits
//! eight bytes at a time, the value `m / 10^k` correctly rounded (as `str::parse` gives it)
//! without a second pass over the text, and whether the text is what
//! [`crate::write::number`] prints for that value, so that `estimate` echoes it.

/// `2^53`: integers up to it are exact in an `f64`.
const EXACT: u64 = 1 << 53;
/// The largest `k` of the decimals `m 10^-k` read here (`10^k` and `5^k` are exact in an
/// `f64`).
pub(super) const MOST_DECIMALS: usize = 22;
/// Powers of ten, exact in an `f64`.
const POW10: [f64; MOST_DECIMALS + 1] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];
/// Powers of five.
const POW5: [u64; MOST_DECIMALS + 1] = {
    let mut p = [1u64; MOST_DECIMALS + 1];
    let mut k = 1;
    while k <= MOST_DECIMALS {
        p[k] = p[k - 1] * 5;
        k += 1;
    }
    p
};

/// Decimal digits from `i` on, added to `m`: `m` (modulo `2^64`) and the run's end. Eight
/// bytes at a time: the digits before the first other byte, in one multiplication (the
/// technique of the `fast_float` parsers, for a run of any length).
#[inline(always)]
pub(super) fn digits(b: &[u8], mut i: usize, mut m: u64) -> (u64, usize) {
    while let Some(&eight) = b.get(i..i + 8).and_then(|c| <&[u8; 8]>::try_from(c).ok()) {
        // (The first character in the lowest byte.)
        let x = u64::from_le_bytes(eight).wrapping_sub(0x3030_3030_3030_3030);
        // The high bit of each byte that is not a digit: below '0' (wrapped) or above '9'.
        // (A borrow or carry only reaches the bytes after the first such byte.)
        let other = (x | x.wrapping_add(0x7676_7676_7676_7676)) & 0x8080_8080_8080_8080;
        let n = (other.trailing_zeros() / 8) as usize;
        if n == 0 {
            return (m, i);
        }
        // The `n` digits at the top, zeros (leading digits) below.
        let v = x << (8 * (8 - n));
        let v = v.wrapping_mul(10).wrapping_add(v >> 8);
        const MASK: u64 = 0x0000_00FF_0000_00FF;
        let v1 = (v & MASK).wrapping_mul(0x000F_4240_0000_0064);
        let v2 = ((v >> 16) & MASK).wrapping_mul(0x0000_2710_0000_0001);
        let value = u64::from((v1.wrapping_add(v2) >> 32) as u32);
        m = m.wrapping_mul(POW10_U64[n]).wrapping_add(value);
        i += n;
        if n < 8 {
            return (m, i);
        }
    }
    // The last bytes of the data.
    loop {
        let d = b[i].wrapping_sub(b'0');
        if d > 9 {
            return (m, i);
        }
        m = m.wrapping_mul(10).wrapping_add(u64::from(d));
        i += 1;
    }
}

/// `m / 10^k` correctly rounded (to nearest, ties to even) for `k <= 22`: one division of
/// `f64`s where both are exact, else [`corrected`].
#[inline(always)]
pub(super) fn exact(m: u64, k: usize) -> f64 {
    if m <= EXACT {
        // (Below 2^63: the signed conversion is the same and one instruction.)
        m as i64 as f64 / POW10[k]
    } else {
        corrected(m, k).0
    }
}

/// [`checked`] by products instead of an integer division (which costs several times as
/// much): the `f64` quotient `m / 10^k` (an ulp or two off at most for a long `m`), moved by
/// an ulp while its exact error (in integers: `m 2^(S+1) - mantissa 5^k 2^(t+S+1)`, for the
/// value `mantissa 2^e2` and `t = e2 + k`) says it is not the nearest; at the edge of a binade
/// (where the ulp below is half) and after three moves, [`checked`] itself.
pub(super) fn corrected(m: u64, k: usize) -> (f64, bool) {
    let d = i128::from(POW5[k]);
    let mut v = m as f64 / POW10[k];
    for _ in 0..3 {
        let bits = v.to_bits();
        let mantissa = (bits & ((1 << 52) - 1)) | (1 << 52);
        let biased = (bits >> 52) as i32;
        if mantissa == 1 << 52 || biased == 0 || biased == 0x7ff {
            break;
        }
        // v = mantissa 2^e2; all below times 2^(S+1), S the bits that make them integers.
        let t = biased - 1075 + k as i32;
        let s = (-t).max(0) as u32;
        let e = (i128::from(m) << (s + 1)) - ((i128::from(mantissa) * d) << (t + s as i32 + 1));
        // Half an ulp.
        let h = d << (t + s as i32);
        if e.abs() < h || (e.abs() == h && mantissa & 1 == 0) {
            // The nearest: is the decimal `m 10^-k` ryu's for it (see `checked`)?
            let (one, last) = (1i128 << (s + 1), i128::from((m % 10) as u8));
            let ok =
                last != 0 && e.abs() < one / 2 && last * one - e > h && e + (10 - last) * one > h;
            return (v, ok);
        }
        // (The neighbour above or below: v is positive and normal.)
        v = f64::from_bits(if e > 0 { bits + 1 } else { bits - 1 });
    }
    checked(m, k)
}

/// `m / 10^k` correctly rounded for `2^53 < m` and `k <= 22`: [`checked`]'s value without its
/// verdict (what the tests compare with Rust's own parser).
#[cfg(test)]
pub(super) fn divided(m: u64, k: usize) -> f64 {
    checked(m, k).0
}

/// `10^k` for `k` up to 19.
pub(super) const POW10_U64: [u64; 20] = {
    let mut p = [1u64; 20];
    let mut k = 1;
    while k < 20 {
        p[k] = p[k - 1] * 10;
        k += 1;
    }
    p
};

/// Whether a plain decimal's text is what [`crate::write::number`] prints for its value.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Shortest {
    /// Yes: [`crate::write::is_shortest`].
    Yes,
    /// Not that form.
    No,
    /// Of that form but with 16 or 17 significant digits: [`checked`] tells.
    Check,
}

/// [`crate::write::is_shortest`] of a plain decimal without a `+` (its integer and fraction
/// digits), or [`Shortest::Check`] where only its 16 or 17 significant digits make it no.
pub(super) fn shortest(int: &[u8], frac: Option<&[u8]>) -> Shortest {
    if int.is_empty() || int.len() > 16 || (int.len() > 1 && int[0] == b'0') {
        return Shortest::No;
    }
    let frac = match frac {
        Some(f) if f.last().is_none_or(|&d| d == b'0') => return Shortest::No,
        Some(f) => f,
        None => &[],
    };
    let (lead, sig) = if int == b"0" {
        let zeros = frac.iter().take_while(|&&c| c == b'0').count();
        (zeros, frac.len() - zeros)
    } else {
        (0, int.len() + frac.len())
    };
    match (lead <= 4, sig) {
        (true, 0..=15) => Shortest::Yes,
        (true, 16 | 17) => Shortest::Check,
        _ => Shortest::No,
    }
}

/// [`exact`], and whether the decimal `m 10^-k` (16 or 17 significant digits) is what `ryu`
/// prints for the value: the shortest decimal that reads back as it and the nearest of that
/// length. In units of `10^-k` with the value `V` and half its `ulp` `H` (both exact, scaled by
/// `2^s`): `|m - V| < 1/2` (no other decimal of that length is as near), and no multiple of
/// 10 (a shorter decimal) within `H` of `V` (a superset of the values that read back as it).
/// No where in doubt (a bound reached, the last digit 0, the value rounded up to a power of
/// two), which only costs the formatting.
pub(super) fn checked(m: u64, k: usize) -> (f64, bool) {
    let d = u128::from(POW5[k]);
    let s = m.leading_zeros() + 127 - d.leading_zeros();
    let n = u128::from(m) << s;
    // (One division: the remainder from it.)
    let q = n / d;
    let r = n - q * d;
    let shift = 128 - q.leading_zeros() - 53;
    let mut mantissa = (q >> shift) as u64;
    let (rest, half) = (q & ((1 << shift) - 1), 1u128 << (shift - 1));
    let up = rest > half || (rest == half && (r != 0 || mantissa & 1 == 1));
    mantissa += u64::from(up);
    let e2 = shift as i32 - s as i32 - k as i32;
    let value = mantissa as f64 * f64::from_bits(((1023 + e2) as u64) << 52);
    // (m - V) 2^s = n - mantissa d 2^shift.
    let e = (rest * d + r) as i128 - if up { (d << shift) as i128 } else { 0 };
    let (one, h, last) = (
        1i128 << s,
        (d << (shift - 1)) as i128,
        i128::from((m % 10) as u8),
    );
    let ok = mantissa < (1 << 53)
        && last != 0
        && 2 * e.abs() < one
        && last * one - e > h
        && e + (10 - last) * one > h;
    (value, ok)
}
