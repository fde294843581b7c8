//! Run-time choice of the vector instructions for the batched kernels ([`crate::batch`]).
//!
//! The portable build targets the baseline of its target (SSE2 on x86-64), so the compiler
//! vectorises the lane loops of [`Batch`](crate::batch::Batch) two `f64` lanes per
//! instruction. On a CPU that has them, the same kernels also run compiled for AVX2 (four
//! lanes, 256-bit `ymm` registers) or AVX-512 (eight lanes, 512-bit `zmm` registers). The
//! kernel bodies are plain Rust marked `#[inline(always)]`; [`run`] calls them inside a function
//! compiled with the target features of the chosen [`Path`] (through the `pulp` crate, whose
//! checked tokens `pulp::x86::V3` and `V4` keep this crate free of `unsafe`), so each path is the
//! same source auto-vectorised with wider registers. Only these kernels are compiled per path:
//! the single-trajectory [`Rk4`](crate::integrate::Rk4) and everything else keep the portable
//! build.
//!
//! **Bit for bit on every path.** The kernels perform the same operations in the same order on
//! every path, and Rust never contracts `a * b + c` into a fused multiply-add (even where the
//! target features include FMA), so every path gives the same bits as the portable one and as
//! [`Rk4::step`](crate::integrate::Rk4::step).
//!
//! # The paths
//!
//! | [`Path`] | name | instructions | needs |
//! |---|---|---|---|
//! | [`Path::Sse2`] | `sse2` | the portable build: SSE2 on x86-64, the target's baseline elsewhere | nothing |
//! | [`Path::Avx2`] | `avx2` | x86-64-v3: AVX, AVX2, FMA, BMI1/2, LZCNT (`pulp::x86::V3`) | x86-64, `std` |
//! | [`Path::Avx512`] | `avx512` | x86-64-v4: the above and AVX-512 F, BW, CD, DQ, VL (`pulp::x86::V4`) | x86-64, `std` |
//!
//! [`supported`] lists the paths this CPU and build can run; [`selected`] is the one a new
//! batch uses: the widest supported path, detected once per process, unless the environment
//! variable **`SWEPTWING_SIMD`** names another one.
//!
//! # `SWEPTWING_SIMD`
//!
//! `SWEPTWING_SIMD=sse2`, `avx2` or `avx512` (case-insensitive, surrounding blanks ignored)
//! forces that path for every batch created afterwards, for benchmarks and for checking one
//! path against another. It is read once, the first time [`selected`] is called. An unset or
//! empty variable means detection. A value that names no path, or a path this CPU or build
//! cannot run, never panics: it is ignored and detection chooses, and [`selection`] says so
//! ([`Choice::Ignored`] with the reason). A batch can also be switched to a given path with
//! [`Batch::set_simd`](crate::batch::Batch::set_simd), which refuses an unsupported one
//! with [`PathError::Unsupported`].
//!
//! # Without `std`
//!
//! Detecting CPU features needs `std` here: without the `std` feature, `pulp` is not linked,
//! [`supported`] is `[Sse2]`, and every kernel runs the portable build.
//!
//! # Routing another kernel
//!
//! A batch kernel is an `#[inline(always)]` function over the lanes; one line in a method of
//! [`Batch`](crate::batch::Batch) runs it on the batch's path:
//!
//! ```text
//! simd::run(self.simd, #[inline(always)] || self.l.my_kernel(args))
//! ```
//!
//! Both `#[inline(always)]` matter: without them LLVM may keep the kernel (or the closure) as a
//! function of its own, compiled without the path's target features, and every path runs SSE2
//! code (still correct, only slow). Check with `objdump -d`: the kernel's arithmetic belongs
//! inside `pulp::x86::v3::V3::vectorize::imp_fastcall` (`ymm` registers) and
//! `pulp::x86::v4::V4::vectorize::imp_fastcall` (`zmm` registers for 8 lanes or more; 4 lanes
//! fit in `ymm`).

use core::fmt;
use core::str::FromStr;

/// Name of the environment variable that forces a [`Path`] (see the module documentation).
pub const ENV_VAR: &str = "SWEPTWING_SIMD";

/// A set of vector instructions the batched kernels can be compiled for, narrowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Path {
    /// The portable build: SSE2 on x86-64 (two `f64` per instruction), the baseline elsewhere.
    Sse2,
    /// x86-64-v3: AVX2 and friends, 256-bit registers (four `f64` per instruction).
    Avx2,
    /// x86-64-v4: AVX-512, 512-bit registers (eight `f64` per instruction).
    Avx512,
}

impl Path {
    /// Every path, narrowest first.
    pub const ALL: [Path; 3] = [Path::Sse2, Path::Avx2, Path::Avx512];

