"""IPOPT's derivatives assembled from small compiled templates, one per kind of constraint group.

A transcription writes the same few expressions again and again: the equations of motion at each
stance node, at each flight node, the collocation defects of each interval, ... Each group of
rows (one `Rows.add`) depends on a few variables. Groups whose expressions are equal once their
variables are renamed in order (z_0, z_1, ...) are instances of one template. For each template
we compile, once (C, cached on disk by its code's hash, see dynamics/compile.py), its value, its
Jacobian and the Hessian of lam' g, and evaluate all instances with `map`; the Jacobian of g and
the Hessian of the Lagrangian are then gathered from the instances' nonzeros by fixed index maps
(sums where instances share variables). This does in C, per node, what CasADi's expanded SX
Hessian would do in its virtual machine for the whole NLP, without compiling the whole NLP (whose
C code takes minutes to build). The objective stays a plain SX expression (sums of squares).

Without a C compiler the templates run in CasADi's virtual machine: slower, same numbers.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import scipy.sparse as sp

from physanim.dynamics.compile import compile_function
from physanim.spacetime.nlp import NLP


@dataclass
class Template:
    """One kind of constraint group: its canonical function and where each instance sits in the NLP."""

    value: ca.Function  # (z, w) -> r
    instances: list[tuple[int, list[int], list[int]]] = field(default_factory=list)  # (first row, x idx, p idx)


def templates(nlp: NLP, groups: list[tuple[int, int]]) -> list[Template]:
    """The NLP's constraint groups sorted into templates: groups equal once their variables and parameters are
    renamed in order are instances of one."""
    x_index = {nlp.x[i].name(): i for i in range(nlp.x.numel())}
    p_index = {nlp.p[i].name(): i for i in range(nlp.p.numel())}
    found: dict[str, Template] = {}
    for start, stop in groups:
        expr = nlp.g[start:stop]
        names = [s.name() for s in ca.symvar(expr)]
        xs = sorted(x_index[n] for n in names if n in x_index)
        ps = sorted(p_index[n] for n in names if n in p_index)
        z, w = ca.SX.sym("z", len(xs)), ca.SX.sym("w", len(ps))
        canonical = ca.substitute([expr], [ca.vertcat(*[nlp.x[i] for i in xs]), ca.vertcat(*[nlp.p[i] for i in ps])],
                                  [z, w])[0]
        # the expression's own serialization names the template (a Function per group to serialize took
        # most of this loop: 0.2 s of a new jump structure's 1.35 s); the Function is made once per template
        key = hashlib.sha256(f"{len(xs)},{len(ps)}:{canonical.serialize()}".encode()).hexdigest()
        if key not in found:
            found[key] = Template(ca.Function("group", [z, w], [canonical], {"cse": True}))
        found[key].instances.append((start, xs, ps))
    return list(found.values())


def structured_derivatives(nlp: NLP, groups: list[tuple[int, int]]) -> dict:
    """nlpsol's grad_f, jac_g and hess_lag for this NLP, from compiled templates."""
    nx, ng, n_p = int(nlp.x.numel()), int(nlp.g.numel()), int(nlp.p.numel())
    X, P = ca.MX.sym("x", nx), ca.MX.sym("p", n_p)
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", ng)
    g_rows, g_vals = [], []
    j_rows, j_cols, j_vals = [], [], []
    h_rows, h_cols, h_vals = [], [], []
    for k, t in enumerate(templates(nlp, groups)):
        z, w = t.value.sx_in(0), t.value.sx_in(1)
        r = t.value.call([z, w])[0]
        m, nz = int(r.numel()), int(z.numel())
        lam = ca.SX.sym("lam", m)
        jac = ca.jacobian(r, z)
        hess = ca.triu(ca.hessian(ca.dot(lam, r), z)[0])
        name = f"template{k}_{m}x{nz}"
        value = compile_function(ca.Function(f"{name}_g", [z, w], [r], {"cse": True}))
        jacobian = compile_function(ca.Function(f"{name}_jac", [z, w], [jac], {"cse": True}))
        hessian = compile_function(ca.Function(f"{name}_hess", [z, w, lam], [hess], {"cse": True}))
        n = len(t.instances)
        rows = np.array([np.arange(s, s + m) for s, _, _ in t.instances]).T  # m x n
        xi = np.array([xs for _, xs, _ in t.instances], dtype=int).T.reshape(nz, n)
        pi = np.array([ps for _, _, ps in t.instances], dtype=int).T.reshape(-1, n)
        Z = ca.reshape(X[xi.ravel(order="F").tolist()], nz, n) if nz else ca.MX(0, n)
        W = ca.reshape(P[pi.ravel(order="F").tolist()], pi.shape[0], n) if pi.size else ca.MX(0, n)
        L = ca.reshape(lam_g[rows.ravel(order="F").tolist()], m, n)
        g_rows.append(rows.ravel(order="F"))
        g_vals.append(ca.vec(value.map(n)(Z, W)))
        jr, jc = jac.sparsity().get_triplet()
        if len(jr):
            j_rows.append(rows[np.array(jr)].ravel(order="F"))
            j_cols.append(xi[np.array(jc)].ravel(order="F"))
            j_vals.append(_nonzeros(jacobian.map(n)(Z, W)))
        hr, hc = hess.sparsity().get_triplet()
        if len(hr):
            h_rows.append(xi[np.array(hr)].ravel(order="F"))
            h_cols.append(xi[np.array(hc)].ravel(order="F"))
            h_vals.append(_nonzeros(hessian.map(n)(Z, W, L)))
    g = ca.vertcat(*g_vals)[np.argsort(np.concatenate(g_rows)).tolist()] if g_vals else ca.MX(0, 1)
    J = _assemble(ng, nx, j_rows, j_cols, j_vals)
    H = _assemble(nx, nx, h_rows, h_cols, h_vals)
    objective = ca.Function("objective", [nlp.x, nlp.p],
                            [nlp.f, ca.gradient(nlp.f, nlp.x), ca.triu(ca.hessian(nlp.f, nlp.x)[0])])
    f, grad, hess_f = objective(X, P)
    H = H + lam_f * hess_f
    # The oracle (g itself, and what CasADi derives from it once at the end: the multipliers'
    # post-processing) stays the NLP's SX expressions: the compiled templates have no derivatives.
    return {
        "grad_f": ca.Function("nlp_grad_f", [X, P], [f, grad], ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("nlp_jac_g", [X, P], [g, J], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [X, P, lam_f, lam_g], [ca.triu(H)],
                                ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]),
    }


