"""The numba RK4 kernel, lane-batched: one integrator for every fidelity, absorber type and batch size.

Degrees of freedom (DOFs), 0-based: with ``n`` chain points, DOFs ``0 … n−1`` are the
vertical displacements y [in] of points 1…n, DOFs ``n … 2n−1`` their rotations θ [rad],
and DOFs ``2n …`` the absorber's extra rotational DOFs [rad] (e.g. the roller). The
listing keeps position and rate of DOF d interleaved in ``Y(2d+1), Y(2d+2)`` (Table 1 of
the thesis: ``Y(2N+1)`` is θ of point 1); the kernel keeps positions and rates apart.

**Lanes.** A batch integrates ``L`` cases ("lanes") of one *structure* (chain points,
extra DOFs, coupling elements, piston points, working dtype, moment truncation) in lock
step. Every per-lane quantity lives in ONE flat buffer ``B`` of the working dtype, row
``r`` of a quantity at ``B[r*L + lane]`` (lane index fastest). Each RK4 stage is one
``for lane in range(L)`` loop around the whole derivative (listing label 10, unrolled
over the chain points), so that LLVM vectorises it across lanes — 16 float32 or 8 float64
lanes per AVX-512 instruction — and every lane's arithmetic is exactly the scalar
listing's: the same operations in the same order, nothing reassociated, no FMA
contraction (no fastmath).

**Generated code.** LLVM vectorises only when the lane count and every buffer offset are
compile-time constants (then it can prove that no store aliases a load) and when the
loop body has no inner loop. The kernel for a structure is therefore *generated* Python
source: the chain unrolled point by point, the lane count and the offsets literals,
coefficients that all lanes share baked in as typed constants, the others read from
per-lane rows of ``B``. The source is written to a cache directory under a hash of its
specification and imported; numba's ``cache=True`` then keeps the machine code on disk,
so each specialisation compiles once per machine (:func:`compiled_kernel`).

**Exact divisions.** The divisions of the derivative and of the update are by constants
(``g C − P²``, masses and inertias, the listing's ``6``). In float32 a constant divisor
``c`` is replaced by ``RN32(RN64(x · RN64(1/c)))``, which equals ``RN32(x / c)`` for
every float32 ``x`` (the relative error of the double product, ≤ 2⁻⁵², is below the
2⁻⁴⁹ by which a float32 quotient stays away from a rounding midpoint), so the float32
build stays the Fortran program bit for bit while trading ``vdivps`` for two conversions
and a multiply. In float64 (``division="exact"``) the quotient is corrected once with a
fused multiply-add (Markstein: ``q = x r; e = x − q c; q' = q + e r``, r = RN(1/c)),
which is the correctly rounded ``x / c`` as well — bit-identical to the single-case
float64 kernel. These FMAs are explicit (``_fma``); the compiler never contracts.

**Excitation.** The piston forces (``connecting_rod_force``, 4 pistons × 2 evaluations
per step) depend on the listing time and the speed only. All lanes share one time
(same dt, t_start and time drift); lanes with the same speed share the forces, which
are then computed once per excitation group and stage and broadcast.

**Windows.** One trajectory can fill several output windows (e.g. t_skip 0.7, 0.8,
0.9 s); each window records, stops and reports exactly as a separate single-case run
with its settings would (status, samples, steps, final state). A lane's windows run
until the last of them finishes; finished or diverged lanes keep being integrated (a
diverged lane from zero) without affecting any other lane.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import importlib.util
import os
import sys
import time as wallclock
from collections import namedtuple
from pathlib import Path

import numpy as np
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from thesis_repro.model.absorbers.base import (
    COUPLING_CENTRIFUGAL,
    COUPLING_DAMPER_FORCE,
    COUPLING_SPRING,
    COUPLING_VISCOUS,
    COUPLING_VOIGT,
    COUPLING_VOIGT_LISTING,
)
from thesis_repro.model.excitation import connecting_rod_force  # noqa: F401  (the generated kernels import it from here)

#: Integer status codes of a window (``window_status``), as the single-case ``integrate`` returned.
STATUS_OK = 0
STATUS_DIVERGED = 1
STATUS_WINDOW_INCOMPLETE = 2
STATUS_RUNNING = -1       # internal: the window is still recording

#: Rows of the chain matrix (shape (CHAIN_ROWS, n), working dtype), one column per point
#: or per element j (joining points j and j+1).
LENGTH = 0                # element length L [in]
FLEX_C = 1                # C = L³/(3EI) [in/lbf]
FLEX_G = 2                # g = L/EI [1/(lbf·in)]
FLEX_P = 3                # P = L²/(2EI) [1/lbf]
DEMM = 4                  # g C − P² [1/lbf²]
INTERNAL_DAMPING = 5      # CD [lbf·s/in]
GROUND_STIFFNESS = 6      # k_y [lbf/in]
GROUND_DAMPING = 7        # c_y [lbf·s/in]
GROUND_ROT_STIFFNESS = 8  # k_θ [lbf·in/rad]
GROUND_ROT_DAMPING = 9    # c_θ [lbf·in·s/rad]
MOMENT_RIGHT_FACTOR = 10  # a in J θ'' = a M^R − b M^L [-]
MOMENT_LEFT_FACTOR = 11   # b [-]
EXTERNAL_FORCE = 12       # constant external force along +y [lbf] (static tests; 0 otherwise)
LEFT_DAMPER_FACTOR = 13   # factor of the left inter-point damper in a point's equation [-] (1 normally)
CHAIN_ROWS = 14


def chain_matrix(model) -> np.ndarray:
    """Pack a :class:`thesis_repro.model.crankshaft.ChainModel` into the kernel's chain matrix
    (shape (CHAIN_ROWS, n_points), working dtype; units per row as documented above)."""
    rows = [model.length, model.flex_c, model.flex_g, model.flex_p,
            model.flex_g * model.flex_c - model.flex_p * model.flex_p,  # DEMM = g*C - P**2
            model.internal_damping, model.ground_stiffness, model.ground_damping,
            model.ground_rot_stiffness, model.ground_rot_damping,
            model.moment_right_factor, model.moment_left_factor, model.external_force,
            model.left_damper_factor]
    return np.ascontiguousarray(np.vstack(rows).astype(model.dtype))


#: Integration settings shared by every lane of a batch, scalars of the working dtype
#: except where noted: dt [s], half, two, six [-] (the listing's literals), t_start [s],
#: sixty [s/min]; dt_exact, t_start_exact [s] float64 (exact time t_start + n dt when not
#: time_drift); and the int switches time_drift, first_stage_zero_force, sample_every,
#: sample_offset (a sample after step n when n % sample_every == sample_offset).
Settings = namedtuple(
    "Settings",
    ["dt", "half", "two", "six", "t_start", "sixty", "dt_exact", "t_start_exact",
     "time_drift", "first_stage_zero_force", "sample_every", "sample_offset"],
)

#: One output window (per window, not per lane): lane (int), t_skip [s] (working dtype; a
#: sample needs the listing time T > t_skip), t_end [s] (working dtype; the run of this
#: window ends at the first step with T > t_end), first_sample_step, n_samples, max_steps
#: (ints). Exactly the window settings of the single-case kernel.
Window = namedtuple("Window", ["lane", "t_skip", "t_end", "first_sample_step", "n_samples", "max_steps"])


# ---------------------------------------------------------------------------------------
# Explicit fused multiply-add (float64 exact division only; never generated by contraction)
# ---------------------------------------------------------------------------------------

@intrinsic
def _fma(typingctx, a, b, c):
    """a·b + c rounded once (``llvm.fma``); all three of one float type."""
    if not (isinstance(a, types.Float) and a == b == c):
        return None

    def codegen(context, builder, signature, args):
        ty = context.get_value_type(signature.return_type)
        fn = cgutils.get_or_insert_function(builder.module, __import__("llvmlite").ir.FunctionType(ty, [ty] * 3),
                                            f"llvm.fma.f{32 if a.bitwidth == 32 else 64}")
        return builder.call(fn, args)

    return a(a, b, c), codegen


# ---------------------------------------------------------------------------------------
# The structure of a batch and the layout of its buffer
# ---------------------------------------------------------------------------------------

#: Specification of one compiled kernel (hashable; every field a plain Python value):
#: float32 (bool), lanes (int), n_points, n_dof, integer_moments (bool), division
#: ("exact" | "native" | "reciprocal"; reciprocal = x·(1/c), float64 only, not exact),
#: shared_force (bool: one excitation for all lanes), piston_points (tuple of 0-based
#: points), couplings (tuple of (kind, a, b, c)), slots (tuple, one per coefficient:
#: ("c", value) a constant shared by all lanes, or ("l",) a per-lane row of B; order:
#: chain matrix row-major, then dof inertia, then coef row-major (4 per coupling)).
Spec = namedtuple("Spec", ["float32", "lanes", "n_points", "n_dof", "integer_moments", "division",
                           "shared_force", "piston_points", "couplings", "slots"])


def coefficient_count(n_points: int, n_dof: int, n_couplings: int) -> int:
    """Number of coefficient slots of a structure: chain matrix, DOF inertias, 4 per coupling."""
    return CHAIN_ROWS * n_points + n_dof + 4 * n_couplings


class Layout:
    """Row offsets (in elements, multiples of ``lanes``) of the quantities in the buffer ``B``.

    Rows: per-lane coefficients (and for float64 the per-lane reciprocal of each per-lane
    divisor), ZQ/ZU (state at the start of the step, n_dof rows each), five stage blocks
    (block 0 negative zeros, block s+1 the rates and accelerations of stage s), the force rows of the
    four stages (per piston; only when forces are per lane), SS (sum of squares of positions).
    """

    def __init__(self, spec: Spec):
        self.spec = spec
        lanes, n_dof = spec.lanes, spec.n_dof
        self.slot_row = {}
        row = 0
        for index, slot in enumerate(spec.slots):
            if slot[0] == "l":
                self.slot_row[index] = row
                row += 1
        self.recip_row = {}
        for index in self.divisor_slots():
            if spec.slots[index][0] == "l":
                self.recip_row[index] = row
                row += 1
        self.n_coef_rows = row
        self.zq = row; row += n_dof
        self.zu = row; row += n_dof
        # stage blocks 0..4 of 2 n_dof rows (rates, then accelerations); block 0 holds -0.0,
        # block s+1 holds stage s, so stage s reads block s and writes block s+1 (constant distance)
        self.block_rows = 2 * n_dof
        self.blocks = row; row += 5 * self.block_rows
        n_pist = len(spec.piston_points)
        self.force = None
        if not spec.shared_force:
            self.force = row   # 4 stage sets of n_pist rows: Fcrwp seen by each stage
            row += 4 * n_pist
        self.ss = row; row += 1
        self.n_rows = row
        self.size = row * lanes

    def divisor_slots(self):
        """Slot indices used as divisors: DEMM of each element and the inertia of each DOF."""
        n = self.spec.n_points
        out = [DEMM * n + j for j in range(n - 1)]
        out += [CHAIN_ROWS * n + d for d in range(self.spec.n_dof)]
        return out


def spec_hash(spec: Spec) -> str:
    """A short stable hash of a specification (names the generated source file)."""
    return hashlib.sha256(repr((spec, __name__, _GENERATOR_VERSION)).encode()).hexdigest()[:20]


_GENERATOR_VERSION = 12


def _literal(value, float32: bool) -> str:
    """Python source of a float constant of the working dtype, exact (repr round-trips)."""
    return f"np.float{32 if float32 else 64}({float(value)!r})"


def generate_source(spec: Spec) -> str:
    """Python source of the compiled kernel for ``spec`` (function ``run``; see :func:`integrate`)."""
    lay = Layout(spec)
    L, n, n_dof, f32 = spec.lanes, spec.n_points, spec.n_dof, spec.float32
    division = spec.division
    if f32 and division == "reciprocal":
        raise ValueError("division='reciprocal' is float64 only (float32 'exact' is exact and as fast)")
    consts = {}   # literal source -> global name

    def const(value):
        src = _literal(value, f32)
        if src not in consts:
            consts[src] = f"K{len(consts)}"
        return consts[src]

    def const64(value):
        src = f"np.float64({float(value)!r})"
        if src not in consts:
            consts[src] = f"K{len(consts)}"
        return consts[src]

    offsets = {}

    def at(row):
        """Source of B[row*L + lane] (offset as a uint64 constant)."""
        off = row * L
        if off not in offsets:
            offsets[off] = f"O{off}"
        return f"B[{offsets[off]} + lane]" if off else "B[lane]"

    def slot(index):
        s = spec.slots[index]
        return const(s[1]) if s[0] == "c" else at(lay.slot_row[index])

    def chain(row, col):
        return slot(row * n + col)

    def divide_by_constant(x, value):
        """Source of x / value for a divisor known when the kernel is generated, exactly as a division."""
        c = np.float32(value) if f32 else np.float64(value)
        recip = np.float64(1.0) / np.float64(c)
        if division == "native":
            return f"({x}) / {const(c)}"
        if f32:
            return f"np.float32(({x}) * {const64(recip)})"
        if division == "reciprocal":
            return f"({x}) * {const(recip)}"
        return f"_div({x}, {const(c)}, {const(recip)})"

    def divide(x, index):
        """Source of x / (slot index), exactly as a division (see the module docstring)."""
        s = spec.slots[index]
        if s[0] == "c":
            return divide_by_constant(x, s[1])
        if f32 or division == "native":
            return f"({x}) / {at(lay.slot_row[index])}"
        if division == "reciprocal":
            return f"({x}) * {at(lay.recip_row[index])}"
        return f"_div({x}, {at(lay.slot_row[index])}, {at(lay.recip_row[index])})"

    zero = const(0.0)
    inert = CHAIN_ROWS * n
    coef0 = inert + n_dof
    pistons = {p: k for k, p in enumerate(spec.piston_points)}

    def stage_body(stage):
        """Source lines of the lane loop body of the RK4 stages (indent 12); ``stage`` only
        names the locals. Stage s reads block s (rates, accelerations of stage s-1; zero for
        s = 0) at ``rp + …`` and writes block s+1 at ``rn + …``."""
        lines = []
        emit = lines.append

        def prev(row):
            off = row * L
            offsets.setdefault(off, f"O{off}")
            return f"B[rp + {offsets[off]} + lane]" if off else "B[rp + lane]"

        def nextb(row):
            off = row * L
            offsets.setdefault(off, f"O{off}")
            return f"B[rn + {offsets[off]} + lane]" if off else "B[rn + lane]"

        # stage state: Y = Z (stage 1), YD(J-1)*D1*.5 + Z (stages 2, 3), YD(3)*D1 + Z (stage 4);
        # multiplying by .5 is exact, so YD*(D1*.5) equals the listing's (YD*D1)*.5 bit for bit.
        # Stage 1 reads block 0, which holds -0.0: (-0)·h + Z is Z exactly for every Z (±0,
        # Inf and NaN included), so stage 1 is Y = Z without a branch.
        for d in range(n_dof):
            emit(f"q{d} = {prev(d)} * factor + {at(lay.zq + d)}")
            emit(f"u{d} = {prev(n_dof + d)} * factor + {at(lay.zu + d)}")
        # ---- label 10: forces and moments of every beam element (loop 150), eqs. 3-8 ----
        # R = y_{j+1} - y_j - L θ_j, S = θ_{j+1} - θ_j; M^L = (-R P + S C)/(g C - P²),
        # V^L = (P S - g R)/(g C - P²), M^R = M^L - L V^L (eq. 6); INTEGER ML, MR truncate.
        for j in range(n - 1):
            emit(f"r{j} = q{j + 1} - q{j} - {chain(LENGTH, j)} * q{n + j}")
            emit(f"s{j} = q{n + j + 1} - q{n + j}")
            emit(f"{'xl' if spec.integer_moments else 'ml'}{j + 1} = {divide(f'-r{j} * {chain(FLEX_P, j)} + s{j} * {chain(FLEX_C, j)}', DEMM * n + j)}")
            emit(f"vl{j + 1} = {divide(f'{chain(FLEX_P, j)} * s{j} - {chain(FLEX_G, j)} * r{j}', DEMM * n + j)}")
            if spec.integer_moments:
                emit(f"ml{j + 1} = np.trunc(xl{j + 1})")
            emit(f"{'xr' if spec.integer_moments else 'mr'}{j} = ml{j + 1} - {chain(LENGTH, j)} * vl{j + 1}")
            if spec.integer_moments:
                emit(f"mr{j} = np.trunc(xr{j})")
            emit(f"df{j + 1} = {chain(INTERNAL_DAMPING, j)} * (u{j} - u{j + 1})")
        # free ends: VL(1) = VL(n+1) = 0, ML(1) = 0, MR(n) = 0, CD(0) = CD(n) = 0
        emit(f"vl0 = {zero}"); emit(f"vl{n} = {zero}"); emit(f"ml0 = {zero}"); emit(f"mr{n - 1} = {zero}")
        emit(f"df0 = {zero}"); emit(f"df{n} = {zero}")
        for p in range(n):
            # eq. (1): m y'' = V^L_i − V^L_{i+1} + FD − k y − c y' − F   (listing loop 155)
            # (Fcrwp is zero away from the pistons: x - 0 is x exactly, so the term is omitted there)
            force = f" - f{pistons[p]}s{stage}" if p in pistons else ""
            emit(f"w{p} = (vl{p} - vl{p + 1} + ({chain(LEFT_DAMPER_FACTOR, p)} * df{p} - df{p + 1})"
                 f" - {chain(GROUND_STIFFNESS, p)} * q{p} - {chain(GROUND_DAMPING, p)} * u{p}{force}"
                 f" + {chain(EXTERNAL_FORCE, p)})")
        for p in range(n):
            # eq. (2): J θ'' = M^R_i − M^L_i   (listing loop 160), plus ground terms
            emit(f"w{n + p} = ({chain(MOMENT_RIGHT_FACTOR, p)} * mr{p} - {chain(MOMENT_LEFT_FACTOR, p)} * ml{p}"
                 f" - {chain(GROUND_ROT_STIFFNESS, p)} * q{n + p} - {chain(GROUND_ROT_DAMPING, p)} * u{n + p})")
        for d in range(2 * n, n_dof):
            emit(f"w{d} = {zero}")
        ver = {}   # unique names (numba's SSA reconstruction is slow on reassignment)

        def cur(d):
            return f"w{d}" if d not in ver else f"w{d}_{ver[d]}"

        def nxt(d):
            ver[d] = ver.get(d, 0) + 1
            return cur(d)

        for e, (kind, a, b, c) in enumerate(spec.couplings):
            k0, k1, k2, k3 = (slot(coef0 + 4 * e + i) for i in range(4))
            if kind == COUPLING_VISCOUS:
                emit(f"torque{e} = {k0} * (u{a} - u{b})")
                wa = cur(a); emit(f"{nxt(a)} = {wa} - torque{e}")
                wb = cur(b); emit(f"{nxt(b)} = {wb} + torque{e}")
            elif kind == COUPLING_CENTRIFUGAL:
                wa = cur(a); emit(f"{nxt(a)} = {wa} - {k0} * math.sin(q{a}) * {k1}")
            elif kind in (COUPLING_VOIGT, COUPLING_VOIGT_LISTING):
                emit(f"strain{e} = {k2} * (math.sin(q{a}) - math.sin(q{b}))")
                wa = cur(a); emit(f"{nxt(a)} = {wa} - {k0} * ({k1} * strain{e} + {k3} * (u{a} - u{b}))")
                rel = f"(u{b} - u{a})" if kind == COUPLING_VOIGT_LISTING else f"(u{a} - u{b})"
                wb = cur(b); emit(f"{nxt(b)} = {wb} + {k0} * ({k1} * strain{e} + {k3} * {rel})")
            elif kind == COUPLING_DAMPER_FORCE:
                wa = cur(a); emit(f"{nxt(a)} = {wa} + {k0} * (u{b} - u{c})")
            elif kind == COUPLING_SPRING:  # k (x_a − x_b): −on a, +on b
                emit(f"spring{e} = {k0} * (q{a} - q{b})")
                wa = cur(a); emit(f"{nxt(a)} = {wa} - spring{e}")
                wb = cur(b); emit(f"{nxt(b)} = {wb} + spring{e}")
            else:
                raise ValueError(f"unknown coupling kind {kind}")
        for d in range(n_dof):
            emit(f"a{d} = {divide(cur(d), inert + d)}")
        for d in range(n_dof):
            emit(f"{nextb(d)} = u{d}")
            emit(f"{nextb(n_dof + d)} = a{d}")
        # every stage's locals get their own names (no reassignment across the stage loops)
        import re
        local = re.compile(r"\b(torque|strain|spring|ss_|ss|xl|ml|vl|xr|mr|df|zq|zu|pq|pu|q|u|r|s|w|a|z)(\d+(?:_\d+)?)?\b(?!\s*\()")
        return [local.sub(lambda m: m.group(0) + f"_{stage}" if (m.group(2) or m.group(1) == "ss_") else m.group(0), x)
                for x in lines]

    n_pist = len(spec.piston_points)
    out = []
    w = out.append
    w("@njit(cache=True, error_model='numpy')")
    w("def run(B, group_of_lane, group_speed, phases, fp, dt, half, two, six, t_start, sixty,")
    w("        dt_exact, t_start_exact, time_drift, first_stage_zero_force, every, offset, lane_limit2,")
    w("        w_lane, w_tskip, w_tend, w_first, w_n, w_max, w_out, w_rec, w_status, w_steps,")
    w("        out_positions, out_time, out_step, out_q, out_u):")
    w("    n_groups = group_speed.shape[0]")
    w("    n_windows = w_lane.shape[0]")
    w(f"    gforce = np.zeros((3, n_groups, {max(n_pist, 1)}), dtype=group_speed.dtype)")
    w("    scalar = np.zeros(1, dtype=group_speed.dtype)")
    w(f"    zero = {zero}")
    w("    half_step = dt * half")
    w("    time = t_start")
    w(f"    lane_windows = np.zeros({L}, dtype=np.int64)")
    w("    running = 0")
    w("    for k in range(n_windows):")
    w("        if w_status[k] == -1:")
    w("            if w_max[k] <= 0:")
    w("                w_status[k] = 0 if w_rec[k] == w_n[k] else 2")
    w("                w_steps[k] = 0")
    w(f"                for d in range({n_dof}):")
    w(f"                    out_q[k, d] = B[{lay.zq * L} + d * {L} + w_lane[k]]")
    w(f"                    out_u[k, d] = B[{lay.zu * L} + d * {L} + w_lane[k]]")
    w("            else:")
    w("                running += 1")
    w("                lane_windows[w_lane[k]] += 1")
    # initial forces: the listing's first stage uses Fcrwp of t_start (or zero)
    w("    if not first_stage_zero_force:")
    w("        for g in range(n_groups):")
    w("            crank_angle = time * group_speed[g] * two * fp.pi / sixty")
    w(f"            for k in range({n_pist}):")
    w("                gforce[2, g, k] = connecting_rod_force(crank_angle + phases[k], fp)")
    w(f"    fstage = np.zeros((4, {max(n_pist, 1)}), dtype=group_speed.dtype)")
    w("    min_tend = w_tend[0]")
    w("    min_max = w_max[0]")
    w("    for k in range(n_windows):")
    w("        if w_status[k] == -1:")
    w("            min_tend = min(min_tend, w_tend[k])")
    w("            min_max = min(min_max, w_max[k])")
    w("    step = 0")
    w("    while running > 0:")
    w("        if time_drift:")
    w("            t1 = time + half_step  # T = T + D1 * .5 (labels 20 and 40)")
    w("            t3 = t1 + half_step")
    w("        else:")
    w("            scalar[0] = t_start_exact + (step + 0.5) * dt_exact")
    w("            t1 = scalar[0]")
    w("            scalar[0] = t_start_exact + (step + 1.0) * dt_exact")
    w("            t3 = scalar[0]")
    w("        # CSangle = T*Speed*2*pi/60; each piston sees CSangle + its phase")
    w("        for g in range(n_groups):")
    w("            angle_a = t1 * group_speed[g] * two * fp.pi / sixty")
    w("            angle_b = t3 * group_speed[g] * two * fp.pi / sixty")
    w(f"            for k in range({n_pist}):")
    w("                gforce[0, g, k] = connecting_rod_force(angle_a + phases[k], fp)")
    w("                gforce[1, g, k] = connecting_rod_force(angle_b + phases[k], fp)")
    # stage 1 sees the previous step's last forces (zero or those of t_start at the first step)
    if spec.shared_force:
        w(f"        for k in range({n_pist}):")
        w("            fstage[0, k] = gforce[2, 0, k]")
        w("            fstage[1, k] = gforce[0, 0, k]")
        w("            fstage[2, k] = gforce[0, 0, k]")
        w("            fstage[3, k] = gforce[1, 0, k]")
        w("            gforce[2, 0, k] = gforce[1, 0, k]")
    else:
        w("        for lane in range(UL):")
        w("            g = group_of_lane[lane]")
        for k in range(n_pist):
            for st, src in enumerate(("gforce[2, g, {k}]", "gforce[0, g, {k}]", "gforce[0, g, {k}]", "gforce[1, g, {k}]")):
                w(f"            {at(lay.force + st * n_pist + k)} = {src.format(k=k)}")
        w("        for g in range(n_groups):")
        w(f"            for k in range({n_pist}):")
        w("                gforce[2, g, k] = gforce[1, g, k]")
    # the four stages: one lane loop, the stage index only moves the block offsets
    w("        for stage in range(4):")
    w("            factor = half_step if stage < 3 else dt")
    offsets.setdefault(lay.blocks * L, f"O{lay.blocks * L}")
    w(f"            rp = np.uint64(stage) * np.uint64({lay.block_rows * L}) + O{lay.blocks * L}")
    w(f"            rn = rp + np.uint64({lay.block_rows * L})")
    if spec.shared_force:
        for k in range(n_pist):
            w(f"            f{k}s0 = fstage[stage, {k}]")
    else:
        offsets.setdefault(lay.force * L, f"O{lay.force * L}")
        w(f"            fq = np.uint64(stage) * np.uint64({n_pist * L}) + O{lay.force * L}")
    w("            for lane in range(UL):")
    if not spec.shared_force:
        for k in range(n_pist):
            off = k * L
            offsets.setdefault(off, f"O{off}")
            w(f"                f{k}s0 = B[fq + {'O' + str(off) + ' + ' if off else ''}lane]")
    for line in stage_body(0):
        w("                " + line)
    # Z = Z + D1*(YD(1) + YD(4) + 2*(YD(3) + YD(2)))/6   (loop 165), and the norm for the bound
    w("        for lane in range(UL):  # update")
    blk = lambda s_, row: at(lay.blocks + (s_ + 1) * lay.block_rows + row)
    w(f"            ss_ = {zero}")
    for d in range(n_dof):
        zq, zu = at(lay.zq + d), at(lay.zu + d)
        r = [blk(k, d) for k in range(4)]
        acc = [blk(k, n_dof + d) for k in range(4)]
        w(f"            z{d} = {zq} + {divide_by_constant(f'dt * ({r[0]} + {r[3]} + two * ({r[2]} + {r[1]}))', 6)}")
        w(f"            {zu} = {zu} + {divide_by_constant(f'dt * ({acc[0]} + {acc[3]} + two * ({acc[2]} + {acc[1]}))', 6)}")
        w(f"            {zq} = z{d}")
        w(f"            ss{d} = {'ss_' if d == 0 else f'ss{d - 1}'} + z{d} * z{d}")
    w(f"            {at(lay.ss)} = ss{n_dof - 1}")
    w("        time = t3")
    w("        step += 1")
    # divergence: not finite, or the norm beyond the amplitude limit
    w(f"        for lane in range({L}):")
    w(f"            if lane_windows[lane] > 0 and not (B[{lay.ss * L} + lane] <= lane_limit2[lane]):")
    w("                for k in range(n_windows):")
    w("                    if w_lane[k] == lane and w_status[k] == -1:")
    w("                        w_status[k] = 1")
    w("                        w_steps[k] = step")
    w(f"                        for d in range({n_dof}):")
    w(f"                            out_q[k, d] = B[{lay.zq * L} + d * {L} + lane]")
    w(f"                            out_u[k, d] = B[{lay.zu * L} + d * {L} + lane]")
    w("                        running -= 1")
    w("                lane_windows[lane] = 0")
    w(f"                for d in range({n_dof}):  # restart the lane from rest: it must not turn into NaN")
    w(f"                    B[{lay.zq * L} + d * {L} + lane] = zero")
    w(f"                    B[{lay.zu * L} + d * {L} + lane] = zero")
    w("        finished = False")
    w("        if step % every == offset:")
    w("            for k in range(n_windows):")
    w("                if w_status[k] == -1 and time > w_tskip[k] and step >= w_first[k] and w_rec[k] < w_n[k]:")
    w("                    lane = w_lane[k]")
    w("                    row = w_out[k] + w_rec[k]")
    w(f"                    for d in range({n_dof}):")
    w(f"                        out_positions[row, d] = B[{lay.zq * L} + d * {L} + lane]")
    w("                    out_time[row] = time")
    w("                    out_step[row] = step")
    w("                    w_rec[k] += 1")
    w("                    if w_rec[k] == w_n[k]:")
    w("                        w_status[k] = 0")
    w("                        finished = True")
    w("        if time > min_tend or step >= min_max:")
    w("            for k in range(n_windows):")
    w("                if w_status[k] == -1 and (time > w_tend[k] or step >= w_max[k]):")
    w("                    w_status[k] = 0 if w_rec[k] == w_n[k] else 2")
    w("                    finished = True")
    w("        if finished:")
    w("            for k in range(n_windows):")
    w("                if w_status[k] >= 0 and w_steps[k] < 0:")
    w("                    lane = w_lane[k]")
    w("                    w_steps[k] = step")
    w(f"                    for d in range({n_dof}):")
    w(f"                        out_q[k, d] = B[{lay.zq * L} + d * {L} + lane]")
    w(f"                        out_u[k, d] = B[{lay.zu * L} + d * {L} + lane]")
    w("                    running -= 1")
    w("                    lane_windows[lane] -= 1")
    w("            min_tend = np.inf")
    w("            min_max = np.iinfo(np.int64).max")
    w("            for k in range(n_windows):")
    w("                if w_status[k] == -1:")
    w("                    min_tend = min(min_tend, w_tend[k])")
    w("                    min_max = min(min_max, w_max[k])")
    w("    return step")

    out = _unique_loop_names(out)
    head = [
        f'"""Generated by {__name__}.generate_source (do not edit): {spec_hash(spec)}."""',
        "import math",
        "import numpy as np",
        "from numba import njit",
        f"from {__name__} import connecting_rod_force, _fma",
        "",
        f"UL = np.uint64({L})",
    ]
    for off, name in sorted(offsets.items()):
        head.append(f"{name} = np.uint64({off})")
    for src, name in consts.items():
        head.append(f"{name} = {src}")
    head += [
        "",
        "",
        "@njit(inline='always', error_model='numpy')",
        "def _div(x, c, r):",
        "    q = x * r",
        "    return _fma(_fma(-q, c, x), r, q)",
        "",
        "",
        "# spec: " + repr(spec)[:2000].replace("\n", " "),
        "",
    ]
    return "\n".join(head + out) + "\n"


def _unique_loop_names(lines):
    """Give every loop (and block-local) variable of the generated source its own name:
    numba's SSA reconstruction costs a sweep over the whole function per reassigned name."""
    import re
    out = list(lines)
    counter = 0
    for i, line in enumerate(out):
        m = re.match(r"^(\s*)for (\w+) in range\(", line) or re.match(r"^(\s*)(?:if|elif) .*:\s*$", line)
        if not m:
            continue
        indent = len(m.group(1))
        names = [m.group(2)] if line.lstrip().startswith("for ") else []
        end = i + 1
        while end < len(out) and (not out[end].strip() or len(out[end]) - len(out[end].lstrip()) > indent):
            end += 1
        # block-local assignments (lane = ..., row = ...) directly in this block
        for j in range(i + 1, end):
            a = re.match(r"^\s*(lane|row|g|crank_angle|angle_a|angle_b) = ", out[j])
            if a and a.group(1) not in names and not line.lstrip().startswith(("if", "elif")):
                names.append(a.group(1))
        for name in names:
            counter += 1
            new = f"{name}_{counter}"
            pattern = re.compile(rf"\b{name}\b")
            if line.lstrip().startswith("for "):
                out[i] = pattern.sub(new, out[i], count=1) if out[i].lstrip().startswith(f"for {name} ") else out[i]
            for j in range(i + 1, end):
                out[j] = pattern.sub(new, out[j])
    return out


