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
      "leak:libfontconfig.so\n";
}

}  // extern "C"