    /// The name `SWEPTWING_SIMD` and [`FromStr`] accept: `sse2`, `avx2` or `avx512`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Path::Sse2 => "sse2",
            Path::Avx2 => "avx2",
            Path::Avx512 => "avx512",
        }
    }

    /// Whether this CPU and build can run the path (the CPU check is cached by `pulp`).
    pub fn is_supported(self) -> bool {
        match self {
            Path::Sse2 => true,
            #[cfg(all(feature = "std", target_arch = "x86_64"))]
            Path::Avx2 => pulp::x86::V3::is_available(),
            #[cfg(all(feature = "std", target_arch = "x86_64"))]
            Path::Avx512 => pulp::x86::V4::is_available(),
            #[cfg(not(all(feature = "std", target_arch = "x86_64")))]
            Path::Avx2 | Path::Avx512 => false,
        }
    }
}

impl fmt::Display for Path {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Path {
    type Err = PathError;

    /// Parses `sse2`, `avx2` or `avx512`, ignoring case and surrounding blanks.
    fn from_str(s: &str) -> Result<Self, PathError> {
        let s = s.trim();
        Path::ALL.into_iter().find(|p| p.as_str().eq_ignore_ascii_case(s)).ok_or(PathError::Unknown)
    }
}

/// Why a [`Path`] could not be had.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PathError {
    /// The text names no path.
    #[error("unknown SIMD path: give sse2, avx2 or avx512")]
    Unknown,
    /// The path needs instructions this CPU lacks, or a build with `std` on x86-64.
    #[error("SIMD path {0} is not supported on this CPU or build")]
    Unsupported(Path),
}

/// The paths this CPU and build can run, narrowest first: `[Sse2]`, `[Sse2, Avx2]` or all
/// three (a CPU with the x86-64-v4 features has all of x86-64-v3 too).
pub fn supported() -> &'static [Path] {
    let n = Path::ALL.iter().take_while(|p| p.is_supported()).count();
    &Path::ALL[..n]
}

/// The widest path [`supported`] lists.
pub fn detected() -> Path {
    supported().last().copied().unwrap_or(Path::Sse2)
}

/// How [`selected`] came about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Choice {
    /// `SWEPTWING_SIMD` unset or empty: the widest supported path.
    Detected,
    /// `SWEPTWING_SIMD` named this supported path.
    Forced,
    /// `SWEPTWING_SIMD` was set but not usable (the reason), so detection chose.
    Ignored(PathError),
}

/// The path new batches use and how it was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Selection {
    /// The path.
    pub path: Path,
    /// Detected, forced by `SWEPTWING_SIMD`, or the variable ignored.
    pub choice: Choice,
}

impl Selection {
    /// The selection for the value of `SWEPTWING_SIMD` (`None`: unset): the named path when it
    /// is supported, otherwise the [`detected`] one.
    pub fn from_request(request: Option<&str>) -> Self {
        let request = request.map(str::trim).filter(|s| !s.is_empty());
        let Some(text) = request else {
            return Self { path: detected(), choice: Choice::Detected };
        };
        match text.parse::<Path>() {
            Ok(p) if p.is_supported() => Self { path: p, choice: Choice::Forced },
            Ok(p) => Self { path: detected(), choice: Choice::Ignored(PathError::Unsupported(p)) },
            Err(e) => Self { path: detected(), choice: Choice::Ignored(e) },
        }
    }
}

/// The path new batches use, with how it was chosen: read from `SWEPTWING_SIMD` and the CPU
/// once per process (cached), see the module documentation.
#[cfg(feature = "std")]
pub fn selection() -> Selection {
    static SELECTION: std::sync::OnceLock<Selection> = std::sync::OnceLock::new();
    *SELECTION.get_or_init(|| {
        let var = std::env::var_os(ENV_VAR);
        // A value that is not Unicode names no path.
        let text = var.as_ref().map(|v| v.to_str().unwrap_or("\u{fffd}"));
        Selection::from_request(text)
    })
}

/// The path new batches use: always the portable one without `std`.
#[cfg(not(feature = "std"))]
pub fn selection() -> Selection {
    Selection { path: Path::Sse2, choice: Choice::Detected }
}

/// The path new batches use ([`selection`]`().path`).
pub fn selected() -> Path {
    selection().path
}

/// Runs `kernel` compiled for `path`: inside a function with that path's target features, into
/// which `kernel` (a closure marked `#[inline(always)]`) and the `#[inline(always)]` functions
/// it calls are inlined, so the compiler vectorises them with that path's registers. A path this CPU or build cannot run (see
/// [`Path::is_supported`]) falls back to the widest narrower one that it can, down to the
/// portable build, so this never executes an instruction the CPU lacks.
#[inline(always)]
pub fn run<R>(path: Path, kernel: impl FnOnce() -> R) -> R {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    {
        if path >= Path::Avx512
            && let Some(simd) = pulp::x86::V4::try_new()
        {
            return simd.vectorize(kernel);
        }
        if path >= Path::Avx2
            && let Some(simd) = pulp::x86::V3::try_new()
        {
            return simd.vectorize(kernel);
        }
    }
    #[cfg(not(all(feature = "std", target_arch = "x86_64")))]
    let _ = path;
    kernel()
}
