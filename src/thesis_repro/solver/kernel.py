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

The generated ``run`` stays ONE function for the reasons above; its generator is an emitter
(:class:`_Source`, the constants and offsets the code names) with one short function per phase of
``run``, in order: prologue, initial forces, first window end, step times, piston forces, stage
forces, the stages (stage state, element loads, point equations, couplings, accelerations),
update, divergence, sampling, window ends, finished windows.
``tests/solver/test_generated_source.py`` pins the sources of a representative set of
specialisations byte for byte.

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
import re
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


# ---------------------------------------------------------------------------------------
# The generator: an emitter with one function per phase of the generated ``run``
# ---------------------------------------------------------------------------------------

class _Source:
    """The source of one kernel while it is generated: the lines of ``run`` and the module
    constants they name, typed literals ``K0, K1, …`` (numbered in order of first use) and
    buffer offsets ``O{offset}`` (np.uint64). Its methods name the quantities of the buffer
    ``B`` and divide exactly (see the module docstring); the phase functions below
    (:func:`_prologue` … :func:`_finished_windows`) emit the lines, in the order of ``run``."""

    def __init__(self, spec: Spec):
        if spec.float32 and spec.division == "reciprocal":
            raise ValueError("division='reciprocal' is float64 only (float32 'exact' is exact and as fast)")
        self.spec = spec
        self.lay = Layout(spec)
        self.consts: dict[str, str] = {}   # literal source -> global name
        self.offsets: dict[int, str] = {}  # offset in B [elements] -> global name
        self.lines: list[str] = []
        self.zero = self.const(0.0)
        self.pistons = {p: k for k, p in enumerate(spec.piston_points)}   # chain point -> piston index

    def emit(self, *lines: str) -> None:
        """Append source lines to ``run`` (each with its indentation)."""
        self.lines.extend(lines)

    def _named(self, src: str) -> str:
        if src not in self.consts:
            self.consts[src] = f"K{len(self.consts)}"
        return self.consts[src]

    def const(self, value) -> str:
        """Name of a constant of the working dtype."""
        return self._named(_literal(value, self.spec.float32))

    def const64(self, value) -> str:
        """Name of a float64 constant."""
        return self._named(f"np.float64({float(value)!r})")

    def offset(self, row: int) -> str:
        """Name of the offset of ``row`` in ``B`` (``row * lanes``, a uint64 constant)."""
        off = row * self.spec.lanes
        return self.offsets.setdefault(off, f"O{off}")

    def at(self, row: int, base: str = "") -> str:
        """Source of ``B[base + row*L + lane]`` (``base``: a block offset variable, or none)."""
        name = self.offset(row)
        start = f"{base} + " if base else ""
        return f"B[{start}{name} + lane]" if row * self.spec.lanes else f"B[{start}lane]"

    def slot(self, index: int) -> str:
        """Source of coefficient slot ``index``: its constant, or its per-lane row."""
        s = self.spec.slots[index]
        return self.const(s[1]) if s[0] == "c" else self.at(self.lay.slot_row[index])

    def chain(self, row: int, col: int) -> str:
        """Source of the chain matrix entry (``row``, point or element ``col``)."""
        return self.slot(row * self.spec.n_points + col)

    def divide_by_constant(self, x: str, value) -> str:
        """Source of x / value for a divisor known when the kernel is generated, exactly as a division."""
        f32, division = self.spec.float32, self.spec.division
        c = np.float32(value) if f32 else np.float64(value)
        recip = np.float64(1.0) / np.float64(c)
        if division == "native":
            return f"({x}) / {self.const(c)}"
        if f32:
            return f"np.float32(({x}) * {self.const64(recip)})"
        if division == "reciprocal":
            return f"({x}) * {self.const(recip)}"
        return f"_div({x}, {self.const(c)}, {self.const(recip)})"

    def divide(self, x: str, index: int) -> str:
        """Source of x / (slot index), exactly as a division (see the module docstring)."""
        s = self.spec.slots[index]
        if s[0] == "c":
            return self.divide_by_constant(x, s[1])
        if self.spec.float32 or self.spec.division == "native":
            return f"({x}) / {self.at(self.lay.slot_row[index])}"
        if self.spec.division == "reciprocal":   # names only the reciprocal's row
            return f"({x}) * {self.at(self.lay.recip_row[index])}"
        return f"_div({x}, {self.at(self.lay.slot_row[index])}, {self.at(self.lay.recip_row[index])})"


