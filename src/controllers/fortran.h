// Internal: the Fortran routines the controllers call (LAPACK via lapack.h, SLICOT declared here).
// Fortran passes everything by pointer; CHARACTER arguments carry hidden lengths at the end
// (gfortran convention, size_t), LOGICAL is a 4-byte int.
#pragma once
#include <lapack.h>

#include <cstddef>

extern "C" {

// SLICOT SB02OD (release 5.0): continuous/discrete ARE by the deflating-subspace method on the
// extended (2n+m) pencil; X solves Q + A'X + XA - (L+XB) R^-1 (L+XB)' = 0 for DICO = 'C'.
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo,
             const char* jobl, const char* sort, const int* n, const int* m, const int* p,
             const double* a, const int* lda, const double* b, const int* ldb, const double* q,
             const int* ldq, const double* r, const int* ldr, const double* l, const int* ldl,
             double* rcond, double* x, const int* ldx, double* alfar, double* alfai, double* beta,
             double* s, const int* lds, double* t, const int* ldt, double* u, const int* ldu,
             const double* tol, int* iwork, double* dwork, const int* ldwork, int* bwork, int* info,
             std::size_t, std::size_t, std::size_t, std::size_t, std::size_t, std::size_t);
}
