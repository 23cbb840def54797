/* The spectral radius of a small real matrix that is nearly diagonally
 * similar to a symmetric one, with a certificate that no other eigenvalue is
 * larger in modulus, or a refusal (then hqr.h computes it).
 *
 * The segregation Jacobian of the thesis form is such a matrix: its
 * off-diagonal entries J_ik = phi_i (B_ik - B_in)/C pair up with equal signs,
 * and for a B of the form f_i - f_k it would be exactly similar to a
 * symmetric matrix. For the size-ratio laws it is close: after the diagonal
 * scaling, the skew part is below 1 % of the dominant eigenvalue, far inside
 * the gap to the next one. */
#ifndef SC_DOMINANT_H
#define SC_DOMINANT_H

/* max |lambda| of the k x k column-major matrix A (not modified), 3 <= k <=
 * 16, when it can be certified as below; a negative value otherwise.
 *
 * With J' = D^-1 A D (D diagonal, from the ratios J_ir / J_ri), S and N its
 * symmetric and skew parts and eps >= ||N||_F plus the round-off of each
 * step: every eigenvalue of A lies within eps of one of S (Bauer-Fike, S
 * normal), and a group of S's eigenvalues whose eps-discs are apart from
 * the others' holds as many of A's. S's eigenvalues are counted by Sturm
 * sequences of its tridiagonal form. Accepted when the extreme eigenvalue
 * of S of largest modulus, s, is 4 eps from the others (so its disc is
 * apart from theirs) and every other disc lies inside |z| < |s| - eps:
 * then A has exactly one
 * eigenvalue in that disc, real (complex ones come in pairs), and it is the
 * one of largest modulus. It is computed by two-sided inverse iteration on
 * J' shifted at s (the Rayleigh quotient y^T J' x / y^T x, converged to a
 * few ulps). */
double sc_dominant_spectral_radius(int k, const double *A);

#endif
