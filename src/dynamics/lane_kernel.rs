//! The lane kernels a batch of samples can run on (scalar, SSE2, AVX2, AVX-512F, one or
//! two interleaved groups): which this processor runs, their widths and names. The run
//! picks one ([`LaneKernel::best`], or the run's own choice) and passes it down; nothing
//! here is remembered for the process.

/// Samples simulated together in one call of the lane kernel by [`super::simulate_batch`] (a
/// multiple of every [`LaneKernel`] width).
pub const BATCH: usize = 16;

/// The lane kernels a batch can run on. Every one gives the same results bit for bit;
/// they differ in speed only.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LaneKernel {
    /// One sample at a time ([`super::simulate`]).
    Scalar,
    /// Two samples side by side in SSE2 registers (every x86-64 processor).
    Sse2,
    /// Four samples side by side in AVX registers (x86-64 with AVX2, detected at run time).
    Avx2,
    /// Two groups of four AVX lanes interleaved in one loop (8 samples).
    Avx2x2,
    /// Eight samples side by side in AVX-512 registers (x86-64 with AVX-512F, detected at
    /// run time).
    Avx512,
    /// Two groups of eight AVX-512 lanes interleaved in one loop (16 samples).
    Avx512x2,
}

impl LaneKernel {
    /// Every kernel, narrowest first.
    pub const ALL: [LaneKernel; 6] = [
        LaneKernel::Scalar,
        LaneKernel::Sse2,
        LaneKernel::Avx2,
        LaneKernel::Avx2x2,
        LaneKernel::Avx512,
        LaneKernel::Avx512x2,
    ];

    /// The fastest kernel this processor runs (measured with `wearwork bench`: on a Xeon
    /// with AVX-512, two interleaved 8-lane groups; with AVX2 only, two 4-lane groups).
    pub fn best() -> Self {
        [
            LaneKernel::Avx512x2,
            LaneKernel::Avx512,
            LaneKernel::Avx2x2,
            LaneKernel::Avx2,
            LaneKernel::Sse2,
        ]
        .into_iter()
        .find(|k| k.available())
        .unwrap_or(LaneKernel::Scalar)
    }

    /// The instruction sets in order of width: scalar 0, SSE2 1, AVX2 2, AVX-512F 3.
    pub fn isa_rank(self) -> u8 {
        match self {
            LaneKernel::Scalar => 0,
            LaneKernel::Sse2 => 1,
            LaneKernel::Avx2 | LaneKernel::Avx2x2 => 2,
            LaneKernel::Avx512 | LaneKernel::Avx512x2 => 3,
        }
    }

    /// Whether this processor runs it.
    pub fn available(self) -> bool {
        match self {
            LaneKernel::Scalar => true,
            LaneKernel::Sse2 => cfg!(target_arch = "x86_64"),
            #[cfg(target_arch = "x86_64")]
            LaneKernel::Avx2 | LaneKernel::Avx2x2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            LaneKernel::Avx512 | LaneKernel::Avx512x2 => {
                std::arch::is_x86_feature_detected!("avx512f")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// Samples per group.
    pub fn width(self) -> usize {
        match self {
            LaneKernel::Scalar => 1,
            LaneKernel::Sse2 => 2,
            LaneKernel::Avx2 => 4,
            LaneKernel::Avx2x2 | LaneKernel::Avx512 => 8,
            LaneKernel::Avx512x2 => 16,
        }
    }

    /// The instruction set it runs on ("scalar", "SSE2", "AVX2", "AVX-512F").
    pub fn isa(self) -> &'static str {
        match self {
            LaneKernel::Scalar => "scalar",
            LaneKernel::Sse2 => "SSE2",
            LaneKernel::Avx2 | LaneKernel::Avx2x2 => "AVX2",
            LaneKernel::Avx512 | LaneKernel::Avx512x2 => "AVX-512F",
        }
    }

    /// Name for messages and the benchmark ("scalar", "SSE2 (2 lanes)", "AVX2 (4 lanes)",
    /// "AVX2 (2×4 lanes)", "AVX-512F (8 lanes)", "AVX-512F (2×8 lanes)").
    pub fn name(self) -> &'static str {
        match self {
            LaneKernel::Scalar => "scalar",
            LaneKernel::Sse2 => "SSE2 (2 lanes)",
            LaneKernel::Avx2 => "AVX2 (4 lanes)",
            LaneKernel::Avx2x2 => "AVX2 (2×4 lanes)",
            LaneKernel::Avx512 => "AVX-512F (8 lanes)",
            LaneKernel::Avx512x2 => "AVX-512F (2×8 lanes)",
        }
    }
}
