// Default run-time options of the sanitizers, linked into the executables of a sanitized build
// (HYBRIDNAV_SANITIZE; cmake/HybridnavSanitizers.cmake), so that tests and commands run by
// hand behave alike. ASAN_OPTIONS, LSAN_OPTIONS and UBSAN_OPTIONS given in the environment
// still take precedence.

extern "C" {

// Allocations are unwound without frame pointers: the suppressions below name OMPL functions,
// which appear in a leak's stack only that way (Debian builds libompl without frame pointers).
const char* __asan_default_options() {
  return "fast_unwind_on_malloc=0";
}

// The table of suppressions used is not printed: a command's stderr stays the one line a bad
// input gets (the CLI tests count the lines).
const char* __lsan_default_options() {
  return "print_suppressions=0";
}

const char* __ubsan_default_options() {
  return "print_stacktrace=1:halt_on_error=1";
}

// Third-party leaks only: each entry names the third-party function or library that makes an
// allocation and never frees it (hybridnav frames further down the stack do not matter).
const char* __lsan_default_suppressions() {
  return
      // OMPL 1.5 (libompl.so.16): SST::monteCarloProp allocates a state for every propagation
      // that SST neither keeps in its tree nor frees.
      "leak:ompl::geometric::SST::monteCarloProp\n"
      // OMPL 1.5: OrderedInfSampler keeps the states of a sample batch in its queue, and its
      // destructor does not free those not yet handed out.
      "leak:ompl::base::OrderedInfSampler::createBatch\n"
      // fontconfig (reached through cairo's text drawing) keeps its configuration and font
      // caches for the life of the process.
      "leak:libfontconfig.so\n"
      // OpenMPI 4.1 (train --workers mpi under mpirun): MPI_Init and MPI_Finalize leave the
      // run-time's and its components' allocations (ORTE, OPAL, hwloc, libevent) behind.
      "leak:ompi_mpi_init\n"
      "leak:ompi_mpi_finalize\n"
      "leak:orte_init\n"
      "leak:orte_finalize\n"
      "leak:event_base_loop\n"
      "leak:libmpi.so\n"
      "leak:libopen-rte.so\n"
      "leak:libopen-pal.so\n"
      "leak:libhwloc.so\n";
}

}  // extern "C"