def generate_source(spec: Spec) -> str:
    """Python source of the compiled kernel for ``spec`` (function ``run``; see :func:`integrate`):
    the phases of one ``run`` in order, then the module head with the constants they named."""
    src = _Source(spec)
    for phase in (_prologue, _initial_forces, _first_window_end, _step_times, _piston_forces, _stage_forces,
                  _stages, _update, _divergence, _sampling, _window_ends, _finished_windows):
        phase(src)
    src.emit("    return step")
    return "\n".join(_module_head(src) + _unique_loop_names(src.lines)) + "\n"


def _module_head(src: _Source) -> list[str]:
    """The generated module above ``run``: imports, lane count, offsets, constants, ``_div``."""
    head = [
        f'"""Generated by {__name__}.generate_source (do not edit): {spec_hash(src.spec)}."""',
        "import math",
        "import numpy as np",
        "from numba import njit",
        f"from {__name__} import connecting_rod_force, _fma",
        "",
        f"UL = np.uint64({src.spec.lanes})",
    ]
    head += [f"{name} = np.uint64({off})" for off, name in sorted(src.offsets.items())]
    head += [f"{name} = {literal}" for literal, name in src.consts.items()]
    return head + [
        "",
        "",
        "@njit(inline='always', error_model='numpy')",
        "def _div(x, c, r):",
        "    q = x * r",
        "    return _fma(_fma(-q, c, x), r, q)",
        "",
        "",
        "# spec: " + repr(src.spec)[:2000].replace("\n", " "),
        "",
    ]


def _final_state(src: _Source, indent: int, lane: str) -> None:
    """Copy the state of ``lane`` (ZQ, ZU) into the final state of window ``k``."""
    lay, L, pad = src.lay, src.spec.lanes, " " * indent
    src.emit(f"{pad}for d in range({src.spec.n_dof}):",
             f"{pad}    out_q[k, d] = B[{lay.zq * L} + d * {L} + {lane}]",
             f"{pad}    out_u[k, d] = B[{lay.zu * L} + d * {L} + {lane}]")


def _next_window_end(src: _Source, indent: int) -> None:
    """The earliest end time and step limit of the windows still recording (``min_tend``, ``min_max``)."""
    pad = " " * indent
    src.emit(f"{pad}for k in range(n_windows):",
             f"{pad}    if w_status[k] == -1:",
             f"{pad}        min_tend = min(min_tend, w_tend[k])",
             f"{pad}        min_max = min(min_max, w_max[k])")


def _prologue(src: _Source) -> None:
    """The signature of ``run``, its work arrays, and the windows that end before the first step."""
    L, n_pist = src.spec.lanes, len(src.spec.piston_points)
    src.emit("@njit(cache=True, error_model='numpy')",
             "def run(B, group_of_lane, group_speed, phases, fp, dt, half, two, six, t_start, sixty,",
             "        dt_exact, t_start_exact, time_drift, first_stage_zero_force, every, offset, lane_limit2,",
             "        w_lane, w_tskip, w_tend, w_first, w_n, w_max, w_out, w_rec, w_status, w_steps,",
             "        out_positions, out_time, out_step, out_q, out_u):",
             "    n_groups = group_speed.shape[0]",
             "    n_windows = w_lane.shape[0]",
             f"    gforce = np.zeros((3, n_groups, {max(n_pist, 1)}), dtype=group_speed.dtype)",
             "    scalar = np.zeros(1, dtype=group_speed.dtype)",
             f"    zero = {src.zero}",
             "    half_step = dt * half",
             "    time = t_start",
             f"    lane_windows = np.zeros({L}, dtype=np.int64)",
             "    running = 0",
             "    for k in range(n_windows):",
             "        if w_status[k] == -1:",
             "            if w_max[k] <= 0:",
             "                w_status[k] = 0 if w_rec[k] == w_n[k] else 2",
             "                w_steps[k] = 0")
    _final_state(src, 16, "w_lane[k]")
    src.emit("            else:",
             "                running += 1",
             "                lane_windows[w_lane[k]] += 1")