def _nonzeros(matrix: ca.MX) -> ca.MX:
    """The nonzeros of a mapped (horizontally stacked) sparse result, instance after instance."""
    return ca.vec(matrix.nz[:])


def _assemble(nrow: int, ncol: int, rows: list, cols: list, values: list) -> ca.MX:
    """The sparse matrix whose entry (i, j) is the sum of all given values at (i, j)."""
    if not values:
        return ca.MX(nrow, ncol)
    r, c = np.concatenate(rows), np.concatenate(cols)
    keys = c.astype(np.int64) * nrow + r
    unique, inverse = np.unique(keys, return_inverse=True)  # column-major order, as CasADi stores
    ur, uc = (unique % nrow).astype(int), (unique // nrow).astype(int)
    sparsity = ca.Sparsity.triplet(nrow, ncol, ur.tolist(), uc.tolist())
    vals = ca.vertcat(*values)
    if unique.size == keys.size:  # each entry from one instance: a permutation
        order = np.empty(keys.size, dtype=int)
        order[inverse] = np.arange(keys.size)
        nz = vals[order.tolist()]
    else:
        summing = sp.csc_matrix((np.ones(keys.size), (inverse, np.arange(keys.size))), shape=(unique.size, keys.size))
        nz = ca.mtimes(ca.DM(summing), vals)
    return ca.MX(sparsity, nz)
