#!/usr/bin/env python3
"""CasADi peer for the benchmarks of `harbor-eom`.

Builds the ship-mounted crane of the paper (eqs. (5)-(7), (10)-(12)) in CasADi SX,
derives M and c of (13)-(15) by Euler-Lagrange through jacobians, generates C code for a
function `crane_casadi(p, q, q_d, s) -> (M, c)` with the inputs in the order of the Rust
API, and prints what it cost: derive and emit times, instruction counts, sin/cos and
arithmetic operation counts.

It does the same for a chain of K rigid links (K = 1..K_MAX) hanging from the trolley,
which is the peer side of the derive+emit scaling benchmark; K = 1 is the paper's model.

Inputs (the order of the Rust API):
  p = (m_t, m_p, h, l, x, g)
  q = (y, theta, delta)              chain: (y, th_1, de_1, ..., th_K, de_K)
  q_d                                 the rates of q
  s = (z, z_d, z_dd, phi, phi_d, phi_dd, psi, psi_d, psi_dd)
Outputs: M dense (n x n, column-major), c (n). Row i of M q'' + c is
d/dt(dL/dq_i') - dL/dq_i, neither divided nor rescaled.

For the crane it also generates, in a file of its own, the linearization that our
`linearization` computes: `crane_casadi_lin(p, q, q_d, s, u) -> (A, B, E0, E1, E2, q_dd)`
with u = (f_y), f = (f_y, 0, 0), q'' = solve(M, f - c) and the matrices as jacobians of
x' = (q', q'') (see `build_linearization`), and `crane_casadi_jac(p, q, q_d, s, u)`, the
partial derivatives of the residual that our `jacobians` returns; each also with `cse`.

Usage: casadi_crane.py [--out DIR] [--kmax K] [--repeat R]
Writes DIR/crane_casadi.c, DIR/crane_casadi.h, DIR/crane_casadi_lin.c (+ .h),
DIR/chain/chain_K.c and DIR/peer.json.
"""

import argparse
import json
import os
import platform
import statistics
import sys
import time

import casadi as ca

PARAM_NAMES = ["m_t", "m_p", "h", "l", "x", "g"]
SHIP_NAMES = ["z", "z_d", "z_dd", "phi", "phi_d", "phi_dd", "psi", "psi_d", "psi_dd"]

# Reverse map of CasADi's operation codes to names, for the op counts.
OP_NAMES = {getattr(ca, n): n[3:] for n in dir(ca) if n.startswith("OP_")}
ARITHMETIC = {"ADD", "SUB", "MUL", "DIV", "NEG", "SQ", "TWICE", "INV", "FMA"}
TRIG = {"SIN", "COS"}
BOOKKEEPING = {"INPUT", "OUTPUT", "CONST", "ASSIGN", "PARAMETER"}