def _initial_forces(src: _Source) -> None:
    """The piston forces the first stage sees (the listing's Fcrwp of t_start, or zero) and the
    per-stage force table."""
    n_pist = len(src.spec.piston_points)
    src.emit("    if not first_stage_zero_force:",
             "        for g in range(n_groups):",
             "            crank_angle = time * group_speed[g] * two * fp.pi / sixty",
             f"            for k in range({n_pist}):",
             "                gforce[2, g, k] = connecting_rod_force(crank_angle + phases[k], fp)",
             f"    fstage = np.zeros((4, {max(n_pist, 1)}), dtype=group_speed.dtype)")


def _first_window_end(src: _Source) -> None:
    """The earliest window end before the first step, and the step counter."""
    src.emit("    min_tend = w_tend[0]",
             "    min_max = w_max[0]")
    _next_window_end(src, 4)
    src.emit("    step = 0")


def _step_times(src: _Source) -> None:
    """The step loop and the listing times of its stages: half a step and a whole step on."""
    src.emit("    while running > 0:",
             "        if time_drift:",
             "            t1 = time + half_step  # T = T + D1 * .5 (labels 20 and 40)",
             "            t3 = t1 + half_step",
             "        else:",
             "            scalar[0] = t_start_exact + (step + 0.5) * dt_exact",
             "            t1 = scalar[0]",
             "            scalar[0] = t_start_exact + (step + 1.0) * dt_exact",
             "            t3 = scalar[0]")


def _piston_forces(src: _Source) -> None:
    """The piston forces of each excitation group at both new times of the step."""
    src.emit("        # CSangle = T*Speed*2*pi/60; each piston sees CSangle + its phase",
             "        for g in range(n_groups):",
             "            angle_a = t1 * group_speed[g] * two * fp.pi / sixty",
             "            angle_b = t3 * group_speed[g] * two * fp.pi / sixty",
             f"            for k in range({len(src.spec.piston_points)}):",
             "                gforce[0, g, k] = connecting_rod_force(angle_a + phases[k], fp)",
             "                gforce[1, g, k] = connecting_rod_force(angle_b + phases[k], fp)")


def _stage_forces(src: _Source) -> None:
    """The forces each of the four stages sees (stage 1 the previous step's last ones, zero or
    those of t_start at the first step): one table when all lanes share them, else per lane."""
    n_pist = len(src.spec.piston_points)
    if src.spec.shared_force:
        src.emit(f"        for k in range({n_pist}):",
                 "            fstage[0, k] = gforce[2, 0, k]",
                 "            fstage[1, k] = gforce[0, 0, k]",
                 "            fstage[2, k] = gforce[0, 0, k]",
                 "            fstage[3, k] = gforce[1, 0, k]",
                 "            gforce[2, 0, k] = gforce[1, 0, k]")
        return
    src.emit("        for lane in range(UL):",
             "            g = group_of_lane[lane]")
    for k in range(n_pist):
        for st, force in enumerate(("gforce[2, g, {k}]", "gforce[0, g, {k}]", "gforce[0, g, {k}]", "gforce[1, g, {k}]")):
            src.emit(f"            {src.at(src.lay.force + st * n_pist + k)} = {force.format(k=k)}")
    src.emit("        for g in range(n_groups):",
             f"            for k in range({n_pist}):",
             "                gforce[2, g, k] = gforce[1, g, k]")


def _stages(src: _Source) -> None:
    """The four RK4 stages: one lane loop around the derivative, the stage index only moves the
    block offsets (stage s reads block s at ``rp``, writes block s+1 at ``rn``) and the forces."""
    lay, L, n_pist = src.lay, src.spec.lanes, len(src.spec.piston_points)
    blocks = src.offset(lay.blocks)
    src.emit("        for stage in range(4):",
             "            factor = half_step if stage < 3 else dt",
             f"            rp = np.uint64(stage) * np.uint64({lay.block_rows * L}) + {blocks}",
             f"            rn = rp + np.uint64({lay.block_rows * L})")
    if src.spec.shared_force:
        src.emit(*(f"            f{k}s0 = fstage[stage, {k}]" for k in range(n_pist)))
    else:
        src.emit(f"            fq = np.uint64(stage) * np.uint64({n_pist * L}) + {src.offset(lay.force)}")
    src.emit("            for lane in range(UL):")
    if not src.spec.shared_force:
        src.emit(*(f"                f{k}s0 = {src.at(k, 'fq')}" for k in range(n_pist)))
    src.emit(*("                " + line for line in _stage_body(src, 0)))


