//! `estimate`'s output rows as bytes, straight into the output buffer: the same text as
//! [`crate::write::push_number`] and [`super::Pipeline::push_line`].

use crate::write;
use algobs::Estimate;

/// [`write::push_number`] appended to `out` as bytes: the same text. Between `1e-4` and
/// `1e15` (and at zero), where the form is the plain decimal, the shortest round-trip digits
/// come from the `zmij` crate (the digits of `ryu`, which `push_number` prints, several times
/// faster; both give the shortest digits nearest to the value, ties to even); elsewhere from
/// `push_number` itself.
pub fn push_number(out: &mut Vec<u8>, x: f64) {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) {
        let mut b = zmij::Buffer::new();
        let s = b.format_finite(x).as_bytes();
        out.extend_from_slice(s.strip_suffix(b".0").unwrap_or(s));
    } else {
        let mut s = String::new();
        write::push_number(&mut s, x);
        out.extend_from_slice(s.as_bytes());
    }
}

/// The columns after the echoed input (from its comma on) of a row whose estimate is `e`,
/// with the `restarted` flag when `restarted` is `Some` (under
/// [`crate::read::BadSamples::Restart`]): [`super::Pipeline::push_tail`]'s text without a
/// friction column.
pub fn push_tail(out: &mut Vec<u8>, e: &Estimate, restarted: Option<bool>) {
    if e.ready {
        out.push(b',');
        push_number(out, e.velocity);
        out.push(b',');
        push_number(out, e.acceleration);
        out.extend_from_slice(b",1,");
        if let Some(d) = e.disturbance {
            push_number(out, d);
        }
    } else {
        out.extend_from_slice(b",,,0,");
    }
    match restarted {
        Some(true) => out.extend_from_slice(b",1"),
        Some(false) => out.extend_from_slice(b",0"),
        None => {}
    }
}

/// `t,position,input` of a row whose texts are not echoed.
pub fn push_row(out: &mut Vec<u8>, t: f64, position: f64, input: f64) {
    push_number(out, t);
    out.push(b',');
    push_number(out, position);
    out.push(b',');
    push_number(out, input);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random doubles: all bit patterns, and many in the plain range at every scale.
    fn doubles(n: usize) -> Vec<f64> {
        let mut z = 0x9E37_79B9_7F4A_7C15u64;
        let mut xs = vec![
            0.0,
            -0.0,
            1.0,
            1e-4,
            1e15,
            1e-5,
            1e16,
            0.1,
            f64::NAN,
            f64::INFINITY,
        ];
        for k in -20..20 {
            let p = 10f64.powi(k);
            xs.extend([
                p,
                -p,
                f64::from_bits(p.to_bits() + 1),
                f64::from_bits(p.to_bits() - 1),
                5.0 * p,
                1.5 * p,
            ]);
        }
        for _ in 0..n {
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut y = z;
            y = (y ^ (y >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            y = (y ^ (y >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            y ^= y >> 31;
            xs.push(f64::from_bits(y));
            // Exponents of 1e-5..1e16 (binary 2^-17..2^54), any mantissa, either sign.
            let e = 1023 - 17 + (y >> 56) % 72;
            xs.push(f64::from_bits(
                (y & ((1 << 63) | ((1 << 52) - 1))) | (e << 52),
            ));
            // Short decimals (the digits a log's arithmetic gives).
            xs.push((y % 1_000_000) as f64 / 10f64.powi((y >> 40) as i32 % 9));
        }
        xs
    }

    #[test]
    fn numbers_are_push_numbers() {
        let (mut b, mut s) = (Vec::new(), String::new());
        for x in doubles(400_000) {
            b.clear();
            s.clear();
            push_number(&mut b, x);
            write::push_number(&mut s, x);
            assert_eq!(b, s.as_bytes(), "{x:e}");
        }
    }

    #[test]
    fn tails_are_push_estimates() {
        let mut z = 7u64;
        for x in doubles(2_000).chunks(3) {
            z = z.wrapping_mul(6364136223846793005).wrapping_add(1);
            let e = Estimate {
                velocity: x[0],
                acceleration: x.get(1).copied().unwrap_or(1.0),
                disturbance: (z >> 60 > 3).then(|| x.get(2).copied().unwrap_or(2.0)),
                ready: z >> 62 > 0,
            };
            let mut want = String::new();
            crate::run::push_estimates(&mut want, &e);
            let mut got = Vec::new();
            push_tail(&mut got, &e, None);
            assert_eq!(got, want.as_bytes());
            let mut got = Vec::new();
            push_tail(&mut got, &e, Some(z & 1 == 1));
            want += if z & 1 == 1 { ",1" } else { ",0" };
            assert_eq!(got, want.as_bytes());
        }
    }
}
