#pragma once
/// \file Process-wide start of MPI and hypre for the AMG backend.
///
/// Debian's hypre is built with MPI (no sequential build is packaged), so MPI must be running
/// before any hypre call. pore2field runs on one rank and gives hypre MPI_COMM_SELF. MPI and
/// hypre are inherently process-global, the one exception to "no global state"
/// (docs/code_map.md "Conventions"): they are started lazily, once, by the first AMG solver, and never by
/// a program that uses only CHOLMOD.

namespace p2f::linalg::detail {

/// Starts MPI (MPI_Init_thread, MPI_THREAD_SERIALIZED, unless the program already did) and
/// hypre (HYPRE_Init) once per process, and registers their finalisation at exit (MPI only
/// when started here). Thread-safe. Throws RunError when MPI cannot be started or was already
/// finalised.
void ensure_hypre_runtime();

}  // namespace p2f::linalg::detail