#: The locals of a stage body, renamed per stage (name, then its DOF, element or coupling number).
_STAGE_LOCAL = re.compile(r"\b(torque|strain|spring|ss_|ss|xl|ml|vl|xr|mr|df|zq|zu|pq|pu|q|u|r|s|w|a|z)"
                          r"(\d+(?:_\d+)?)?\b(?!\s*\()")


def _stage_body(src: _Source, stage: int) -> list[str]:
    """Source lines of the lane loop body of the RK4 stages (listing label 10, unrolled over the
    chain points); ``stage`` only names the locals, each stage's own (no reassignment across
    the stage loops)."""
    body = _stage_state(src) + _element_loads(src) + _point_equations(src, stage)
    coupled, current = _couplings(src)
    body += coupled + _accelerations(src, current)
    return [_STAGE_LOCAL.sub(lambda m: m.group(0) + f"_{stage}" if (m.group(2) or m.group(1) == "ss_") else m.group(0),
                             line) for line in body]


def _stage_state(src: _Source) -> list[str]:
    """The state a stage evaluates the derivative at, from the previous stage's block."""
    # stage state: Y = Z (stage 1), YD(J-1)*D1*.5 + Z (stages 2, 3), YD(3)*D1 + Z (stage 4);
    # multiplying by .5 is exact, so YD*(D1*.5) equals the listing's (YD*D1)*.5 bit for bit.
    # Stage 1 reads block 0, which holds -0.0: (-0)·h + Z is Z exactly for every Z (±0,
    # Inf and NaN included), so stage 1 is Y = Z without a branch.
    lay, n_dof = src.lay, src.spec.n_dof
    lines = []
    for d in range(n_dof):
        lines.append(f"q{d} = {src.at(d, 'rp')} * factor + {src.at(lay.zq + d)}")
        lines.append(f"u{d} = {src.at(n_dof + d, 'rp')} * factor + {src.at(lay.zu + d)}")
    return lines


def _element_loads(src: _Source) -> list[str]:
    """The moments, shear forces and damper forces of every beam element, and the free ends."""
    # ---- label 10: forces and moments of every beam element (loop 150), eqs. 3-8 ----
    # R = y_{j+1} - y_j - L θ_j, S = θ_{j+1} - θ_j; M^L = (-R P + S C)/(g C - P²),
    # V^L = (P S - g R)/(g C - P²), M^R = M^L - L V^L (eq. 6); INTEGER ML, MR truncate.
    n, chain, truncate = src.spec.n_points, src.chain, src.spec.integer_moments
    lines = []
    for j in range(n - 1):
        lines.append(f"r{j} = q{j + 1} - q{j} - {chain(LENGTH, j)} * q{n + j}")
        lines.append(f"s{j} = q{n + j + 1} - q{n + j}")
        lines.append(f"{'xl' if truncate else 'ml'}{j + 1} = "
                     f"{src.divide(f'-r{j} * {chain(FLEX_P, j)} + s{j} * {chain(FLEX_C, j)}', DEMM * n + j)}")
        lines.append(f"vl{j + 1} = {src.divide(f'{chain(FLEX_P, j)} * s{j} - {chain(FLEX_G, j)} * r{j}', DEMM * n + j)}")
        if truncate:
            lines.append(f"ml{j + 1} = np.trunc(xl{j + 1})")
        lines.append(f"{'xr' if truncate else 'mr'}{j} = ml{j + 1} - {chain(LENGTH, j)} * vl{j + 1}")
        if truncate:
            lines.append(f"mr{j} = np.trunc(xr{j})")
        lines.append(f"df{j + 1} = {chain(INTERNAL_DAMPING, j)} * (u{j} - u{j + 1})")
    # free ends: VL(1) = VL(n+1) = 0, ML(1) = 0, MR(n) = 0, CD(0) = CD(n) = 0
    zero = src.zero
    return lines + [f"vl0 = {zero}", f"vl{n} = {zero}", f"ml0 = {zero}", f"mr{n - 1} = {zero}",
                    f"df0 = {zero}", f"df{n} = {zero}"]


