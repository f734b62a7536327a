#!/usr/bin/env python3
"""Generate `crates/core/src/integrate/step_nodes.rs`'s table: the integrated interpolant over a
step's eleven nodes (its two ends and the 3-point Gauss-Legendre nodes of the whole step and of
its two halves, where the adaptive integrator evaluates the pose rates anyway), in 50-digit
arithmetic, rounded once to f64.

On the step's variable z = 2 (t - t0) / h - 1 in [-1, 1], the degree-10 polynomial p through the
rates g_j at the nodes z_j is p(z) = sum_k a_k z^k with a = V^-1 g (V the Vandermonde matrix of the
nodes); its integral from 0 is Q(z) = sum_k a_k z^(k+1) / (k + 1). The table is
B[k][j] = (V^-1)[k][j] / (k + 1), so Q's coefficients are B g.

usage: python3 scripts/step-nodes.py > table.rs   (needs mpmath; not run by CI: the table is
checked by the unit tests in step_nodes.rs)
"""
import mpmath as mp

mp.mp.dps = 50
x = mp.sqrt(mp.mpf(3) / 5)
gauss = [-x, mp.mpf(0), x]
# the order of NODE_Z: start, whole step's Gauss nodes, first half's, second half's, end
nodes = ([mp.mpf(-1)] + gauss + [(-1 + g) / 2 for g in gauss] + [(1 + g) / 2 for g in gauss]
         + [mp.mpf(1)])
n = len(nodes)
V = mp.matrix(n, n)
for j, z in enumerate(nodes):
    for k in range(n):
        V[j, k] = z ** k
Vi = V ** -1


def f64(v):
    # symmetry zeros come out as 1e-50 or so: exactly 0
    return "0.0" if abs(v) < 1e-30 else repr(float(v))


print(f"pub const NODE_Z: [f64; NODES] = [{', '.join(f64(z) for z in nodes)}];")
print("pub const INTEGRAL: [[f64; NODES]; NODES] = [")
for k in range(n):
    print("    [" + ", ".join(f64(Vi[k, j] / (k + 1)) for j in range(n)) + "],")
print("];")
