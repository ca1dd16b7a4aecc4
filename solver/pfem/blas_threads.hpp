#pragma once
// The BLAS under CHOLMOD's supernodal factorisation runs threads of its own.
// Debian's default libblas.so.3 is OpenBLAS, which starts one thread per core
// whatever the run's --threads says; these set and read its count, through
// the symbols it exports, so that any other BLAS (reference, BLIS, MKL) still
// works and is left as it is. Either call loads CHOLMOD, and the BLAS with
// it, if no factorisation has yet (cholmod_library.hpp).

namespace millsim::pfem {

// Sets the BLAS's thread count if the loaded BLAS is OpenBLAS; returns
// whether it is.
bool set_blas_threads(int threads);

// The loaded BLAS's thread count, or 0 where it cannot say (not OpenBLAS).
int blas_threads();

}  // namespace millsim::pfem
