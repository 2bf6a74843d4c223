//! Lanes of f64 for the kernel: the same IEEE operation on every lane, one sample per
//! lane. [`Simd`] is implemented by `f64` itself (one lane, any processor) and, on x86-64,
//! by [`F64x4`] (four lanes in one AVX register, used only inside functions compiled for
//! AVX2 after run-time detection).
//!
//! Every operation is the IEEE operation the scalar code does (+, −, ×, ÷, √ are correctly
//! rounded in both; negation and |x| touch the sign bit only; comparisons are the ordered
//! ones of Rust's `<`, `>`, `==`, and `!=` is unordered as in Rust), and a branch of the
//! scalar code is a [`Simd::select`], which moves values without computing. So a lane
//! of a vector gives, bit for bit, what `f64` gives for that sample alone. `max` is
//! `f64::max` as the compiler lowers it on x86-64 (`a` NaN → `b`, else MAXSD(b, a)).

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// A lane mask: the result of a comparison, lane by lane.
pub trait Mask: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// Whether any lane is set.
    fn any(self) -> bool;
    /// Lane i.
    fn lane(self, i: usize) -> bool;
}

impl Mask for bool {
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
    #[inline(always)]
    fn lane(self, _i: usize) -> bool {
        self
    }
}

/// W lanes of f64.
pub trait Simd:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Number of lanes.
    const W: usize;
    type M: Mask;
    fn splat(x: f64) -> Self;
    /// Lane i is f(i).
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    fn lane(self, i: usize) -> f64;
    fn set_lane(&mut self, i: usize, x: f64);
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// `f64::max` lane by lane.
    fn max(self, o: Self) -> Self;
    fn gt(self, o: Self) -> Self::M;
    fn lt(self, o: Self) -> Self::M;
    fn ge(self, o: Self) -> Self::M;
    fn eq(self, o: Self) -> Self::M;
    fn ne(self, o: Self) -> Self::M;
    fn is_finite(self) -> Self::M;
    /// Lane by lane: `if m { a } else { b }`.
    fn select(m: Self::M, a: Self, b: Self) -> Self;
}

