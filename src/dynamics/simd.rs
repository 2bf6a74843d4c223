//! Lanes of f64 for the kernel: the same IEEE operation on every lane, one sample per
//! lane. [`Simd`] is implemented by `f64` itself (one lane, any processor) and, on x86-64,
//! by [`F64x2`] (two lanes in one SSE2 register, every x86-64 processor) and [`F64x4`]
//! (four lanes in one AVX register, used only inside functions compiled for AVX2 after
//! run-time detection).
//!
//! Every operation is the IEEE operation the scalar code does (+, −, ×, ÷, √ and the fused
//! multiply-add a·b + c are correctly rounded in both; negation and |x| touch the sign bit
//! only; comparisons are the ordered ones of Rust's `<`, `>`, `==`, and `!=` is unordered
//! as in Rust), and a branch of the scalar code is a [`Simd::select`], which moves values
//! without computing. So a lane of a vector gives, bit for bit, what `f64` gives for that
//! sample alone. `max` is `f64::max` as the compiler lowers it on x86-64 (`a` NaN → `b`,
//! else MAXSD(b, a)).
//!
//! The fused multiply-add ([`Simd::mul_add`]) is one rounding of the exact a·b + c (IEEE
//! 754 fusedMultiplyAdd): `f64::mul_add` in the scalar code, VFMADD (FMA3, or AVX-512F for
//! [`F64x8`]) in the vectors. Its result does not depend on how it is computed, so the
//! scalar reference compiled without FMA (the C library's `fma`, in software on a
//! processor without FMA) gives the same bits as the instruction; the vector types'
//! `mul_add` is only reached from functions compiled with FMA after run-time detection
//! (the kernel's dispatch).

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// A lane mask: the result of a comparison, lane by lane.
pub trait Mask: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// Number of lanes.
    const LANES: usize;
    /// Every lane `b`.
    fn splat(b: bool) -> Self;
    /// Whether any lane is set.
    fn any(self) -> bool;
    /// Lane i.
    fn lane(self, i: usize) -> bool;
}