def _point_equations(src: _Source, stage: int) -> list[str]:
    """The loads on every point's displacement and rotation (extra DOFs start unloaded)."""
    n, chain = src.spec.n_points, src.chain
    lines = []
    for p in range(n):
        # eq. (1): m y'' = V^L_i − V^L_{i+1} + FD − k y − c y' − F   (listing loop 155)
        # (Fcrwp is zero away from the pistons: x - 0 is x exactly, so the term is omitted there)
        force = f" - f{src.pistons[p]}s{stage}" if p in src.pistons else ""
        lines.append(f"w{p} = (vl{p} - vl{p + 1} + ({chain(LEFT_DAMPER_FACTOR, p)} * df{p} - df{p + 1})"
                     f" - {chain(GROUND_STIFFNESS, p)} * q{p} - {chain(GROUND_DAMPING, p)} * u{p}{force}"
                     f" + {chain(EXTERNAL_FORCE, p)})")
    for p in range(n):
        # eq. (2): J θ'' = M^R_i − M^L_i   (listing loop 160), plus ground terms
        lines.append(f"w{n + p} = ({chain(MOMENT_RIGHT_FACTOR, p)} * mr{p} - {chain(MOMENT_LEFT_FACTOR, p)} * ml{p}"
                     f" - {chain(GROUND_ROT_STIFFNESS, p)} * q{n + p} - {chain(GROUND_ROT_DAMPING, p)} * u{n + p})")
    return lines + [f"w{d} = {src.zero}" for d in range(2 * n, src.spec.n_dof)]


def _couplings(src: _Source) -> tuple[list[str], dict[int, str]]:
    """The loads of the absorber's coupling elements, added in element order; returns the lines
    and the name of each DOF's final load (each sum a new name: numba's SSA reconstruction is
    slow on reassignment)."""
    coef0 = CHAIN_ROWS * src.spec.n_points + src.spec.n_dof
    current = {d: f"w{d}" for d in range(src.spec.n_dof)}
    versions: dict[int, int] = {}
    lines = []

    def add(d: int, expression: str) -> None:   # load of DOF d := its load so far, then expression
        versions[d] = versions.get(d, 0) + 1
        name = f"w{d}_{versions[d]}"
        lines.append(f"{name} = {current[d]}{expression}")
        current[d] = name

    for e, (kind, a, b, c) in enumerate(src.spec.couplings):
        k0, k1, k2, k3 = (src.slot(coef0 + 4 * e + i) for i in range(4))
        if kind == COUPLING_VISCOUS:
            lines.append(f"torque{e} = {k0} * (u{a} - u{b})")
            add(a, f" - torque{e}")
            add(b, f" + torque{e}")
        elif kind == COUPLING_CENTRIFUGAL:
            add(a, f" - {k0} * math.sin(q{a}) * {k1}")
        elif kind in (COUPLING_VOIGT, COUPLING_VOIGT_LISTING):
            lines.append(f"strain{e} = {k2} * (math.sin(q{a}) - math.sin(q{b}))")
            add(a, f" - {k0} * ({k1} * strain{e} + {k3} * (u{a} - u{b}))")
            rel = f"(u{b} - u{a})" if kind == COUPLING_VOIGT_LISTING else f"(u{a} - u{b})"
            add(b, f" + {k0} * ({k1} * strain{e} + {k3} * {rel})")
        elif kind == COUPLING_DAMPER_FORCE:
            add(a, f" + {k0} * (u{b} - u{c})")
        elif kind == COUPLING_SPRING:  # k (x_a − x_b): −on a, +on b
            lines.append(f"spring{e} = {k0} * (q{a} - q{b})")
            add(a, f" - spring{e}")
            add(b, f" + spring{e}")
        else:
            raise ValueError(f"unknown coupling kind {kind}")
    return lines, current


def _accelerations(src: _Source, load: dict[int, str]) -> list[str]:
    """Each DOF's acceleration (its load over its mass or inertia), written with its rate into
    the stage's block."""
    n_dof, inert = src.spec.n_dof, CHAIN_ROWS * src.spec.n_points
    lines = [f"a{d} = {src.divide(load[d], inert + d)}" for d in range(n_dof)]
    for d in range(n_dof):
        lines.append(f"{src.at(d, 'rn')} = u{d}")
        lines.append(f"{src.at(n_dof + d, 'rn')} = a{d}")
    return lines