def cache_dir() -> Path:
    """Directory of the generated kernel sources (``THESIS_REPRO_KERNEL_CACHE`` or
    ``~/.cache/thesis_repro/kernels``); numba's machine-code cache sits beside them."""
    path = Path(os.environ.get("THESIS_REPRO_KERNEL_CACHE", Path.home() / ".cache" / "thesis_repro" / "kernels"))
    path.mkdir(parents=True, exist_ok=True)
    return path


_COMPILED = {}
#: (spec hash -> seconds) spent generating and importing each kernel source (numba compiles or
#: loads the machine code lazily at the first call; bench.py reports that first-run time).
COMPILE_SECONDS = {}


def compiled_kernel(spec: Spec):
    """The compiled ``run`` function of ``spec``: generated, written to :func:`cache_dir`
    and imported once per process; compiled once per machine (numba cache)."""
    key = spec_hash(spec)
    if key in _COMPILED:
        return _COMPILED[key]
    start = wallclock.perf_counter()
    path = cache_dir() / f"batched_{key}.py"
    source = generate_source(spec)
    if not path.exists() or path.read_text() != source:
        tmp = path.with_suffix(f".tmp{os.getpid()}")
        tmp.write_text(source)
        os.replace(tmp, path)
    name = f"_thesis_repro_batched_{key}"
    module_spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(module_spec)
    sys.modules[name] = module
    module_spec.loader.exec_module(module)
    _COMPILED[key] = module.run
    COMPILE_SECONDS[key] = wallclock.perf_counter() - start
    return module.run


