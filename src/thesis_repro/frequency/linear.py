"""The linear model M q'' + C q' + K q = B F(t) + f of one case, from the kernel's own inputs.

The RK4 kernel (:mod:`thesis_repro.solver.kernel`) integrates, for positions ``q`` and rates ``u``
(DOF order: y_1…y_n [in], θ_1…θ_n [rad], extra absorber DOFs [rad]),

    load = V^L_p − V^L_{p+1} + (λ_p e_{p−1} − e_p) − k_y y − c_y v − F + F_ext     (eq. 1)
    load = a M^R_p − b M^L_p − k_θ θ − c_θ ω                                          (eq. 2)
    + the absorber's coupling elements;   acceleration = load / (mass or inertia)

with, for element j (points j, j+1; eqs. 3–8 solved for the end loads, the listing's form)

    R = y_{j+1} − y_j − L θ_j,   S = θ_{j+1} − θ_j,   D = g C − P²
    M^L_{j+1} = (−R P + S C) / D,   V^L_{j+1} = (P S − g R) / D,   M^R_j = M^L_{j+1} − L V^L_{j+1}  (eq. 6)

and the inter-point damper e_j = CD_j (v_j − v_{j+1}) (λ_p is the kernel's left-damper factor).
Every term is linear in (q, u) except the moment truncation of the thesis fidelity and the
``sin θ`` of the roller's centrifugal torque and of the elastomer strain; those two are
linearised about θ = 0 (steady rotation, sin θ ≈ θ). So

    load = −K q − C u + B F_rod + f_const,

and :func:`from_kernel_inputs` builds K, C, B and f from exactly the arrays the kernel
receives (:func:`thesis_repro.solver.inputs.kernel_inputs`): the chain matrix, the DOF
inertias, the coupling table. ``tests/frequency/test_linear.py`` checks that one RK4 step of the
kernel equals the RK4 step of M⁻¹(−K q − C u) to round-off, for every design.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from thesis_repro.config.case import Case
from thesis_repro.model.absorbers.base import (
    COUPLING_CENTRIFUGAL,
    COUPLING_DAMPER_FORCE,
    COUPLING_SPRING,
    COUPLING_VISCOUS,
    COUPLING_VOIGT,
    COUPLING_VOIGT_LISTING,
)
from thesis_repro.model.excitation import ForceParameters
from thesis_repro.solver import kernel
from thesis_repro.solver.inputs import KernelInputs, kernel_inputs


@dataclass(frozen=True)
class LinearModel:
    """M q'' + C q' + K q = B F_rod(t) + f_const of one case (float64).

    Attributes:
        mass: (n_dof,) diagonal of M: lbf·s²/in for translations, lbf·in·s² for rotations.
        damping: (n_dof, n_dof) C: lbf·s/in, lbf·in·s/rad (mixed entries accordingly).
        stiffness: (n_dof, n_dof) K: lbf/in, lbf·in/rad, lbf/rad, lbf (mixed entries).
        piston_load: (n_dof, n_pistons) B: load on each DOF per lbf of connecting-rod force
            of each piston (−1 on the piston's translation: the rod force acts along −y).
        piston_phases: (n_pistons,) crank-angle phase of each piston [rad] (the kernel's
            ``crank_angle + phase``).
        force_parameters: the connecting-rod force curve (float64 ``ForceParameters``).
        constant_load: (n_dof,) constant external load f_const [lbf] (static tests; 0 otherwise).
        n_points: chain points n; DOFs 0…n−1 are y, n…2n−1 are θ, 2n… the absorber's.
        dof_names: name of every DOF (``y1`` …, ``theta1`` …, then the absorber's names).
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    piston_load: np.ndarray
    piston_phases: np.ndarray
    force_parameters: ForceParameters
    constant_load: np.ndarray
    n_points: int
    dof_names: tuple[str, ...]

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom."""
        return int(self.mass.shape[0])

    def accelerations(self, q, u, piston_forces=None) -> np.ndarray:
        """M⁻¹(−K q − C u + B F + f_const) [in/s², rad/s²] for positions q [in, rad], rates u
        [in/s, rad/s] and rod forces F [lbf] per piston (default: none)."""
        q = _state_vector(q, self.n_dof, "q")
        u = _state_vector(u, self.n_dof, "u")
        load = -self.stiffness @ q - self.damping @ u + self.constant_load
        if piston_forces is not None:
            load = load + self.piston_load @ _state_vector(piston_forces, self.piston_load.shape[1],
                                                           "piston_forces")
        return load / self.mass


def _state_vector(values, size: int, name: str) -> np.ndarray:
    array = np.asarray(values, dtype=np.float64)
    if array.shape != (size,):
        raise ValueError(f"{name}: expected {size} values, got shape {array.shape}")
    return array


def check_linear_case(case: Case) -> None:
    """Raise ``ValueError`` naming the switch if a case is not a linear float64 machine.

    The thesis fidelity truncates every bending moment to whole in·lbf
    (``switches.integer_moments``), which no matrix describes, and works in float32
    (``switches.float32``); the linear model is that of the corrected fidelity.
    """
    switches = case.switches
    for switch in ("integer_moments", "float32"):
        if switches[switch]:
            raise ValueError(f"switches.{switch} = true in case {case.design} at {case.rpm} rev/min "
                             f"({case.fidelity} fidelity): the linear model needs {switch} = false "
                             f"(use the corrected fidelity)")


def linear_model(case: Case) -> LinearModel:
    """The linear model of one case (design × speed, corrected fidelity).

    Built from :func:`thesis_repro.solver.inputs.kernel_inputs`, i.e. from the very arrays the
    RK4 kernel integrates. The speed matters only through the absorber (the roller's
    centrifugal stiffness ∝ Ω²). Raises ``ValueError`` for a nonlinear or float32 case.
    """
    check_linear_case(case)
    inputs, assembly = kernel_inputs(case)
    n = assembly.chain.n_points
    names = tuple(f"y{p + 1}" for p in range(n)) + tuple(f"theta{p + 1}" for p in range(n)) \
        + tuple(assembly.extra_dof_names)
    return from_kernel_inputs(inputs, names)


@dataclass(frozen=True)
class SpeedFamily:
    """The linear models of one design at every speed: K(Ω) = K_0 + Σ_i k_i Ω² e_{a_i} e_{a_i}ᵀ.

    The speed Ω = 2π rpm / 60 [rad/s] enters the linear model only through the centrifugal
    couplings (``COUPLING_CENTRIFUGAL``: the roller's and the elastomer ring's torque −k Ω² θ_a);
    everything else (M, C, B, f, the rest of K) is the same at every speed.

    Attributes:
        model: the linear model at ``rpm``.
        rpm: the speed of ``model`` [rev/min].
        dofs: (n_centrifugal,) DOF a_i of each centrifugal coupling.
        coefficients: (n_centrifugal,) k_i [lbf·s²·in] (torque per rad per (rad/s)²).
        static_stiffness: K_0, the stiffness without the centrifugal entries (lbf/in, lbf·in/rad, …).
    """

    model: LinearModel
    rpm: float
    dofs: np.ndarray
    coefficients: np.ndarray
    static_stiffness: np.ndarray

    @property
    def speed_dependent(self) -> bool:
        """Whether the model changes with the speed (a centrifugal coupling with k ≠ 0)."""
        return bool(np.any(self.coefficients != 0))

    def stiffness(self, rpm: float) -> np.ndarray:
        """K(Ω) at ``rpm`` [rev/min]: K_0 with k_i Ω² added on the diagonal entries (a_i, a_i),
        Ω² computed as the absorbers compute it (``rpm * 2 * pi / 60``, squared)."""
        stiffness = self.static_stiffness.copy()
        np.add.at(stiffness, (self.dofs, self.dofs), self.coefficients * centrifugal_speed_squared(rpm))
        return stiffness

    def at(self, rpm: float) -> LinearModel:
        """The linear model at ``rpm`` [rev/min] (``rpm`` itself: the model it was built from)."""
        if float(rpm) == self.rpm:
            return self.model
        return replace(self.model, stiffness=self.stiffness(rpm))


def centrifugal_speed_squared(rpm) -> np.ndarray:
    """Ω² [1/s²] of the centrifugal couplings at ``rpm`` [rev/min], rounded as the absorber
    types compute it (Ω = rpm · 2 · π / 60 in float64, then Ω · Ω)."""
    omega = np.asarray(rpm, dtype=np.float64) * 2 * np.pi / 60
    return omega * omega


def speed_family(case: Case) -> SpeedFamily:
    """The :class:`SpeedFamily` of ``case``'s design and fidelity, built from ``case`` (one
    assembly of the kernel's inputs), for re-use at every speed of a sweep.

    ``family.at(rpm).stiffness`` is the stiffness :func:`linear_model` builds at ``rpm``;
    :func:`check_speed_family` compares it bit for bit at a second speed (the sweeps call it),
    and ``tests/frequency/test_linear.py`` checks it for every shipped design.
    Raises ``ValueError`` as :func:`linear_model`.
    """
    check_linear_case(case)
    inputs, assembly = kernel_inputs(case)
    n = assembly.chain.n_points
    names = tuple(f"y{p + 1}" for p in range(n)) + tuple(f"theta{p + 1}" for p in range(n)) \
        + tuple(assembly.extra_dof_names)
    model = from_kernel_inputs(inputs, names)
    couplings = np.asarray(inputs.couplings).reshape(-1, 4)
    centrifugal = np.flatnonzero(couplings[:, 0] == COUPLING_CENTRIFUGAL)
    coef = np.asarray(inputs.coef, dtype=np.float64).reshape(-1, 4)
    static = model.stiffness if centrifugal.size == 0 else from_kernel_inputs(
        inputs._replace(couplings=np.delete(couplings, centrifugal, axis=0),
                        coef=np.delete(coef, centrifugal, axis=0)), names).stiffness
    return SpeedFamily(model=model, rpm=float(case.rpm), dofs=couplings[centrifugal, 1].astype(np.int64),
                       coefficients=coef[centrifugal, 0].copy(), static_stiffness=static)


def check_speed_family(family: SpeedFamily, case: Case, rpm: float) -> bool:
    """Whether ``family`` gives at ``rpm`` [rev/min] exactly the model :func:`linear_model`
    builds for ``case`` at that speed (every array bit for bit): false for an absorber type
    whose speed enters other than through its centrifugal couplings, or rounds Ω² otherwise."""
    expected = linear_model(case.at_speed(float(rpm)))
    got = family.at(rpm)
    return got.force_parameters == expected.force_parameters and all(
        np.array_equal(getattr(got, name), getattr(expected, name))
        for name in ("mass", "damping", "stiffness", "piston_load", "piston_phases", "constant_load"))


def models_by_speed(case: Case, check_rpm: float):
    """A function rpm [rev/min] → the linear model of ``case``'s design at that speed, built once.

    The :class:`SpeedFamily` of ``case`` if it reproduces :func:`linear_model` at ``check_rpm``
    bit for bit (:func:`check_speed_family`: every shipped design), otherwise a fresh
    :func:`linear_model` at each speed. Raises ``ValueError`` as :func:`linear_model`.
    """
    family = speed_family(case)
    if not family.speed_dependent:
        return lambda rpm: family.model
    if check_speed_family(family, case, check_rpm):
        return family.at
    return lambda rpm: linear_model(case.at_speed(float(rpm)))


def from_kernel_inputs(inputs: KernelInputs, dof_names: tuple[str, ...]) -> LinearModel:
    """Assemble K, C, M, B from the kernel's inputs (``chain``, ``dof_inertia``,
    ``couplings``, ``coef``, ``piston_points``, ``phases``, ``force_params``).

    All arrays are converted to float64. Raises ``ValueError`` for a non-positive inertia or
    a coupling kind that has no linearisation here (naming the kind).
    """
    chain = np.asarray(inputs.chain, dtype=np.float64)
    mass = np.asarray(inputs.dof_inertia, dtype=np.float64)
    n_dof = mass.shape[0]
    n = chain.shape[1]
    if len(dof_names) != n_dof:
        raise ValueError(f"dof_names: {len(dof_names)} names for {n_dof} DOFs")
    if not np.all(mass > 0):
        bad = [dof_names[d] for d in np.flatnonzero(~(mass > 0))]
        raise ValueError(f"dof_inertia: mass or inertia must be > 0, not for DOF(s) {', '.join(bad)}")
    stiffness = np.zeros((n_dof, n_dof))
    damping = np.zeros((n_dof, n_dof))
    _add_beam_elements(stiffness, chain, n)
    _add_internal_dampers(damping, chain, n)
    points = np.arange(n)
    stiffness[points, points] += chain[kernel.GROUND_STIFFNESS]
    damping[points, points] += chain[kernel.GROUND_DAMPING]
    stiffness[n + points, n + points] += chain[kernel.GROUND_ROT_STIFFNESS]
    damping[n + points, n + points] += chain[kernel.GROUND_ROT_DAMPING]
    _add_couplings(stiffness, damping, np.asarray(inputs.couplings), np.asarray(inputs.coef, dtype=np.float64))

    piston_points = np.asarray(inputs.piston_points, dtype=np.int64)
    piston_load = np.zeros((n_dof, piston_points.shape[0]))
    piston_load[piston_points, np.arange(piston_points.shape[0])] = -1.0  # load = ... − F  (eq. 1)
    constant_load = np.zeros(n_dof)
    constant_load[:n] = chain[kernel.EXTERNAL_FORCE]
    force_params = ForceParameters(*(np.float64(v) for v in inputs.force_params))
    return LinearModel(mass=mass, damping=damping, stiffness=stiffness, piston_load=piston_load,
                       piston_phases=np.asarray(inputs.phases, dtype=np.float64),
                       force_parameters=force_params, constant_load=constant_load, n_points=n,
                       dof_names=tuple(dof_names))


def element_load_matrix(length, flex_c, flex_g, flex_p, right_factor, left_factor) -> np.ndarray:
    """Loads of one beam element per unit end displacement, (4, 4), order (y_j, y_{j+1}, θ_j, θ_{j+1}).

    Column c holds the loads [lbf on y, lbf·in on θ] on the element's end DOFs for a unit
    displacement [in or rad] of end DOF c: eqs. (7)–(8) in the listing's flexibility form,
    M^L = (−R P + S C)/D, V^L = (P S − g R)/D (D = g C − P²), and eq. (6) M^R = M^L − L V^L;
    the point j receives −V^L and a·M^R, the point j+1 receives +V^L and −b·M^L.
    ``length`` L [in], flexibilities C [in/lbf], g [1/(lbf·in)], P [1/lbf]; ``right_factor`` a
    of point j and ``left_factor`` b of point j+1 (dimensionless). The element's stiffness is
    the negative of this matrix.
    """
    demm = flex_g * flex_c - flex_p * flex_p
    relative = np.array([[-1.0, 1.0, -length, 0.0],   # R = y_{j+1} − y_j − L θ_j
                         [0.0, 0.0, -1.0, 1.0]])      # S = θ_{j+1} − θ_j
    shear = (flex_p * relative[1] - flex_g * relative[0]) / demm        # V^L_{j+1}
    moment_left = (-relative[0] * flex_p + relative[1] * flex_c) / demm  # M^L_{j+1}
    moment_right = moment_left - length * shear                          # M^R_j  (eq. 6)
    return np.array([-shear, shear, right_factor * moment_right, -left_factor * moment_left])


def _add_beam_elements(stiffness: np.ndarray, chain: np.ndarray, n: int) -> None:
    for j in range(n - 1):
        dofs = [j, j + 1, n + j, n + j + 1]
        loads = element_load_matrix(chain[kernel.LENGTH, j], chain[kernel.FLEX_C, j], chain[kernel.FLEX_G, j],
                                    chain[kernel.FLEX_P, j], chain[kernel.MOMENT_RIGHT_FACTOR, j],
                                    chain[kernel.MOMENT_LEFT_FACTOR, j + 1])
        stiffness[np.ix_(dofs, dofs)] -= loads


def _add_internal_dampers(damping: np.ndarray, chain: np.ndarray, n: int) -> None:
    # e_j = CD_j (v_j − v_{j+1}): −e_j on point j, +λ_{j+1} e_j on point j+1 (eq. 1)
    for j in range(n - 1):
        cd = chain[kernel.INTERNAL_DAMPING, j]
        left = chain[kernel.LEFT_DAMPER_FACTOR, j + 1]
        damping[j, j] += cd
        damping[j, j + 1] -= cd
        damping[j + 1, j] -= left * cd
        damping[j + 1, j + 1] += left * cd


def _add_couplings(stiffness: np.ndarray, damping: np.ndarray, couplings: np.ndarray, coef: np.ndarray) -> None:
    """The absorber's coupling elements, in the kernel's kinds (sin θ ≈ θ)."""
    for row, c in zip(couplings, coef, strict=True):
        kind, a, b = int(row[0]), int(row[1]), int(row[2])
        if kind == COUPLING_VISCOUS:           # −c(ω_a − ω_b) on a, + on b
            _add_pair(damping, a, b, c[0], c[0])
        elif kind == COUPLING_SPRING:          # −k(x_a − x_b) on a, + on b
            _add_pair(stiffness, a, b, c[0], c[0])
        elif kind == COUPLING_CENTRIFUGAL:     # −K sin θ_a Ω² on a
            stiffness[a, a] += c[0] * c[1]
        elif kind in (COUPLING_VOIGT, COUPLING_VOIGT_LISTING):
            # T = A'(G' (r/h)(sin θ_a − sin θ_b) + μ r/h (ω_a − ω_b)): −T on a, +T on b; the
            # listing variant gives b the rate term with the opposite sign
            _add_pair(stiffness, a, b, c[0] * c[1] * c[2], c[0] * c[1] * c[2])
            sign = -1.0 if kind == COUPLING_VOIGT_LISTING else 1.0
            _add_pair(damping, a, b, c[0] * c[3], sign * c[0] * c[3])
        elif kind == COUPLING_DAMPER_FORCE:    # +c (v_b − v_c) on a
            damping[a, b] -= c[0]
            damping[a, int(row[3])] += c[0]
        else:
            raise ValueError(f"couplings: kind {kind} (DOFs {a}, {b}) has no linearisation "
                f"in thesis_repro.frequency.linear")


def _add_pair(matrix: np.ndarray, a: int, b: int, on_a: float, on_b: float) -> None:
    """A two-DOF element with load −on_a (x_a − x_b) on a and +on_b (x_a − x_b) on b."""
    matrix[a, a] += on_a
    matrix[a, b] -= on_a
    matrix[b, a] -= on_b
    matrix[b, b] += on_b