def rot_x(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(
        ca.horzcat(1, 0, 0, 0),
        ca.horzcat(0, c, -s, 0),
        ca.horzcat(0, s, c, 0),
        ca.horzcat(0, 0, 0, 1),
    )


def rot_y(a):
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(
        ca.horzcat(c, 0, s, 0),
        ca.horzcat(0, 1, 0, 0),
        ca.horzcat(-s, 0, c, 0),
        ca.horzcat(0, 0, 0, 1),
    )


def trans_z(d):
    return ca.vertcat(
        ca.horzcat(1, 0, 0, 0),
        ca.horzcat(0, 1, 0, 0),
        ca.horzcat(0, 0, 1, d),
        ca.horzcat(0, 0, 0, 1),
    )


def derive(k_links):
    """Derive M and c for a chain of k_links links, as SX expressions.

    k_links = 1 is the paper's crane: rope of length l, point mass m_p at its end.
    For k_links = K each link has length l/K and a point mass m_p/K at its end; link j
    points along (l/K)(-cos th_j sin de_j, sin th_j, -cos th_j cos de_j) in the inertial
    frame, positions are cumulative from the trolley.

    Returns a dict of the input symbols (p, q, q_d, s), the ship's pose, rates and
    accelerations as vectors of entries of s (sp, sp_d, sp_dd), and M and c.
    """
    n = 1 + 2 * k_links
    p = ca.SX.sym("p", 6)
    q = ca.SX.sym("q", n)
    q_d = ca.SX.sym("q_d", n)
    s = ca.SX.sym("s", 9)
    m_t, m_p, h, l, x, g = (p[i] for i in range(6))
    z, z_d, z_dd, phi, phi_d, phi_dd, psi, psi_d, psi_dd = (s[i] for i in range(9))

    # Ship pose and its rates: the explicit time dependence of L.
    sp = ca.vertcat(z, phi, psi)
    sp_d = ca.vertcat(z_d, phi_d, psi_d)
    sp_dd = ca.vertcat(z_dd, phi_dd, psi_dd)

    # Eq. (5): T_n^s = Trans(z) Rot(y, psi) Rot(x, phi), as a matrix product.
    t_ns = ca.mtimes([trans_z(z), rot_y(psi), rot_x(phi)])
    # Eq. (6): trolley at (x, y, h) in the ship frame.
    p_t = ca.mtimes(t_ns, ca.vertcat(x, q[0], h, 1))[0:3]

    # Eq. (7), generalised to K links.
    seg = l / k_links
    mass = m_p / k_links
    points = []
    pos = p_t
    for j in range(k_links):
        th, de = q[1 + 2 * j], q[2 + 2 * j]
        pos = pos + seg * ca.vertcat(
            -ca.cos(th) * ca.sin(de), ca.sin(th), -ca.cos(th) * ca.cos(de)
        )
        points.append(pos)

    def velocity(r):
        # Total time derivative: through q and through the ship's pose.
        return ca.mtimes(ca.jacobian(r, q), q_d) + ca.mtimes(ca.jacobian(r, sp), sp_d)

    # Eq. (10), (11): L = T - U.
    v_t = velocity(p_t)
    kin = 0.5 * m_t * ca.dot(v_t, v_t)
    pot = g * m_t * p_t[2]
    for r in points:
        v = velocity(r)
        kin = kin + 0.5 * mass * ca.dot(v, v)
        pot = pot + g * mass * r[2]
    lag = kin - pot

    # Eq. (12): d/dt(dL/dq') - dL/dq = M q'' + c.
    dl_dqd = ca.gradient(lag, q_d)
    m_mat = ca.jacobian(dl_dqd, q_d)
    c_vec = (
        ca.mtimes(ca.jacobian(dl_dqd, q), q_d)
        + ca.mtimes(ca.jacobian(dl_dqd, sp), sp_d)
        + ca.mtimes(ca.jacobian(dl_dqd, sp_d), sp_dd)
        - ca.gradient(lag, q)
    )
    return {
        "p": p,
        "q": q,
        "q_d": q_d,
        "s": s,
        "sp": sp,
        "sp_d": sp_d,
        "sp_dd": sp_dd,
        "M": m_mat,
        "c": c_vec,
    }


def build(k_links, cse=False):
    """Derive (M, c) for a chain of k_links links (see `derive`); returns the CasADi
    Function."""
    d = derive(k_links)
    name = "crane_casadi" if k_links == 1 else f"chain{k_links}_casadi"
    if cse:
        name += "_cse"
    opts = {"cse": True} if cse else {}
    return ca.Function(
        name,
        [d["p"], d["q"], d["q_d"], d["s"]],
        [ca.densify(d["M"]), ca.densify(d["c"])],
        ["p", "q", "q_d", "s"],
        ["M", "c"],
        opts,
    )


def crane_forces(d):
    """The trolley force u = (f_y) and the generalized forces f = (f_y, 0, 0)."""
    u = ca.SX.sym("u", 1)
    f = ca.vertcat(u[0], ca.SX.zeros(d["q"].shape[0] - 1, 1))
    return u, f


def build_linearization(cse=False):
    """The state-space matrices of the paper's crane, as a CasADi user gets them.

    With x = (q, q') and q'' = solve(M, f - c) (CasADi's `solve` on SX, which for a
    3 x 3 system forms the inverse by minor expansion), x' = (q', q''):
    A = dx'/dx (6 x 6), B = dx'/df_y (6 x 1), E0, E1, E2 = dx'/d(z, phi, psi), its rates
    and its accelerations (6 x 3 each), and q'' itself, all by `jacobian` of the
    accelerations expression. Inputs (p, q, q_d, s, u).
    """
    d = derive(1)
    u, f = crane_forces(d)
    q, q_d = d["q"], d["q_d"]
    q_dd = ca.solve(d["M"], f - d["c"])
    x = ca.vertcat(q, q_d)
    x_d = ca.vertcat(q_d, q_dd)
    outs = [
        ca.jacobian(x_d, x),
        ca.jacobian(x_d, u),
        ca.jacobian(x_d, d["sp"]),
        ca.jacobian(x_d, d["sp_d"]),
        ca.jacobian(x_d, d["sp_dd"]),
        q_dd,
    ]
    name = "crane_casadi_lin_cse" if cse else "crane_casadi_lin"
    return ca.Function(
        name,
        [d["p"], q, q_d, d["s"], u],
        [ca.densify(o) for o in outs],
        ["p", "q", "q_d", "s", "u"],
        ["A", "B", "E0", "E1", "E2", "q_dd"],
        {"cse": True} if cse else {},
    )


def build_jacobians(cse=False):
    """The partial derivatives of the residual r = M q'' + c - f that our `jacobians`
    returns, by `jacobian` in CasADi: M, c - f, d(c - f)/dq, /dq', /d(z, phi, psi), /d of
    their rates and accelerations, /df_y, then dM/dq_k and dM/d(z, phi, psi)_k, each
    n x n. Inputs (p, q, q_d, s, u)."""
    d = derive(1)
    u, f = crane_forces(d)
    q, q_d, m = d["q"], d["q_d"], d["M"]
    r = d["c"] - f
    outs = [
        m,
        r,
        ca.jacobian(r, q),
        ca.jacobian(r, q_d),
        ca.jacobian(r, d["sp"]),
        ca.jacobian(r, d["sp_d"]),
        ca.jacobian(r, d["sp_dd"]),
        ca.jacobian(r, u),
    ]
    names = ["M", "c_minus_f", "r_q", "r_q_d", "r_s", "r_s_d", "r_s_dd", "r_u"]
    for k in range(q.shape[0]):
        outs.append(ca.jacobian(ca.vec(m), q[k]).reshape(m.shape))
        names.append(f"M_q{k}")
    sp = d["sp"]
    for k in range(sp.shape[0]):
        outs.append(ca.jacobian(ca.vec(m), sp[k]).reshape(m.shape))
        names.append(f"M_s{k}")
    name = "crane_casadi_jac_cse" if cse else "crane_casadi_jac"
    return ca.Function(
        name,
        [d["p"], q, q_d, d["s"], u],
        [ca.densify(o) for o in outs],
        ["p", "q", "q_d", "s", "u"],
        names,
        {"cse": True} if cse else {},
    )


def op_counts(f):
    hist = {}
    for k in range(f.n_instructions()):
        op = OP_NAMES.get(f.instruction_id(k), str(f.instruction_id(k)))
        hist[op] = hist.get(op, 0) + 1
    arith = sum(v for k, v in hist.items() if k in ARITHMETIC)
    trig = sum(v for k, v in hist.items() if k in TRIG)
    other = sum(
        v for k, v in hist.items() if k not in ARITHMETIC | TRIG | BOOKKEEPING
    )
    return {
        "n_instructions": f.n_instructions(),
        "n_nodes": f.n_nodes(),
        "arithmetic": arith,
        "sin_cos": trig,
        "other_math": other,
        "histogram": dict(sorted(hist.items())),
    }


def emit(functions, directory, basename):
    """Generate one C file (and header) holding the given functions."""
    gen = ca.CodeGenerator(
        basename + ".c",
        {"with_header": True, "casadi_int": "long long int", "casadi_real": "double"},
    )
    for f in functions:
        gen.add(f)
    return gen.generate(directory + os.sep)


def timed(fn, repeat):
    """Median wall time (s) over `repeat` runs and the last result."""
    times = []
    result = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.join(here, "out"))
    ap.add_argument("--kmax", type=int, default=12)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    out = os.path.abspath(args.out)
    os.makedirs(os.path.join(out, "chain"), exist_ok=True)

    # The paper's crane (K = 1), plain and with CasADi's common subexpression elimination.
    t_derive, f_plain = timed(lambda: build(1), args.repeat)
    t_derive_cse, f_cse = timed(lambda: build(1, cse=True), args.repeat)
    scratch = os.path.join(out, "chain")
    t_emit, _ = timed(lambda: emit([f_plain], scratch, "emit_probe"), args.repeat)
    emit([f_plain, f_cse], out, "crane_casadi")

    # The linearization of the crane (A, B, E0..E2, q'') and the residual's partial
    # derivatives (what our `jacobians` returns), plain and with `cse`, in a file of their
    # own so that crane_casadi.c stays as it is.
    linearization = {}
    lin_functions = []
    for key, builder in [("lin", build_linearization), ("jac", build_jacobians)]:
        t_d, f = timed(builder, args.repeat)
        t_dc, fc = timed(lambda: builder(cse=True), args.repeat)
        t_e, _ = timed(lambda: emit([f], scratch, "emit_probe"), args.repeat)
        lin_functions += [f, fc]
        linearization[key] = {
            "function": f.name(),
            "derive_s": t_d,
            "emit_s": t_e,
            "counts": op_counts(f),
            "cse": {
                "function": fc.name(),
                "derive_s": t_dc,
                "counts": op_counts(fc),
            },
        }
    emit(lin_functions, out, "crane_casadi_lin")

    crane = {
        "function": "crane_casadi",
        "derive_s": t_derive,
        "emit_s": t_emit,
        "counts": op_counts(f_plain),
        "cse": {
            "function": "crane_casadi_cse",
            "derive_s": t_derive_cse,
            "counts": op_counts(f_cse),
        },
    }

    chain = []
    for k in range(1, args.kmax + 1):
        rep = args.repeat if k <= 6 else max(1, args.repeat // 2)
        t_d, f = timed(lambda: build(k), rep)
        t_e, _ = timed(lambda: emit([f], scratch, f"chain_{k}"), rep)
        t_dc, fc = timed(lambda: build(k, cse=True), rep)
        row = {
            "k": k,
            "n_coordinates": 1 + 2 * k,
            "derive_s": t_d,
            "emit_s": t_e,
            "counts": op_counts(f),
            "cse_derive_s": t_dc,
            "cse_counts": op_counts(fc),
        }
        chain.append(row)
        print(
            f"chain K={k:2}: derive {t_d * 1e3:8.2f} ms, emit {t_e * 1e3:8.2f} ms, "
            f"{row['counts']['n_instructions']:6} instr "
            f"({row['counts']['arithmetic']} arith, {row['counts']['sin_cos']} sin/cos); "
            f"cse: {row['cse_counts']['n_instructions']} instr "
            f"({row['cse_counts']['arithmetic']} arith, "
            f"{row['cse_counts']['sin_cos']} sin/cos)",
            file=sys.stderr,
        )

    report = {
        "peer": "casadi",
        "casadi_version": ca.__version__,
        "python": platform.python_version(),
        "inputs": {
            "p": PARAM_NAMES,
            "q": ["y", "theta", "delta"],
            "s": SHIP_NAMES,
        },
        "outputs": {"M": "dense 3x3, column-major", "c": "3"},
        "c_file": "crane_casadi.c",
        "crane": crane,
        "lin_c_file": "crane_casadi_lin.c",
        "linearization": linearization,
        "chain": chain,
    }
    with open(os.path.join(out, "peer.json"), "w") as fh:
        json.dump(report, fh, indent=1)

    c = crane["counts"]
    cc = crane["cse"]["counts"]
    print(f"casadi {ca.__version__}: crane M + c")
    print(
        f"  derive {t_derive * 1e3:.2f} ms, emit C {t_emit * 1e3:.2f} ms "
        f"(median of {args.repeat})"
    )
    print(
        f"  plain: {c['n_instructions']} instructions, {c['arithmetic']} arithmetic, "
        f"{c['sin_cos']} sin/cos, {c['other_math']} other math"
    )
    print(
        f"  cse:   {cc['n_instructions']} instructions, {cc['arithmetic']} arithmetic, "
        f"{cc['sin_cos']} sin/cos, {cc['other_math']} other math "
        f"(derive {t_derive_cse * 1e3:.2f} ms)"
    )
    for key, what in [("lin", "A, B, E, q''"), ("jac", "partial derivatives of r")]:
        e = linearization[key]
        c, cc = e["counts"], e["cse"]["counts"]
        print(f"casadi {ca.__version__}: crane {what} ({e['function']})")
        print(
            f"  derive {e['derive_s'] * 1e3:.2f} ms (cse {e['cse']['derive_s'] * 1e3:.2f} ms), "
            f"emit C {e['emit_s'] * 1e3:.2f} ms (median of {args.repeat})"
        )
        print(
            f"  plain: {c['n_instructions']} instructions, {c['arithmetic']} arithmetic, "
            f"{c['sin_cos']} sin/cos, {c['other_math']} other math"
        )
        print(
            f"  cse:   {cc['n_instructions']} instructions, {cc['arithmetic']} arithmetic, "
            f"{cc['sin_cos']} sin/cos, {cc['other_math']} other math"
        )
    print(
        f"  wrote {os.path.join(out, 'crane_casadi.c')}, "
        f"{os.path.join(out, 'crane_casadi_lin.c')} and peer.json"
    )


if __name__ == "__main__":
    main()
