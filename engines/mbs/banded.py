"""LU kernels of the iteration matrix in the layout of ``structure.Layout``: bordered band or dense.

The unknowns (coordinates, then multipliers) are permuted to ``pos``: the first ``nb`` form the
band block ``B`` (``kl`` sub-, ``ku`` super-diagonals), the last ``k`` the border, so that

    P S P^T = [[B, C], [D, E]],   B (nb, nb) banded,  C (nb, k),  D (k, nb),  E (k, k) dense.

Factorization: ``B = L U`` with partial pivoting inside the band (LAPACK ``dgbtf2``; ``AB`` is
the transpose of ``dgbtrf``'s storage, ``A[i, j]`` at ``AB[j, kl + ku + i - j]``, so that a column
is contiguous in C order; the first ``kl`` entries of a column hold the fill-in of the row
exchanges), ``C <- B^-1 C``, then the Schur complement ``E <- E - D C`` by dense LU with
partial pivoting. Solve: ``y = B^-1 b1``, ``x2 = E^-1 (b2 - D y)``, ``x1 = y - C x2``. The
dense layout is ``nb = 0``, ``k = N``, ``pos`` the identity: plain dense LU with partial
pivoting, the very arithmetic of the former dense path.

Cost with a bandwidth ``w = kl + ku`` and border ``k``: factorization ``O(nb kl w + nb k w + k^3)``,
solve ``O(nb (kl + w) + nb k + k^2)``, against ``O(N^3)`` and ``O(N^2)`` dense.

The functions are plain Python loops on numpy arrays: ``compiled.py`` registers them with numba's
``register_jitable`` and inlines them in the compiled loop; interpreted they are slow (tests only);
the numpy path does the same factorization with LAPACK (``structure.factorize``).
"""

from __future__ import annotations

import math

from .constants import SINGULAR_RCOND

# Entries of the integer layout row ``lay``.
LAY_NB = 0  # size of the band block
LAY_KL = 1  # sub-diagonals
LAY_KU = 2  # super-diagonals
LAY_K = 3  # size of the border
LAY_SIZE = 4


def dense_factor(A, k, piv):
    """In-place LU with partial pivoting of ``A[:k, :k]``; return ``(ok, smallest, biggest)`` pivot
    magnitude (ok False at a zero or non-finite pivot)."""
    biggest = 0.0
    smallest = math.inf
    for c in range(k):
        p = c
        best = abs(A[c, c])
        for i in range(c + 1, k):
            if abs(A[i, c]) > best:
                best = abs(A[i, c])
                p = i
        piv[c] = p
        if p != c:
            for j in range(k):
                tmp = A[c, j]
                A[c, j] = A[p, j]
                A[p, j] = tmp
        pivot = A[c, c]
        if pivot == 0.0 or not math.isfinite(pivot):
            return False, 0.0, biggest
        biggest = max(biggest, abs(pivot))
        smallest = min(smallest, abs(pivot))
        for i in range(c + 1, k):
            f = A[i, c] / pivot
            A[i, c] = f
            if f != 0.0:
                for j in range(c + 1, k):
                    A[i, j] -= f * A[c, j]
    return True, smallest, biggest


def dense_solve(LU, k, piv, b):
    """Solve in place ``A x = b`` (``b`` of length k) with the factors of ``dense_factor``."""
    for c in range(k):
        p = piv[c]
        if p != c:
            tmp = b[c]
            b[c] = b[p]
            b[p] = tmp
    for i in range(k):
        s = b[i]
        for j in range(i):
            s -= LU[i, j] * b[j]
        b[i] = s
    for i in range(k - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, k):
            s -= LU[i, j] * b[j]
        b[i] = s / LU[i, i]


def band_factor(AB, nb, kl, ku, piv):
    """In-place band LU with partial pivoting (``dgbtf2``); return ``(ok, smallest, biggest)``."""
    kv = kl + ku
    biggest = 0.0
    smallest = math.inf
    ju = 0  # last column touched by the row exchanges so far
    for j in range(nb):
        km = min(kl, nb - 1 - j)
        p = 0
        best = abs(AB[j, kv])
        for i in range(1, km + 1):
            if abs(AB[j, kv + i]) > best:
                best = abs(AB[j, kv + i])
                p = i
        piv[j] = j + p
        pivot = AB[j, kv + p]
        if pivot == 0.0 or not math.isfinite(pivot):
            return False, 0.0, biggest
        biggest = max(biggest, abs(pivot))
        smallest = min(smallest, abs(pivot))
        ju = max(ju, min(j + ku + p, nb - 1))
        if p != 0:
            for c in range(j, ju + 1):
                tmp = AB[c, kv + j - c]
                AB[c, kv + j - c] = AB[c, kv + j + p - c]
                AB[c, kv + j + p - c] = tmp
        for i in range(1, km + 1):
            AB[j, kv + i] /= pivot
        for c in range(j + 1, ju + 1):
            f = AB[c, kv + j - c]
            if f != 0.0:
                for i in range(1, km + 1):
                    AB[c, kv + j + i - c] -= AB[j, kv + i] * f
    return True, smallest, biggest


