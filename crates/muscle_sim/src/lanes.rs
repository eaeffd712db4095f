//! Arithmetic over fixed-width lanes (`[f64; N]`) for the structure-of-arrays
//! kernels of the elastic tendon's balance ([`crate::tendon`]).
//!
//! Everything here is plain IEEE arithmetic (no fused multiply–add, no
//! libm), so a kernel gives the same bits whatever the lane width and
//! whichever instruction set the compiler vectorises it for: the scalar
//! path (`N = 1`), the baseline x86-64 build and the AVX2 build selected at
//! run time ([`avx2_available`]) agree exactly.

/// Lanes of the batched kernels (four f64 fill one AVX2 register).
pub(crate) const WIDTH: usize = 4;

/// ln 2 split so that `k · LN2_HI` is exact for |k| < 2²⁰ (fdlibm's split).
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
const INV_LN2: f64 = std::f64::consts::LOG2_E;
/// 1.5 · 2⁵²: adding it rounds a number below 2⁵¹ in magnitude to the
/// nearest integer and leaves that integer in the low mantissa bits.
const ROUNDER: f64 = 6_755_399_441_055_744.0;
/// Below this e^x is taken as 0 (e^−708 ≈ 3e−308, the normal range's floor).
const EXP_UNDERFLOW: f64 = -708.0;
/// Above this e^x overflows to +∞.
const EXP_OVERFLOW: f64 = 709.78;
/// 1/k! for k = 0 … 13: Taylor's series of e^r, whose truncation after the
/// r¹³ term is below 4e−18 relative on |r| ≤ ln2 / 2.
const EXP_TAYLOR: [f64; 14] = [
    1.0,
    1.0,
    0.5,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// e^x in every lane, within 2 ulp of the exact value over the normal range
/// (0 below e^−708, +∞ above e^709.78, NaN for NaN): `x = k ln 2 + r`, a
/// degree-13 polynomial in r, and 2^k from the exponent bits.
#[inline(always)]
pub(crate) fn exp<const N: usize>(x: [f64; N]) -> [f64; N] {
    // Written as whole-lane steps (each a loop over the lanes without
    // branches), which the compiler turns into vector instructions.
    let clamped = x.map(|x| x.clamp(EXP_UNDERFLOW, EXP_OVERFLOW));
    let shifted = clamped.map(|x| x * INV_LN2 + ROUNDER);
    let mut r = [0.0; N];
    for i in 0..N {
        let k = shifted[i] - ROUNDER;
        r[i] = (clamped[i] - k * LN2_HI) - k * LN2_LO;
    }
    // Estrin's scheme: pairs, then pairs of pairs, in r², r⁴ and r⁸ (a
    // dependency chain of 5 instead of Horner's 13).
    let c = &EXP_TAYLOR;
    let mut p = [0.0; N];
    for i in 0..N {
        let r = r[i];
        let (r2, r4) = (r * r, r * r * (r * r));
        let pairs = [
            c[0] + c[1] * r,
            c[2] + c[3] * r,
            c[4] + c[5] * r,
            c[6] + c[7] * r,
            c[8] + c[9] * r,
            c[10] + c[11] * r,
            c[12] + c[13] * r,
        ];
        let quads = [
            pairs[0] + pairs[1] * r2,
            pairs[2] + pairs[3] * r2,
            pairs[4] + pairs[5] * r2,
            pairs[6],
        ];
        p[i] = (quads[0] + quads[1] * r4) + (quads[2] + quads[3] * r4) * (r4 * r4);
    }
    let mut out = [0.0; N];
    for i in 0..N {
        // 2^k: k sits in the low bits of `shifted` (two's complement relative
        // to ROUNDER); near overflow 2^k alone would overflow, so in two halves.
        let k = (shifted[i].to_bits() as i64).wrapping_sub(ROUNDER.to_bits() as i64);
        let half = k >> 1;
        let s1 = f64::from_bits(((half + 1023) << 52) as u64);
        let s2 = f64::from_bits(((k - half + 1023) << 52) as u64);
        let y = p[i] * s1 * s2;
        let y = if x[i] < EXP_UNDERFLOW { 0.0 } else { y };
        let y = if x[i] > EXP_OVERFLOW {
            f64::INFINITY
        } else {
            y
        };
        out[i] = if x[i].is_nan() { x[i] } else { y };
    }
    out
}

/// e^x of one number, the same function as [`exp`]'s lanes.
#[cfg(test)]
fn exp1(x: f64) -> f64 {
    exp([x])[0]
}

/// Whether this CPU runs the AVX2 build of the batched kernels.
#[inline]
pub(crate) fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest departure from libm's e^x allowed, relative (2 ulp of the
    /// polynomial's rounding plus libm's own half ulp).
    const EXP_RELATIVE_TOLERANCE: f64 = 3.0 * f64::EPSILON;

    #[test]
    fn exp_agrees_with_libm_over_the_range() {
        let mut worst: f64 = 0.0;
        for i in 0..=200_000 {
            let x = -700.0 + 1409.0 * i as f64 / 200_000.0;
            let (ours, libm) = (exp1(x), x.exp());
            worst = worst.max(((ours - libm) / libm).abs());
        }
        for x in [-1e-300, 0.0, 1e-300, 1e-10, -0.3465, 0.3466, 1.0, -1.0] {
            assert!(
                ((exp1(x) - x.exp()) / x.exp()).abs() <= EXP_RELATIVE_TOLERANCE,
                "{x}"
            );
        }
        assert!(
            worst <= EXP_RELATIVE_TOLERANCE,
            "worst relative departure {worst:e}"
        );
        assert_eq!(exp1(0.0), 1.0);
        assert_eq!(exp1(-1000.0), 0.0);
        assert_eq!(exp1(f64::NEG_INFINITY), 0.0);
        assert_eq!(exp1(710.0), f64::INFINITY);
        assert!(exp1(f64::NAN).is_nan());
    }

    #[test]
    fn lanes_give_the_scalar_bits() {
        let x = [-3.7, 0.01, 12.5, -700.5];
        let lanes = exp(x);
        for i in 0..4 {
            assert_eq!(lanes[i].to_bits(), exp1(x[i]).to_bits());
        }
    }
}