impl Mask for bool {
    const LANES: usize = 1;
    #[inline(always)]
    fn splat(b: bool) -> Self {
        b
    }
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
    /// `self · a + b` with one rounding (`f64::mul_add`), lane by lane.
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// `if self > 0 { self } else { +0 }` lane by lane (NaN gives +0): one MAXPD(self, +0)
    /// in the vectors, which returns its second operand when the first is NaN, and on ties.
    fn pos(self) -> Self;
    /// `if o > self { o } else { self }` lane by lane (ties and NaN in either: self): one
    /// MAXPD(o, self) in the vectors. It is `f64::max(self, o)` when self is not NaN.
    fn greater(self, o: Self) -> Self;
    /// `f64::max` lane by lane.
    fn max(self, o: Self) -> Self;
    fn gt(self, o: Self) -> Self::M;
    fn lt(self, o: Self) -> Self::M;
    fn ge(self, o: Self) -> Self::M;
    fn le(self, o: Self) -> Self::M;
    fn eq(self, o: Self) -> Self::M;
    fn ne(self, o: Self) -> Self::M;
    fn is_finite(self) -> Self::M;
    /// Lane by lane: `if m { a } else { b }`.
    fn select(m: Self::M, a: Self, b: Self) -> Self;
    /// Lane by lane: `if m { a } else { +0 }` — `select(m, a, 0)` as one AND with the mask
    /// (a comparison's mask is all ones or all zeros per lane, and so are its ∧, ∨, ¬).
    fn keep(m: Self::M, a: Self) -> Self;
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
    fn mul_add(self, a: Self, b: Self) -> Self {
        f64::mul_add(self, a, b)
    }
    #[inline(always)]
    fn pos(self) -> Self {
        if self > 0.0 { self } else { 0.0 }
    }
    #[inline(always)]
    fn greater(self, o: Self) -> Self {
        if o > self { o } else { self }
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
    fn le(self, o: Self) -> bool {
        self <= o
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
    #[inline(always)]
    fn keep(m: bool, a: Self) -> Self {
        if m { a } else { 0.0 }
    }
}

#[cfg(target_arch = "x86_64")]
pub use x86::{F64x2, F64x4, F64x8};

/// Two lane groups of `V` interleaved: `2 V::W` lanes, every operation done on both
/// halves. Nothing crosses from one half to the other, so each lane is still the scalar
/// operation of its sample; the two independent dependency chains give the processor
/// twice the work to overlap (the kernel's step is one long chain per sample).
#[derive(Clone, Copy, Debug)]
pub struct X2<V>(pub V, pub V);

impl<M: Mask> Mask for X2<M> {
    const LANES: usize = 2 * M::LANES;
    #[inline(always)]
    fn splat(b: bool) -> Self {
        X2(M::splat(b), M::splat(b))
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0.any() | self.1.any()
    }
    #[inline(always)]
    fn lane(self, i: usize) -> bool {
        if i < M::LANES {
            self.0.lane(i)
        } else {
            self.1.lane(i - M::LANES)
        }
    }
}

macro_rules! x2_op {
    ($tr:ident, $f:ident) => {
        impl<T: $tr<Output = T>> $tr for X2<T> {
            type Output = X2<T>;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                X2($tr::$f(self.0, o.0), $tr::$f(self.1, o.1))
            }
        }
    };
}
x2_op!(Add, add);
x2_op!(Sub, sub);
x2_op!(Mul, mul);
x2_op!(Div, div);
x2_op!(BitAnd, bitand);
x2_op!(BitOr, bitor);

impl<T: Neg<Output = T>> Neg for X2<T> {
    type Output = X2<T>;
    #[inline(always)]
    fn neg(self) -> Self {
        X2(-self.0, -self.1)
    }
}
impl<T: Not<Output = T>> Not for X2<T> {
    type Output = X2<T>;
    #[inline(always)]
    fn not(self) -> Self {
        X2(!self.0, !self.1)
    }
}

impl<V: Simd> Simd for X2<V> {
    const W: usize = 2 * V::W;
    type M = X2<V::M>;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        X2(V::splat(x), V::splat(x))
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        let a = V::from_fn(&mut f);
        let b = V::from_fn(|i| f(i + V::W));
        X2(a, b)
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        if i < V::W {
            self.0.lane(i)
        } else {
            self.1.lane(i - V::W)
        }
    }
    #[inline(always)]
    fn set_lane(&mut self, i: usize, x: f64) {
        if i < V::W {
            self.0.set_lane(i, x)
        } else {
            self.1.set_lane(i - V::W, x)
        }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        X2(self.0.sqrt(), self.1.sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        X2(self.0.abs(), self.1.abs())
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        X2(self.0.mul_add(a.0, b.0), self.1.mul_add(a.1, b.1))
    }
    #[inline(always)]
    fn pos(self) -> Self {
        X2(self.0.pos(), self.1.pos())
    }
    #[inline(always)]
    fn greater(self, o: Self) -> Self {
        X2(self.0.greater(o.0), self.1.greater(o.1))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        X2(Simd::max(self.0, o.0), Simd::max(self.1, o.1))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Self::M {
        X2(self.0.gt(o.0), self.1.gt(o.1))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self::M {
        X2(self.0.lt(o.0), self.1.lt(o.1))
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Self::M {
        X2(self.0.ge(o.0), self.1.ge(o.1))
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self::M {
        X2(self.0.le(o.0), self.1.le(o.1))
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Self::M {
        X2(self.0.eq(o.0), self.1.eq(o.1))
    }
    #[inline(always)]
    fn ne(self, o: Self) -> Self::M {
        X2(self.0.ne(o.0), self.1.ne(o.1))
    }
    #[inline(always)]
    fn is_finite(self) -> Self::M {
        X2(self.0.is_finite(), self.1.is_finite())
    }
    #[inline(always)]
    fn select(m: Self::M, a: Self, b: Self) -> Self {
        X2(V::select(m.0, a.0, b.0), V::select(m.1, a.1, b.1))
    }
    #[inline(always)]
    fn keep(m: Self::M, a: Self) -> Self {
        X2(V::keep(m.0, a.0), V::keep(m.1, a.1))
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    //! SAFETY of every `unsafe` block here: SSE2 is part of every x86-64 processor (the
    //! baseline the default build targets), so the SSE2 intrinsics of [`F64x2`] are always
    //! available; its fused multiply-add (FMA3) is only reached from functions compiled
    //! with `#[target_feature(enable = "fma")]` that are called after
    //! `is_x86_feature_detected!("fma")`; the AVX and FMA intrinsics of [`F64x4`] only
    //! from functions compiled with `#[target_feature(enable = "avx2,fma")]` called after
    //! both are detected (the kernel's dispatch, `LaneKernel::available`), and the
    //! AVX-512F ones of [`F64x8`] only from functions compiled with
    //! `#[target_feature(enable = "avx512f,fma")]` called after both are detected. The
    //! types are not exported beyond the crate.
    use super::{Mask, Simd};
    use std::arch::x86_64::*;
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

    /// One vector type: its name, mask name, register type, width and intrinsics.
    macro_rules! vector {
        (
            $(#[$doc:meta])* $ty:ident, $mask:ident, $reg:ty, $w:literal,
            set1: $set1:ident, add: $add:ident, sub: $sub:ident, mul: $mul:ident,
            div: $div:ident, and: $and:ident, or: $or:ident, xor: $xor:ident,
            andnot: $andnot:ident, sqrt: $sqrt:ident, max: $max:ident, fmadd: $fmadd:ident,
            zero: $zero:ident,
            movemask: $movemask:ident, gt: $gt:expr, lt: $lt:expr, ge: $ge:expr, le: $le:expr,
            eq: $eq:expr, ne: $ne:expr, unord: $unord:expr,
            select: |$m:ident, $a:ident, $b:ident| $select:expr
        ) => {
            $(#[$doc])*
            #[derive(Clone, Copy, Debug)]
            #[repr(transparent)]
            pub struct $ty($reg);

            /// A lane mask of the same width (all ones / all zeros per lane).
            #[derive(Clone, Copy, Debug)]
            #[repr(transparent)]
            pub struct $mask($reg);

            impl Add for $ty {
                type Output = $ty;
                #[inline(always)]
                fn add(self, o: $ty) -> $ty {
                    unsafe { $ty($add(self.0, o.0)) }
                }
            }
            impl Sub for $ty {
                type Output = $ty;
                #[inline(always)]
                fn sub(self, o: $ty) -> $ty {
                    unsafe { $ty($sub(self.0, o.0)) }
                }
            }
            impl Mul for $ty {
                type Output = $ty;
                #[inline(always)]
                fn mul(self, o: $ty) -> $ty {
                    unsafe { $ty($mul(self.0, o.0)) }
                }
            }
            impl Div for $ty {
                type Output = $ty;
                #[inline(always)]
                fn div(self, o: $ty) -> $ty {
                    unsafe { $ty($div(self.0, o.0)) }
                }
            }
            impl Neg for $ty {
                type Output = $ty;
                #[inline(always)]
                fn neg(self) -> $ty {
                    unsafe { $ty($xor(self.0, $set1(-0.0))) }
                }
            }
            impl BitAnd for $mask {
                type Output = $mask;
                #[inline(always)]
                fn bitand(self, o: $mask) -> $mask {
                    unsafe { $mask($and(self.0, o.0)) }
                }
            }
            impl BitOr for $mask {
                type Output = $mask;
                #[inline(always)]
                fn bitor(self, o: $mask) -> $mask {
                    unsafe { $mask($or(self.0, o.0)) }
                }
            }
            impl Not for $mask {
                type Output = $mask;
                #[inline(always)]
                fn not(self) -> $mask {
                    let ones = f64::from_bits(u64::MAX);
                    unsafe { $mask($xor(self.0, $set1(ones))) }
                }
            }
            impl Mask for $mask {
                const LANES: usize = $w;
                #[inline(always)]
                fn splat(b: bool) -> Self {
                    let bits = f64::from_bits(if b { u64::MAX } else { 0 });
                    unsafe { $mask($set1(bits)) }
                }
                #[inline(always)]
                fn any(self) -> bool {
                    unsafe { $movemask(self.0) != 0 }
                }
                #[inline(always)]
                fn lane(self, i: usize) -> bool {
                    unsafe { ($movemask(self.0) >> i) & 1 == 1 }
                }
            }
            impl $ty {
                #[inline(always)]
                fn to_array(self) -> [f64; $w] {
                    unsafe { std::mem::transmute::<$reg, [f64; $w]>(self.0) }
                }
            }
            impl Simd for $ty {
                const W: usize = $w;
                type M = $mask;
                #[inline(always)]
                fn splat(x: f64) -> Self {
                    unsafe { $ty($set1(x)) }
                }
                #[inline(always)]
                fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
                    let a: [f64; $w] = std::array::from_fn(f);
                    unsafe { $ty(std::mem::transmute::<[f64; $w], $reg>(a)) }
                }
                #[inline(always)]
                fn lane(self, i: usize) -> f64 {
                    self.to_array()[i]
                }
                #[inline(always)]
                fn set_lane(&mut self, i: usize, x: f64) {
                    let mut a = self.to_array();
                    a[i] = x;
                    *self = $ty::from_fn(|j| a[j]);
                }
                #[inline(always)]
                fn sqrt(self) -> Self {
                    unsafe { $ty($sqrt(self.0)) }
                }
                #[inline(always)]
                fn abs(self) -> Self {
                    unsafe { $ty($andnot($set1(-0.0), self.0)) }
                }
                #[inline(always)]
                fn mul_add(self, a: Self, b: Self) -> Self {
                    unsafe { $ty($fmadd(self.0, a.0, b.0)) }
                }
                #[inline(always)]
                fn pos(self) -> Self {
                    // MAXPD(x, +0): x when x > +0, else the second operand (+0), also
                    // when x is NaN or ±0
                    unsafe { $ty($max(self.0, $zero())) }
                }
                #[inline(always)]
                fn greater(self, o: Self) -> Self {
                    // MAXPD(o, x): o when o > x, else the second operand (x)
                    unsafe { $ty($max(o.0, self.0)) }
                }
                #[inline(always)]
                fn max(self, o: Self) -> Self {
                    // f64::max(a, b) as lowered for x86-64: a NaN → b, else MAXSD(b, a),
                    // which is b when b > a and a otherwise (on ties and when b is NaN)
                    unsafe {
                        let m = $ty($max(o.0, self.0));
                        $ty::select($mask($unord(self.0, self.0)), o, m)
                    }
                }
                #[inline(always)]
                fn gt(self, o: Self) -> $mask {
                    unsafe { $mask($gt(self.0, o.0)) }
                }
                #[inline(always)]
                fn lt(self, o: Self) -> $mask {
                    unsafe { $mask($lt(self.0, o.0)) }
                }
                #[inline(always)]
                fn ge(self, o: Self) -> $mask {
                    unsafe { $mask($ge(self.0, o.0)) }
                }
                #[inline(always)]
                fn le(self, o: Self) -> $mask {
                    unsafe { $mask($le(self.0, o.0)) }
                }
                #[inline(always)]
                fn eq(self, o: Self) -> $mask {
                    unsafe { $mask($eq(self.0, o.0)) }
                }
                #[inline(always)]
                fn ne(self, o: Self) -> $mask {
                    unsafe { $mask($ne(self.0, o.0)) }
                }
                #[inline(always)]
                fn is_finite(self) -> $mask {
                    self.abs().lt($ty::splat(f64::INFINITY))
                }
                #[inline(always)]
                fn select($m: $mask, $a: Self, $b: Self) -> Self {
                    unsafe { $ty($select) }
                }
                #[inline(always)]
                fn keep(m: $mask, a: Self) -> Self {
                    unsafe { $ty($and(m.0, a.0)) }
                }
            }
        };
    }

    vector!(
        /// Four f64 lanes in one AVX register (only inside AVX2-compiled functions).
        F64x4, M4, __m256d, 4,
        set1: _mm256_set1_pd, add: _mm256_add_pd, sub: _mm256_sub_pd, mul: _mm256_mul_pd,
        div: _mm256_div_pd, and: _mm256_and_pd, or: _mm256_or_pd, xor: _mm256_xor_pd,
        andnot: _mm256_andnot_pd, sqrt: _mm256_sqrt_pd, max: _mm256_max_pd,
        fmadd: _mm256_fmadd_pd, zero: _mm256_setzero_pd, movemask: _mm256_movemask_pd, gt: _mm256_cmp_pd::<_CMP_GT_OQ>,
        lt: _mm256_cmp_pd::<_CMP_LT_OQ>, ge: _mm256_cmp_pd::<_CMP_GE_OQ>,
        le: _mm256_cmp_pd::<_CMP_LE_OQ>,
        eq: _mm256_cmp_pd::<_CMP_EQ_OQ>, ne: _mm256_cmp_pd::<_CMP_NEQ_UQ>,
        unord: _mm256_cmp_pd::<_CMP_UNORD_Q>,
        select: |m, a, b| _mm256_blendv_pd(b.0, a.0, m.0)
    );

    /// Eight f64 lanes in one AVX-512 register (only inside functions compiled with
    /// `#[target_feature(enable = "avx512f")]`, after `is_x86_feature_detected!("avx512f")`).
    /// Comparisons give a k-mask (one bit per lane); a select is a masked blend, which
    /// moves values without computing. AVX-512F alone has no floating-point bitwise
    /// instructions (those are AVX-512DQ): negation flips the sign bit with the integer
    /// XOR, and |x| is VPANDQ's `_mm512_abs_pd`.
    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct F64x8(__m512d);

    /// The mask of [`F64x8`]: bit i is lane i.
    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct M8(__mmask8);

    macro_rules! op8 {
        ($tr:ident, $f:ident, $i:ident) => {
            impl $tr for F64x8 {
                type Output = F64x8;
                #[inline(always)]
                fn $f(self, o: F64x8) -> F64x8 {
                    unsafe { F64x8($i(self.0, o.0)) }
                }
            }
        };
    }
    op8!(Add, add, _mm512_add_pd);
    op8!(Sub, sub, _mm512_sub_pd);
    op8!(Mul, mul, _mm512_mul_pd);
    op8!(Div, div, _mm512_div_pd);
    impl Neg for F64x8 {
        type Output = F64x8;
        #[inline(always)]
        fn neg(self) -> F64x8 {
            unsafe {
                let sign = _mm512_set1_epi64(i64::MIN);
                F64x8(_mm512_castsi512_pd(_mm512_xor_si512(
                    _mm512_castpd_si512(self.0),
                    sign,
                )))
            }
        }
    }
    impl BitAnd for M8 {
        type Output = M8;
        #[inline(always)]
        fn bitand(self, o: M8) -> M8 {
            M8(self.0 & o.0)
        }
    }
    impl BitOr for M8 {
        type Output = M8;
        #[inline(always)]
        fn bitor(self, o: M8) -> M8 {
            M8(self.0 | o.0)
        }
    }
    impl Not for M8 {
        type Output = M8;
        #[inline(always)]
        fn not(self) -> M8 {
            M8(!self.0)
        }
    }
    impl Mask for M8 {
        const LANES: usize = 8;
        #[inline(always)]
        fn splat(b: bool) -> Self {
            M8(if b { 0xff } else { 0 })
        }
        #[inline(always)]
        fn any(self) -> bool {
            self.0 != 0
        }
        #[inline(always)]
        fn lane(self, i: usize) -> bool {
            (self.0 >> i) & 1 == 1
        }
    }
    impl F64x8 {
        #[inline(always)]
        fn to_array(self) -> [f64; 8] {
            unsafe { std::mem::transmute::<__m512d, [f64; 8]>(self.0) }
        }
        #[inline(always)]
        fn cmp<const P: i32>(self, o: F64x8) -> M8 {
            unsafe { M8(_mm512_cmp_pd_mask::<P>(self.0, o.0)) }
        }
    }
    impl Simd for F64x8 {
        const W: usize = 8;
        type M = M8;
        #[inline(always)]
        fn splat(x: f64) -> Self {
            unsafe { F64x8(_mm512_set1_pd(x)) }
        }
        #[inline(always)]
        fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
            let a: [f64; 8] = std::array::from_fn(f);
            unsafe { F64x8(std::mem::transmute::<[f64; 8], __m512d>(a)) }
        }
        #[inline(always)]
        fn lane(self, i: usize) -> f64 {
            self.to_array()[i]
        }
        #[inline(always)]
        fn set_lane(&mut self, i: usize, x: f64) {
            let mut a = self.to_array();
            a[i] = x;
            *self = F64x8::from_fn(|j| a[j]);
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            unsafe { F64x8(_mm512_sqrt_pd(self.0)) }
        }
        #[inline(always)]
        fn abs(self) -> Self {
            unsafe { F64x8(_mm512_abs_pd(self.0)) }
        }
        #[inline(always)]
        fn mul_add(self, a: Self, b: Self) -> Self {
            unsafe { F64x8(_mm512_fmadd_pd(self.0, a.0, b.0)) }
        }
        #[inline(always)]
        fn pos(self) -> Self {
            // as F64x4::pos: MAXPD(x, +0)
            unsafe { F64x8(_mm512_max_pd(self.0, _mm512_setzero_pd())) }
        }
        #[inline(always)]
        fn greater(self, o: Self) -> Self {
            // as F64x4::greater: MAXPD(o, x)
            unsafe { F64x8(_mm512_max_pd(o.0, self.0)) }
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            // as F64x4::max: a NaN → b, else MAXPD(b, a)
            unsafe {
                let m = F64x8(_mm512_max_pd(o.0, self.0));
                F64x8::select(self.cmp::<_CMP_UNORD_Q>(self), o, m)
            }
        }
        #[inline(always)]
        fn gt(self, o: Self) -> M8 {
            self.cmp::<_CMP_GT_OQ>(o)
        }
        #[inline(always)]
        fn lt(self, o: Self) -> M8 {
            self.cmp::<_CMP_LT_OQ>(o)
        }
        #[inline(always)]
        fn ge(self, o: Self) -> M8 {
            self.cmp::<_CMP_GE_OQ>(o)
        }
        #[inline(always)]
        fn le(self, o: Self) -> M8 {
            self.cmp::<_CMP_LE_OQ>(o)
        }
        #[inline(always)]
        fn eq(self, o: Self) -> M8 {
            self.cmp::<_CMP_EQ_OQ>(o)
        }
        #[inline(always)]
        fn ne(self, o: Self) -> M8 {
            self.cmp::<_CMP_NEQ_UQ>(o)
        }
        #[inline(always)]
        fn is_finite(self) -> M8 {
            self.abs().lt(F64x8::splat(f64::INFINITY))
        }
        #[inline(always)]
        fn select(m: M8, a: Self, b: Self) -> Self {
            // lane i: bit i set → the second operand (a)
            unsafe { F64x8(_mm512_mask_blend_pd(m.0, b.0, a.0)) }
        }
        #[inline(always)]
        fn keep(m: M8, a: Self) -> Self {
            // lane i: bit i set → a, else +0
            unsafe { F64x8(_mm512_maskz_mov_pd(m.0, a.0)) }
        }
    }

    vector!(
        /// Two f64 lanes in one SSE2 register (every x86-64 processor). SSE2 has no
        /// blend instruction: a select is (m ∧ a) ∨ (¬m ∧ b), which moves bits only.
        F64x2, M2, __m128d, 2,
        set1: _mm_set1_pd, add: _mm_add_pd, sub: _mm_sub_pd, mul: _mm_mul_pd,
        div: _mm_div_pd, and: _mm_and_pd, or: _mm_or_pd, xor: _mm_xor_pd,
        andnot: _mm_andnot_pd, sqrt: _mm_sqrt_pd, max: _mm_max_pd,
        fmadd: _mm_fmadd_pd, zero: _mm_setzero_pd, movemask: _mm_movemask_pd, gt: _mm_cmpgt_pd, lt: _mm_cmplt_pd, ge: _mm_cmpge_pd,
        le: _mm_cmple_pd,
        eq: _mm_cmpeq_pd, ne: _mm_cmpneq_pd, unord: _mm_cmpunord_pd,
        select: |m, a, b| _mm_or_pd(_mm_and_pd(m.0, a.0), _mm_andnot_pd(m.0, b.0))
    );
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

    /// Every lane operation of a vector type against the f64 one, bit for bit (NaN for
    /// NaN), on all pairs of edge values (and, for the fused multiply-add, a third edge
    /// value), four or two pairs at once.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn check_lanes<V: Simd>() {
        let n = EDGE.len();
        for a0 in 0..n {
            let a = V::from_fn(|i| EDGE[(a0 + i) % n]);
            for b0 in 0..n {
                let b = V::from_fn(|i| EDGE[(b0 + 3 * i) % n]);
                let bits = |x: f64| x.to_bits();
                for c0 in 0..n {
                    let c = V::from_fn(|i| EDGE[(c0 + 5 * i) % n]);
                    for i in 0..V::W {
                        let (x, y, z) = (a.lane(i), b.lane(i), c.lane(i));
                        let v = a.mul_add(b, c).lane(i);
                        let s = x.mul_add(y, z);
                        assert!(
                            bits(v) == bits(s) || (v.is_nan() && s.is_nan()),
                            "mul_add({x}, {y}, {z}): {v} vs {s}"
                        );
                    }
                }
                for i in 0..V::W {
                    let (x, y) = (a.lane(i), b.lane(i));
                    // (NaN payloads may differ where the compiler commutes operands)
                    let same = |v: V, s: f64, what: &str| {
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
                    // (pos never gives NaN: compared bit for bit)
                    assert_eq!(bits(a.pos().lane(i)), bits(Simd::pos(x)), "pos({x})");
                    same(a.greater(b), Simd::greater(x, y), "greater");
                    if !x.is_nan() {
                        // (the property the statistics' running maximum relies on)
                        same(a.greater(b), x.max(y), "greater = max");
                    }
                    same(Simd::max(a, b), Simd::max(x, y), "max");
                    same(V::select(a.gt(b), a, b), if x > y { x } else { y }, "sel");
                    same(V::keep(a.gt(b), a), if x > y { x } else { 0.0 }, "keep");
                    same(
                        V::keep(!a.gt(b) & a.ne(b), a),
                        // (¬(x > y), NaN included)
                        if x.partial_cmp(&y) != Some(std::cmp::Ordering::Greater) && x != y {
                            x
                        } else {
                            0.0
                        },
                        "keep ¬∧",
                    );
                    assert_eq!(a.gt(b).lane(i), x > y);
                    assert_eq!(a.lt(b).lane(i), x < y);
                    assert_eq!(a.ge(b).lane(i), x >= y);
                    assert_eq!(a.le(b).lane(i), x <= y);
                    assert_eq!(a.eq(b).lane(i), x == y);
                    assert_eq!(a.ne(b).lane(i), x != y);
                    assert_eq!((!a.ne(b)).lane(i), x == y);
                    assert_eq!(a.is_finite().lane(i), x.is_finite());
                    assert!(V::M::splat(true).lane(i) && !V::M::splat(false).lane(i));
                    assert!(!(a.gt(b) & a.lt(b)).lane(i));
                    // (`x != y` would be wrong: it is true for NaN)
                    let ordered_ne = x.partial_cmp(&y).is_some_and(|o| o.is_ne());
                    assert_eq!((a.gt(b) | a.lt(b)).lane(i), ordered_ne);
                    assert_eq!(
                        (a.gt(b) | a.lt(b)).any(),
                        (0..V::W).any(|j| {
                            let (x, y) = (a.lane(j), b.lane(j));
                            x.partial_cmp(&y).is_some_and(|o| o.is_ne())
                        })
                    );
                }
            }
        }
        check_fused::<V>();
    }

    /// `mul_add` rounds once: (1 + 2⁻³⁰)(1 − 2⁻³⁰) − 1 is −2⁻⁶⁰ fused and 0 when the
    /// product is rounded first (then added), in every lane.
    #[inline(always)]
    fn check_fused<V: Simd>() {
        let e = 2f64.powi(-30);
        let (a, b, c) = (V::splat(1.0 + e), V::splat(1.0 - e), V::splat(-1.0));
        for i in 0..V::W {
            assert_eq!(a.mul_add(b, c).lane(i), -(e * e), "lane {i} is not fused");
            assert_eq!((a * b + c).lane(i), 0.0);
        }
    }

    /// The scalar reference's `mul_add` (the C library's `fma` in this test build, which
    /// is compiled without FMA) is fused too.
    #[test]
    fn scalar_mul_add_is_fused() {
        check_fused::<f64>();
    }

    /// The FMA instruction (a function compiled with FMA) and the C library's `fma` (this
    /// test build, compiled without it: what a processor without FMA runs) give the same
    /// bits on every triple of edge values.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn fma_instruction_is_the_library_fma() {
        if !std::arch::is_x86_feature_detected!("fma") {
            eprintln!("SKIPPED: no FMA on this processor, only the library's fma runs here");
            return;
        }
        #[target_feature(enable = "fma")]
        fn fused(x: f64, y: f64, z: f64) -> f64 {
            x.mul_add(y, z)
        }
        for &x in &EDGE {
            for &y in &EDGE {
                for &z in &EDGE {
                    let lib = std::hint::black_box(x).mul_add(y, z);
                    // SAFETY: FMA detected above
                    let ins = unsafe { fused(x, y, z) };
                    assert!(
                        lib.to_bits() == ins.to_bits() || (lib.is_nan() && ins.is_nan()),
                        "fma({x}, {y}, {z}): library {lib}, instruction {ins}"
                    );
                }
            }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn sse2_lanes_are_the_scalar_operations() {
        if !std::arch::is_x86_feature_detected!("fma") {
            eprintln!("SKIPPED: no FMA on this processor, the 2-lane operations were not compared");
            return;
        }
        #[target_feature(enable = "fma")]
        fn check() {
            check_lanes::<F64x2>();
        }
        // SAFETY: FMA detected above
        unsafe { check() }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_lanes_are_the_scalar_operations() {
        if !(std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma"))
        {
            eprintln!(
                "SKIPPED: no AVX2 and FMA on this processor, the 4-lane operations were not compared"
            );
            return;
        }
        #[target_feature(enable = "avx2,fma")]
        fn check() {
            check_lanes::<F64x4>();
        }
        // SAFETY: AVX2 and FMA detected above
        unsafe { check() }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx512_lanes_are_the_scalar_operations() {
        if !(std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("fma"))
        {
            eprintln!(
                "SKIPPED: no AVX-512F on this processor, the 8-lane operations were not compared"
            );
            return;
        }
        #[target_feature(enable = "avx512f,fma")]
        fn check() {
            check_lanes::<F64x8>();
            check_lanes::<X2<F64x8>>();
        }
        // SAFETY: AVX-512F and FMA detected above
        unsafe { check() }
    }

    /// Two interleaved groups are lane for lane the scalar operations (SSE2 halves, and
    /// one-lane halves).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn interleaved_lanes_are_the_scalar_operations() {
        if !std::arch::is_x86_feature_detected!("fma") {
            eprintln!("SKIPPED: no FMA on this processor, the interleaved lanes were not compared");
            return;
        }
        #[target_feature(enable = "fma")]
        fn check() {
            check_lanes::<X2<F64x2>>();
            check_lanes::<X2<X2<F64x2>>>();
            check_lanes::<X2<f64>>();
        }
        // SAFETY: FMA detected above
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