@contextlib.contextmanager
def compile_lock(spec: Spec):
    """Hold the kernel cache's lock of ``spec`` (``batched_{hash}.lock`` beside its source) while
    the block runs: the first process to call a specialisation compiles it and writes numba's
    cache, the others wait for the lock and then load the machine code instead of compiling
    it again (:func:`integrate` holds it around a process's first call of each kernel)."""
    with open(cache_dir() / f"batched_{spec_hash(spec)}.lock", "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


#: Spec hashes whose kernel this process has called (compiled or loaded its machine code).
_CALLED: set[str] = set()


def integrate(spec: Spec, buffer, group_of_lane, group_speed, phases, force_params, settings: Settings,
              lane_limit2, windows, out_positions, out_time, out_step, out_q, out_u):
    """Integrate a batch of ``spec.lanes`` lanes with fixed-step RK4, the listing's stage structure.

    Each step runs the listing's ``do 130 J = 1, 4`` loop for every lane: stage 1 evaluates
    the derivatives at (t, Z) with the forces of the previous step's last stage (zero at
    the very first stage when ``first_stage_zero_force``); stage 2 advances the listing
    time by h/2, recomputes the piston forces and evaluates at Z + k1 h/2; stage 3 at
    Z + k2 h/2; stage 4 advances the time by h/2 again, recomputes the forces and
    evaluates at Z + k3 h. Then ``Z = Z + h (k1 + k4 + 2 (k3 + k2)) / 6``. With
    ``time_drift`` the listing time is accumulated as ``T = T + D1*.5`` in the working dtype;
    otherwise it is ``t_start + n h`` computed exactly in float64 and rounded.

    Arguments: ``buffer`` (the flat working-dtype buffer of :class:`Layout`; the caller has
    filled the per-lane coefficients and the initial state ZQ, ZU [in, rad; in/s, rad/s]);
    ``group_of_lane`` (int64 (L,): excitation group of each lane) and ``group_speed``
    (working dtype (G,): speed of each group [rev/min]); ``phases`` (working dtype,
    piston phase angles [rad]); ``force_params`` (:class:`thesis_repro.model.excitation.ForceParameters`);
    ``settings`` (:class:`Settings`); ``lane_limit2`` ((L,) squared amplitude limit [in² or
    rad²]: a lane diverges when the sum of squares of its positions exceeds it or is not
    finite, checked after every step); ``windows`` (a sequence of :class:`Window`).

    Window ``k`` records sample ``i`` (after step n with ``n % sample_every ==
    sample_offset``, T > t_skip, n ≥ first_sample_step) in row ``offset_k + i`` of
    ``out_positions`` (all DOF positions), ``out_time`` (T [s]) and ``out_step`` (n), where
    ``offset_k`` is the sum of the n_samples of the windows before it. It finishes, as the
    single-case run did, after its n_samples-th sample (status OK), at the first step with
    T > t_end or when max_steps is reached (OK if full, else WINDOW_INCOMPLETE), or when its
    lane diverges (DIVERGED); ``out_q[k]``, ``out_u[k]`` receive the lane's state then.

    Returns ``(status, n_recorded, n_steps, batch_steps)``: int64 arrays over the windows
    and the number of steps the batch took.
    """
    n_windows = len(windows)
    dtype = np.float32 if spec.float32 else np.float64
    w_lane = np.array([w.lane for w in windows], dtype=np.int64)
    w_tskip = np.array([w.t_skip for w in windows], dtype=dtype)
    w_tend = np.array([w.t_end for w in windows], dtype=dtype)
    w_first = np.array([w.first_sample_step for w in windows], dtype=np.int64)
    w_n = np.array([w.n_samples for w in windows], dtype=np.int64)
    w_max = np.array([w.max_steps for w in windows], dtype=np.int64)
    w_out = np.concatenate([[0], np.cumsum(w_n)[:-1]]).astype(np.int64)
    w_rec = np.zeros(n_windows, dtype=np.int64)
    w_status = np.full(n_windows, STATUS_RUNNING, dtype=np.int64)
    w_steps = np.full(n_windows, -1, dtype=np.int64)
    s = settings
    key = spec_hash(spec)
    with compile_lock(spec) if key not in _CALLED else contextlib.nullcontext():
        run = compiled_kernel(spec)  # under the lock: the source is written (its mtime keys numba's cache) once
        _CALLED.add(key)
        batch_steps = run(buffer, group_of_lane, group_speed, phases, force_params, s.dt, s.half, s.two, s.six,
                          s.t_start, s.sixty, s.dt_exact, s.t_start_exact, s.time_drift, s.first_stage_zero_force,
                          s.sample_every, s.sample_offset, lane_limit2, w_lane, w_tskip, w_tend, w_first, w_n, w_max,
                          w_out, w_rec, w_status, w_steps, out_positions, out_time, out_step, out_q, out_u)
    return w_status, w_rec, w_steps, batch_steps


def new_buffer(spec: Spec) -> np.ndarray:
    """A buffer ``B`` of the working dtype for ``spec`` (see :class:`Layout`): zeros, and the
    negative zeros of stage block 0."""
    lay = Layout(spec)
    buffer = np.zeros(lay.size, dtype=np.float32 if spec.float32 else np.float64)
    buffer[lay.blocks * spec.lanes:(lay.blocks + lay.block_rows) * spec.lanes] = -0.0
    return buffer


def fill_lane(spec: Spec, buffer: np.ndarray, lane: int, slot_values, positions=None, rates=None) -> None:
    """Write one lane's coefficients and initial state into ``buffer``.

    ``slot_values``: every coefficient of the lane in slot order (chain matrix row-major,
    DOF inertias [lbf·s²/in or lbf·in·s²], coupling coefficients; see :class:`Spec`);
    only the per-lane slots are stored (the constant ones must equal the spec's values).
    ``positions`` [in, rad] and ``rates`` [in/s, rad/s] (n_dof each) default to rest.
    """
    lay = Layout(spec)
    lanes = spec.lanes
    dtype = buffer.dtype.type
    for index, slot in enumerate(spec.slots):
        value = dtype(slot_values[index])
        if slot[0] == "l":
            buffer[lay.slot_row[index] * lanes + lane] = value
            if index in lay.recip_row:
                buffer[lay.recip_row[index] * lanes + lane] = np.float64(1.0) / np.float64(value)
        elif not (dtype(slot[1]) == value or (np.isnan(slot[1]) and np.isnan(value))):
            raise ValueError(f"slot {index}: lane {lane} has {value!r}, the spec bakes {slot[1]!r}")
    for d in range(spec.n_dof):
        buffer[(lay.zq + d) * lanes + lane] = 0 if positions is None else positions[d]
        buffer[(lay.zu + d) * lanes + lane] = 0 if rates is None else rates[d]