def band_solve(AB, nb, kl, ku, piv, b):
    """Solve in place ``B x = b`` (``b`` of length nb) with the factors of ``band_factor``."""
    kv = kl + ku
    for j in range(nb - 1):
        p = piv[j]
        if p != j:
            tmp = b[j]
            b[j] = b[p]
            b[p] = tmp
        bj = b[j]
        if bj != 0.0:
            for i in range(1, min(kl, nb - 1 - j) + 1):
                b[j + i] -= AB[j, kv + i] * bj
    for j in range(nb - 1, -1, -1):
        bj = b[j] / AB[j, kv]
        b[j] = bj
        if bj != 0.0:
            for i in range(max(0, j - kv), j):
                b[i] -= AB[j, kv + i - j] * bj


def clear(AB, C, D, E, lay):
    """Zero the storage of one matrix in the layout ``lay``."""
    k = lay[LAY_K]
    if lay[LAY_NB] > 0:
        AB[:, :] = 0.0
        C[:, :] = 0.0
        D[:, :] = 0.0
    for i in range(k):
        for j in range(k):
            E[i, j] = 0.0


def add_entry(AB, C, D, E, pos, lay, i, j, value):
    """``S[i, j] += value`` for the unknowns i, j in the original order (the pattern of
    ``structure.iteration_pattern`` guarantees that band entries lie in the band)."""
    nb = lay[LAY_NB]
    pi = pos[i]
    pj = pos[j]
    if pi < nb:
        if pj < nb:
            AB[pj, lay[LAY_KL] + lay[LAY_KU] + pi - pj] += value
        else:
            C[pi, pj - nb] += value
    elif pj < nb:
        D[pi - nb, pj] += value
    else:
        E[pi - nb, pj - nb] += value


def bordered_factor(AB, C, D, E, lay, piv, work):
    """Factorize in place (module docstring); False if a pivot is zero, non-finite or below
    ``SINGULAR_RCOND`` times the biggest one. ``piv`` (N,), ``work`` (N,) scratch."""
    nb, kl, ku, k = lay[LAY_NB], lay[LAY_KL], lay[LAY_KU], lay[LAY_K]
    smallest = math.inf
    biggest = 0.0
    if nb > 0:
        ok, smallest, biggest = band_factor(AB, nb, kl, ku, piv)
        if not ok:
            return False
        col = work[:nb]
        for c in range(k):
            for i in range(nb):
                col[i] = C[i, c]
            band_solve(AB, nb, kl, ku, piv, col)
            for i in range(nb):
                C[i, c] = col[i]
        for r in range(k):
            for i in range(nb):
                d = D[r, i]
                if d != 0.0:
                    for c in range(k):
                        E[r, c] -= d * C[i, c]
    if k > 0:
        ok, small_e, big_e = dense_factor(E, k, piv[nb:])
        if not ok:
            return False
        smallest = min(smallest, small_e)
        biggest = max(biggest, big_e)
    return smallest > SINGULAR_RCOND * biggest


def bordered_solve(AB, C, D, E, lay, pos, piv, b, work):
    """Solve in place ``S x = b`` (original order) with the factors of ``bordered_factor``."""
    nb, kl, ku, k = lay[LAY_NB], lay[LAY_KL], lay[LAY_KU], lay[LAY_K]
    N = b.shape[0]
    for i in range(N):
        work[pos[i]] = b[i]
    if nb > 0:
        band_solve(AB, nb, kl, ku, piv, work[:nb])
    if k > 0:
        for r in range(k):
            s = 0.0
            for i in range(nb):
                s += D[r, i] * work[i]
            work[nb + r] -= s
        dense_solve(E, k, piv[nb:], work[nb:])
        for i in range(nb):
            s = 0.0
            for c in range(k):
                s += C[i, c] * work[nb + c]
            work[i] -= s
    for i in range(N):
        b[i] = work[pos[i]]


def set_dense(pos, lay):
    """Switch a layout to dense in place (the fallback when the band block is singular)."""
    N = pos.shape[0]
    for i in range(N):
        pos[i] = i
    lay[LAY_NB] = 0
    lay[LAY_KL] = 0
    lay[LAY_KU] = 0
    lay[LAY_K] = N
