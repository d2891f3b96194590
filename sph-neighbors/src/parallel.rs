//! The grain of the parallel loops over particles, shared by every crate above this one.
//!
//! A parallel loop that splits its range hands work to other threads. From a thread outside
//! rayon's pool (a program's main thread, a test's thread) each such loop is injected into the
//! pool while the caller waits, which costs tens of microseconds. A scene of a few hundred
//! particles runs dozens of loops per step of a few microseconds each, so the handoffs would
//! cost more than the work. Measured on a Bingham channel of 480 fluid particles (the
//! `rheology_channel` tests' lower resolution, 0.3 s, run by a throwaway copy of that test):
//! 17.2 s on two threads with the loops split freely, 10.2 s inside a one-thread pool, and
//! 10.9 s on two threads with this grain.
//!
//! Loops over particles therefore never give a task fewer than [`CHUNK`] particles
//! (`with_min_len`): a loop over fewer than `2 CHUNK` particles is not split and runs on the
//! calling thread. Loops over fixed blocks of `CHUNK` particles (the deterministic sums and the
//! per-pair fills of `sph-solvers`) run on the calling thread up to one block.
//!
//! The grain changes no result: every per-particle loop writes each particle's values alone,
//! and the reductions are exact (a minimum, a maximum, an integer count) or go over fixed
//! blocks of this size in order (`sph_solvers::parallel::deterministic_sum`).

/// Fewest particles per task of a parallel loop over particles (see the [module](self)).
pub const CHUNK: usize = 1024;
