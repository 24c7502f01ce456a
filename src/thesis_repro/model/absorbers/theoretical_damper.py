"""The theoretical damper (thesis Chapter Three, "Theoretical Damper"; Table 3).

A damper from the rear mass point 19 to ground. The thesis text says it acts on the
rotational velocity (Chapter Four: "The only damping introduced to the model was in the
rotational term"; Chapter Three also names a translational term). The listing
(Appendix A, "Free End ... Code", which has ``bdamp = 10``) adds

    YD(J, 2*Pts) = (... - bdamp*Y(2*Pts - 1)) / Mass(Pts)     a *spring* on displacement
    YD(J, N)     = (-ML(Pts) - bdamp*Y(N)) / II(Pts)           a rotational damper

The switch ``bdamp_translation`` selects ``displacement`` (the listing, lbf/in),
``velocity`` (a damper, lbf·s/in) or ``none`` (Chapter Four's text). The free end is
``bdamp = 0``.
"""

from __future__ import annotations

from thesis_repro.model.absorbers.base import Assembly, Parameter, Switch

NAME = "theoretical_damper"

PARAMETERS = {
    "bdamp": Parameter(
        unit="lbf*in*s/rad",
        description="rotational damping to ground at the rear point; the same number is the "
                    "translational term (lbf/in as a spring, lbf*s/in as a damper)",
        minimum=0.0,
    ),
}

SWITCHES = {
    "bdamp_translation": Switch(
        allowed=("displacement", "velocity", "none"), thesis="displacement", corrected="velocity",
        meaning="the translational term of the damper: the listing's '- bdamp*Y(37)' (a spring of bdamp "
                "lbf/in), a damper of bdamp lbf*s/in, or none"),
}


def assemble(model, params, switches, rpm):
    """Add the ground damper ``bdamp`` at the last chain point (see module docstring)."""
    f = model.dtype.type
    bdamp = f(params["bdamp"])
    last = model.n_points - 1
    stiffness = model.ground_stiffness.copy()
    damping = model.ground_damping.copy()
    rot_damping = model.ground_rot_damping.copy()
    mode = switches["bdamp_translation"]
    if mode == "displacement":
        stiffness[last] = stiffness[last] + bdamp
    elif mode == "velocity":
        damping[last] = damping[last] + bdamp
    rot_damping[last] = rot_damping[last] + bdamp
    chain = model.with_updates(ground_stiffness=stiffness, ground_damping=damping, ground_rot_damping=rot_damping)
    return Assembly(chain=chain)