def _update(src: _Source) -> None:
    """The RK4 update of every lane's state and the sum of squares of its positions."""
    # Z = Z + D1*(YD(1) + YD(4) + 2*(YD(3) + YD(2)))/6   (loop 165), and the norm for the bound
    lay, n_dof = src.lay, src.spec.n_dof

    def stage(s: int, row: int) -> str:   # row of the block stage s wrote
        return src.at(lay.blocks + (s + 1) * lay.block_rows + row)

    src.emit("        for lane in range(UL):  # update",
             f"            ss_ = {src.zero}")
    for d in range(n_dof):
        zq, zu = src.at(lay.zq + d), src.at(lay.zu + d)
        r = [stage(k, d) for k in range(4)]
        acc = [stage(k, n_dof + d) for k in range(4)]
        src.emit(f"            z{d} = {zq} + {src.divide_by_constant(f'dt * ({r[0]} + {r[3]} + two * ({r[2]} + {r[1]}))', 6)}",
                 f"            {zu} = {zu} + "
                 f"{src.divide_by_constant(f'dt * ({acc[0]} + {acc[3]} + two * ({acc[2]} + {acc[1]}))', 6)}",
                 f"            {zq} = z{d}",
                 f"            ss{d} = {'ss_' if d == 0 else f'ss{d - 1}'} + z{d} * z{d}")
    src.emit(f"            {src.at(lay.ss)} = ss{n_dof - 1}",
             "        time = t3",
             "        step += 1")


def _divergence(src: _Source) -> None:
    """A lane whose state is not finite, or beyond the amplitude limit, ends its windows as
    diverged and restarts from rest (so that it cannot turn into NaN)."""
    lay, L, n_dof = src.lay, src.spec.lanes, src.spec.n_dof
    src.emit(f"        for lane in range({L}):",
             f"            if lane_windows[lane] > 0 and not (B[{lay.ss * L} + lane] <= lane_limit2[lane]):",
             "                for k in range(n_windows):",
             "                    if w_lane[k] == lane and w_status[k] == -1:",
             "                        w_status[k] = 1",
             "                        w_steps[k] = step")
    _final_state(src, 24, "lane")
    src.emit("                        running -= 1",
             "                lane_windows[lane] = 0",
             f"                for d in range({n_dof}):  # restart the lane from rest: it must not turn into NaN",
             f"                    B[{lay.zq * L} + d * {L} + lane] = zero",
             f"                    B[{lay.zu * L} + d * {L} + lane] = zero")


def _sampling(src: _Source) -> None:
    """A sample of every recording window on the sampling grid, after t_skip; a window is OK
    after its last sample."""
    lay, L = src.lay, src.spec.lanes
    src.emit("        finished = False",
             "        if step % every == offset:",
             "            for k in range(n_windows):",
             "                if w_status[k] == -1 and time > w_tskip[k] and step >= w_first[k] and w_rec[k] < w_n[k]:",
             "                    lane = w_lane[k]",
             "                    row = w_out[k] + w_rec[k]",
             f"                    for d in range({src.spec.n_dof}):",
             f"                        out_positions[row, d] = B[{lay.zq * L} + d * {L} + lane]",
             "                    out_time[row] = time",
             "                    out_step[row] = step",
             "                    w_rec[k] += 1",
             "                    if w_rec[k] == w_n[k]:",
             "                        w_status[k] = 0",
             "                        finished = True")


def _window_ends(src: _Source) -> None:
    """A window past its t_end or its step limit ends: OK if full, else WINDOW_INCOMPLETE."""
    src.emit("        if time > min_tend or step >= min_max:",
             "            for k in range(n_windows):",
             "                if w_status[k] == -1 and (time > w_tend[k] or step >= w_max[k]):",
             "                    w_status[k] = 0 if w_rec[k] == w_n[k] else 2",
             "                    finished = True")


def _finished_windows(src: _Source) -> None:
    """The final state and step count of the windows that ended in this step, and the next
    window end of those still recording."""
    src.emit("        if finished:",
             "            for k in range(n_windows):",
             "                if w_status[k] >= 0 and w_steps[k] < 0:",
             "                    lane = w_lane[k]",
             "                    w_steps[k] = step")
    _final_state(src, 20, "lane")
    src.emit("                    running -= 1",
             "                    lane_windows[lane] -= 1",
             "            min_tend = np.inf",
             "            min_max = np.iinfo(np.int64).max")
    _next_window_end(src, 12)


def _unique_loop_names(lines):
    """Give every loop (and block-local) variable of the generated source its own name:
    numba's SSA reconstruction costs a sweep over the whole function per reassigned name."""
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