impl Simd for f64 {
    const W: usize = 1;
    type M = bool;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn lane(self, _i: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn set_lane(&mut self, _i: usize, x: f64) {
        *self = x;
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn eq(self, o: Self) -> bool {
        self == o
    }
    #[inline(always)]
    fn ne(self, o: Self) -> bool {
        self != o
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::F64x4;

#[cfg(target_arch = "x86_64")]
mod avx {
    //! SAFETY of every `unsafe` block here: the AVX intrinsics are only reached from
    //! functions compiled with `#[target_feature(enable = "avx2")]` that are called after
    //! `is_x86_feature_detected!("avx2")` (the kernel's dispatch); the types are not
    //! exported beyond the kernel module tree.
    use super::{Mask, Simd};
    use std::arch::x86_64::*;
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

    /// Four f64 lanes in one AVX register.
    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct F64x4(__m256d);

    /// A four-lane mask (all ones / all zeros per lane).
    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct M4(__m256d);

    macro_rules! binop {
        ($tr:ident, $f:ident, $ty:ident, $intr:ident) => {
            impl $tr for $ty {
                type Output = $ty;
                #[inline(always)]
                fn $f(self, o: $ty) -> $ty {
                    unsafe { $ty($intr(self.0, o.0)) }
                }
            }
        };
    }
    binop!(Add, add, F64x4, _mm256_add_pd);
    binop!(Sub, sub, F64x4, _mm256_sub_pd);
    binop!(Mul, mul, F64x4, _mm256_mul_pd);
    binop!(Div, div, F64x4, _mm256_div_pd);
    binop!(BitAnd, bitand, M4, _mm256_and_pd);
    binop!(BitOr, bitor, M4, _mm256_or_pd);

    impl Neg for F64x4 {
        type Output = F64x4;
        #[inline(always)]
        fn neg(self) -> F64x4 {
            unsafe { F64x4(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0))) }
        }
    }

    impl Not for M4 {
        type Output = M4;
        #[inline(always)]
        fn not(self) -> M4 {
            unsafe {
                M4(_mm256_xor_pd(
                    self.0,
                    _mm256_castsi256_pd(_mm256_set1_epi64x(-1)),
                ))
            }
        }
    }

    impl Mask for M4 {
        #[inline(always)]
        fn any(self) -> bool {
            unsafe { _mm256_movemask_pd(self.0) != 0 }
        }
        #[inline(always)]
        fn lane(self, i: usize) -> bool {
            unsafe { (_mm256_movemask_pd(self.0) >> i) & 1 == 1 }
        }
    }

    impl F64x4 {
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            unsafe { std::mem::transmute::<__m256d, [f64; 4]>(self.0) }
        }
        #[inline(always)]
        fn cmp<const P: i32>(self, o: F64x4) -> M4 {
            unsafe { M4(_mm256_cmp_pd::<P>(self.0, o.0)) }
        }
    }

    impl Simd for F64x4 {
        const W: usize = 4;
        type M = M4;
        #[inline(always)]
        fn splat(x: f64) -> Self {
            unsafe { F64x4(_mm256_set1_pd(x)) }
        }
        #[inline(always)]
        fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
            let a: [f64; 4] = std::array::from_fn(f);
            unsafe { F64x4(std::mem::transmute::<[f64; 4], __m256d>(a)) }
        }
        #[inline(always)]
        fn lane(self, i: usize) -> f64 {
            self.to_array()[i]
        }
        #[inline(always)]
        fn set_lane(&mut self, i: usize, x: f64) {
            let mut a = self.to_array();
            a[i] = x;
            *self = F64x4::from_fn(|j| a[j]);
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            unsafe { F64x4(_mm256_sqrt_pd(self.0)) }
        }
        #[inline(always)]
        fn abs(self) -> Self {
            unsafe { F64x4(_mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0)) }
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            // f64::max(a, b) as lowered for x86-64: a NaN → b, else MAXSD(b, a), which
            // is b when b > a and a otherwise (a on ties and when b is NaN)
            unsafe {
                let m = F64x4(_mm256_max_pd(o.0, self.0));
                F64x4::select(self.cmp::<_CMP_UNORD_Q>(self), o, m)
            }
        }
        #[inline(always)]
        fn gt(self, o: Self) -> M4 {
            self.cmp::<_CMP_GT_OQ>(o)
        }
        #[inline(always)]
        fn lt(self, o: Self) -> M4 {
            self.cmp::<_CMP_LT_OQ>(o)
        }
        #[inline(always)]
        fn ge(self, o: Self) -> M4 {
            self.cmp::<_CMP_GE_OQ>(o)
        }
        #[inline(always)]
        fn eq(self, o: Self) -> M4 {
            self.cmp::<_CMP_EQ_OQ>(o)
        }
        #[inline(always)]
        fn ne(self, o: Self) -> M4 {
            self.cmp::<_CMP_NEQ_UQ>(o)
        }
        #[inline(always)]
        fn is_finite(self) -> M4 {
            self.abs().lt(F64x4::splat(f64::INFINITY))
        }
        #[inline(always)]
        fn select(m: M4, a: Self, b: Self) -> Self {
            unsafe { F64x4(_mm256_blendv_pd(b.0, a.0, m.0)) }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Edge values: signed zeros, subnormals, infinities, NaN, ordinary numbers.
    const EDGE: [f64; 12] = [
        0.0,
        -0.0,
        1.0,
        -1.5,
        5e-324,
        -2.2e-308,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        3.7e12,
        -1e-3,
        0.1,
    ];

    /// Every lane operation of the AVX type against the f64 one, bit for bit, on all
    /// pairs of edge values.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_lanes_are_the_scalar_operations() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this processor: nothing to compare");
            return;
        }
        #[target_feature(enable = "avx2")]
        fn check() {
            let n = EDGE.len();
            for a0 in 0..n {
                // lanes: four different pairs (a, b) at once
                let a = F64x4::from_fn(|i| EDGE[(a0 + i) % n]);
                for b0 in 0..n {
                    let b = F64x4::from_fn(|i| EDGE[(b0 + 3 * i) % n]);
                    let bits = |x: f64| x.to_bits();
                    for i in 0..4 {
                        let (x, y) = (a.lane(i), b.lane(i));
                        // (NaN payloads may differ where the compiler commutes operands)
                        let same = |v: F64x4, s: f64, what: &str| {
                            let v = v.lane(i);
                            assert!(
                                bits(v) == bits(s) || (v.is_nan() && s.is_nan()),
                                "{what}({x}, {y}): {v} vs {s}"
                            )
                        };
                        same(a + b, x + y, "add");
                        same(a - b, x - y, "sub");
                        same(a * b, x * y, "mul");
                        same(a / b, x / y, "div");
                        same(-a, -x, "neg");
                        same(a.sqrt(), x.sqrt(), "sqrt");
                        same(a.abs(), x.abs(), "abs");
                        same(Simd::max(a, b), Simd::max(x, y), "max");
                        same(
                            F64x4::select(a.gt(b), a, b),
                            if x > y { x } else { y },
                            "sel",
                        );
                        assert_eq!(a.gt(b).lane(i), x > y);
                        assert_eq!(a.lt(b).lane(i), x < y);
                        assert_eq!(a.ge(b).lane(i), x >= y);
                        assert_eq!(a.eq(b).lane(i), x == y);
                        assert_eq!(a.ne(b).lane(i), x != y);
                        assert_eq!((!a.ne(b)).lane(i), x == y);
                        assert_eq!(a.is_finite().lane(i), x.is_finite());
                        assert!(!(a.gt(b) & a.lt(b)).lane(i));
                        // (`x != y` would be wrong: it is true for NaN)
                        let ordered_ne = x.partial_cmp(&y).is_some_and(|o| o.is_ne());
                        assert_eq!((a.gt(b) | a.lt(b)).lane(i), ordered_ne);
                    }
                }
            }
        }
        // SAFETY: AVX2 detected above
        unsafe { check() }
    }

    /// `max` of the scalar lanes is f64::max (NaN on either side gives the other).
    #[test]
    fn scalar_max_is_f64_max() {
        for &x in &EDGE {
            for &y in &EDGE {
                assert_eq!(Simd::max(x, y).to_bits(), x.max(y).to_bits());
            }
        }
        assert_eq!(Simd::max(f64::NAN, 2.0), 2.0);
        assert_eq!(Simd::max(2.0, f64::NAN), 2.0);
    }
}
