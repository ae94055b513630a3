//! Sparse linear algebra for the iterative solvers: CSR matrices with
//! deterministic parallel products, smoothed-aggregation algebraic multigrid,
//! preconditioned conjugate gradients and the progress test of iterations.

pub mod amg;
pub mod cg;
pub mod csr;
pub mod progress;

pub use amg::{Amg, AmgError, AmgOptions, AmgStats};
pub use cg::{block_pcg, pcg, CgOutcome, Preconditioner};
pub use csr::CsrMatrix;
pub use progress::Halving;
