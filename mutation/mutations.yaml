# Declared one-line mutations for mutation/run.py. Each: the file under src/thesis_repro/, a text
# that occurs exactly once there (on one line), its replacement, the tests (pytest arguments) that
# must fail, and why the change is a meaningful error of the physics or of the tooling.
# Selections are kept small: they name the check that is meant to catch the mutation, not the suite.

# ---------------------------------------------------------------- the RK4 kernel (corrected path)
- id: kernel-stage4-force-time
  file: solver/kernel.py
  find: '"            scalar[0] = t_start_exact + (step + 1.0) * dt_exact",'
  replace: '"            scalar[0] = t_start_exact + (step + 0.5) * dt_exact",'
  tests: [tests/solver/test_small_systems_by_hand.py::test_kernel_reproduces_the_forced_damped_oscillator]
  why: the stage-4 forces evaluated at t + h/2 instead of t + h (exact clock)
- id: kernel-stage2-force-time
  file: solver/kernel.py
  find: '"            scalar[0] = t_start_exact + (step + 0.5) * dt_exact",'
  replace: '"            scalar[0] = t_start_exact + (step + 0.0) * dt_exact",'
  tests: [tests/solver/test_small_systems_by_hand.py::test_kernel_reproduces_the_forced_damped_oscillator]
  why: the stage-2 forces evaluated at t instead of t + h/2
- id: kernel-no-ground-damper
  file: solver/kernel.py
  find: 'f" - {chain(GROUND_STIFFNESS, p)} * q{p} - {chain(GROUND_DAMPING, p)} * u{p}{force}"'
  replace: 'f" - {chain(GROUND_STIFFNESS, p)} * q{p}{force}"'
  tests: [tests/solver/test_small_systems_by_hand.py::test_kernel_reproduces_the_forced_damped_oscillator]
  why: the bearings' (and the corrected velocity damper's) c y' dropped from eq. (1)
- id: kernel-rotational-damper-on-position
  file: solver/kernel.py
  find: 'f" - {chain(GROUND_ROT_STIFFNESS, p)} * q{n + p} - {chain(GROUND_ROT_DAMPING, p)} * u{n + p})")'
  replace: 'f" - {chain(GROUND_ROT_STIFFNESS, p)} * q{n + p} - {chain(GROUND_ROT_DAMPING, p)} * q{n + p})")'
  tests: ["tests/solver/test_small_systems_by_hand.py::test_kernel_runs_each_absorber_as_the_hand_built_equations[ideal_10]"]
  why: the rotational damper bdamp acting on the rotation (a spring), not the rotational velocity
- id: kernel-piston-force-sign
  file: solver/kernel.py
  find: 'force = f" - f{src.pistons[p]}s{stage}" if p in src.pistons else ""'
  replace: 'force = f" + f{src.pistons[p]}s{stage}" if p in src.pistons else ""'
  tests: [tests/solver/test_small_systems_by_hand.py::test_kernel_reproduces_the_forced_damped_oscillator]
  why: the connecting-rod force pushing along +y instead of -y
- id: kernel-phase-sign
  file: solver/kernel.py
  find: '"                gforce[0, g, k] = connecting_rod_force(angle_a + phases[k], fp)",'
  replace: '"                gforce[0, g, k] = connecting_rod_force(angle_a - phases[k], fp)",'
  tests: [tests/model/test_firing_phases.py::test_each_piston_point_sees_its_phase]
  why: every piston lagging by its phase instead of leading (the firing order reversed)
- id: kernel-crank-speed-halved
  file: solver/kernel.py
  find: '"            angle_b = t3 * group_speed[g] * two * fp.pi / sixty",'
  replace: '"            angle_b = t3 * group_speed[g] * fp.pi / sixty",'
  tests: [tests/solver/test_small_systems_by_hand.py::test_kernel_reproduces_the_forced_damped_oscillator]
  why: the crank angle computed with pi instead of 2 pi per revolution
- id: kernel-internal-damper-sum
  file: solver/kernel.py
  find: 'lines.append(f"df{j + 1} = {chain(INTERNAL_DAMPING, j)} * (u{j} - u{j + 1})")'
  replace: 'lines.append(f"df{j + 1} = {chain(INTERNAL_DAMPING, j)} * (u{j} + u{j + 1})")'
  tests: ["tests/solver/test_small_systems_by_hand.py::test_kernel_runs_each_absorber_as_the_hand_built_equations[flywheel_2]"]
  why: the inter-point damper CD driven by the sum of the velocities, not their difference
- id: kernel-viscous-reaction-sign
  file: solver/kernel.py
  find: 'add(b, f" + torque{e}")'
  replace: 'add(b, f" - torque{e}")'
  tests: ["tests/solver/test_small_systems_by_hand.py::test_kernel_runs_each_absorber_as_the_hand_built_equations[roller_1]"]
  why: the roller's film torque without its reaction (not action-reaction)
- id: kernel-centrifugal-linearised
  file: solver/kernel.py
  find: 'add(a, f" - {k0} * math.sin(q{a}) * {k1}")'
  replace: 'add(a, f" - {k0} * q{a} * {k1} * 2")'
  tests: ["tests/solver/test_small_systems_by_hand.py::test_kernel_runs_each_absorber_as_the_hand_built_equations[roller_1]"]
  why: the pendulum torque K sin(theta) Omega^2 replaced by its linearisation
- id: kernel-voigt-no-loss
  file: solver/kernel.py
  find: 'add(a, f" - {k0} * ({k1} * strain{e} + {k3} * (u{a} - u{b}))")'
  replace: 'add(a, f" - {k0} * ({k1} * strain{e})")'
  tests: ["tests/solver/test_small_systems_by_hand.py::test_kernel_runs_each_absorber_as_the_hand_built_equations[elastomer_2]"]
  why: the elastomer's loss term missing on the disk
- id: kernel-rk4-weights
  file: solver/kernel.py
  find: 'src.divide_by_constant(f''dt * ({r[0]} + {r[3]} + two * ({r[2]} + {r[1]}))'', 6)'
  replace: 'src.divide_by_constant(f''dt * ({r[0]} + {r[3]} + ({r[2]} + {r[1]}))'', 6)'
  tests: [tests/solver/test_small_systems_by_hand.py::test_kernel_reproduces_the_forced_damped_oscillator]
  why: the RK4 weights of the rate update wrong (k3 for k4)
- id: kernel-stage3-state
  file: solver/kernel.py
  find: '"            factor = half_step if stage < 3 else dt",'
  replace: '"            factor = half_step if stage < 2 else dt",'
  tests: [tests/solver/test_small_systems_by_hand.py::test_kernel_reproduces_the_forced_damped_oscillator]
  why: stage 3 evaluated at Z + k2 h instead of Z + k2 h/2
- id: kernel-moment-right-sign
  file: solver/kernel.py
  find: 'lines.append(f"{''xr'' if truncate else ''mr''}{j} = ml{j + 1} - {chain(LENGTH, j)} * vl{j + 1}")'
  replace: 'lines.append(f"{''xr'' if truncate else ''mr''}{j} = ml{j + 1} + {chain(LENGTH, j)} * vl{j + 1}")'
  tests: ["tests/solver/test_small_systems_by_hand.py::test_kernel_runs_each_absorber_as_the_hand_built_equations[flywheel_2]"]
  why: eq. (6) M^R = M^L - L V^L with the wrong sign (a wrong beam element)

# ----------------------------------------------------------------------------- absorber types
- id: flywheel-bore-left-out-of-inertia
  file: model/absorbers/flywheel.py
  find: "idf = idf_inertia = f(params[\"IDF\"])"
  replace: "idf, idf_inertia = f(params[\"IDF\"]), f(0)"
  tests: [tests/model/test_mass_properties_by_hand.py::test_flywheel_disk_or_annulus]
  why: an annular flywheel's inertia computed as if solid
- id: flywheel-thickness-truncated
  file: model/absorbers/flywheel.py
  find: "        lf = f(params[\"Lf\"])"
  replace: "        lf = f(int(params[\"Lf\"]))"
  tests: [tests/model/test_mass_properties_by_hand.py::test_flywheel_disk_or_annulus]
  why: the corrected flywheel keeping the listing's INTEGER thickness (Design 2 at 1 in)
- id: rear-point-cd-not-recomputed
  file: model/absorbers/base.py
  find: "return recompute_internal_damping(model.with_updates(mass=masses, inertia=inertias), [last - 1])"
  replace: "return model.with_updates(mass=masses, inertia=inertias)"
  tests: [tests/model/test_mass_properties_by_hand.py]
  why: CD(18) left at the plain shaft's value after the absorber replaced point 19's mass
- id: roller-eccentricity-diameter
  file: model/absorbers/roller.py
  find: "eccentricity = 4 * core_radius / (3 * pi)"
  replace: "eccentricity = 4 * idr / (3 * pi)"
  tests: [tests/model/test_mass_properties_by_hand.py::test_roller_case_tube_core_eccentricity_and_arm]
  why: the half-disk centroid 4r/(3 pi) with the bore's diameter for r
- id: roller-arm-listing
  file: model/absorbers/roller.py
  find: "        arm = d                                      # text"
  replace: "        arm = d + odr / 2                                      # text"
  tests: [tests/model/test_mass_properties_by_hand.py::test_roller_case_tube_core_eccentricity_and_arm]
  why: the pendulum arm beyond the roller centre
- id: roller-tube-inertia-difference
  file: model/absorbers/roller.py
  find: "roller_inertia = mass_tube * (odr * odr + idr * idr) / 8"
  replace: "roller_inertia = mass_tube * (odr * odr - idr * idr) / 8"
  tests: [tests/model/test_mass_properties_by_hand.py::test_roller_case_tube_core_eccentricity_and_arm]
  why: a tube's polar inertia with OD^2 - ID^2 (the listing's slip) in the corrected model
- id: roller-riding-without-parallel-axis
  file: model/absorbers/roller.py
  find: "point_inertia = case_inertia + pairs * (mass_roller * (d * d) + transverse)"
  replace: "point_inertia = case_inertia + pairs * transverse"
  tests: [tests/model/test_mass_properties_by_hand.py::test_roller_case_tube_core_eccentricity_and_arm]
  why: the rollers riding with the case without their m d^2
- id: roller-cavity-length-term
  file: model/absorbers/roller.py
  find: "- pairs * one_cavity * (odc * odc / 16 + lr * lr / 12))"
  replace: "- pairs * one_cavity * (odc * odc / 16 + lr * lr / 6))"
  tests: [tests/model/test_mass_properties_by_hand.py::test_roller_case_tube_core_eccentricity_and_arm]
  why: the cavities' transverse inertia with L^2/6 instead of L^2/12
- id: roller-petroff-diameter
  file: model/absorbers/roller.py
  find: "        petroff_radius = odr / 2"
  replace: "        petroff_radius = odr"
  tests: [tests/model/test_mass_properties_by_hand.py::test_roller_case_tube_core_eccentricity_and_arm]
  why: Petroff's friction with the diameter cubed (eight times too strong)
- id: roller-clearance-diametral
  file: model/absorbers/roller.py
  find: "clearen = odc / 2 - odr / 2"
  replace: "clearen = odc - odr"
  tests: [tests/model/test_mass_properties_by_hand.py::test_roller_case_tube_core_eccentricity_and_arm]
  why: the diametral instead of the radial clearance in the film
- id: elastomer-arm-outer
  file: model/absorbers/elastomer.py
  find: "arm = (p[\"ODIR\"] + p[\"IDIR\"]) / 4"
  replace: "arm = (p[\"ODIR\"] + p[\"IDIR\"]) / 2"
  tests: [tests/model/test_mass_properties_by_hand.py::test_elastomer_disk_ring_and_layer]
  why: the mean diameter used as the mean radius of the layer
- id: elastomer-polar-moment
  file: model/absorbers/elastomer.py
  find: "second_moment = pi * (outer ** 4 - inner ** 4) / 4"
  replace: "second_moment = pi * (outer ** 4 - inner ** 4) / 2"
  tests: [tests/model/test_mass_properties_by_hand.py::test_elastomer_disk_ring_and_layer]
  why: the polar moment of the annulus for its second moment about a diameter (tilt)
- id: elastomer-mu-without-frequency
  file: model/absorbers/elastomer.py
  find: "mu = p[\"Gpp\"] / (f(2) * pi * p[\"test_frequency\"])"
  replace: "mu = p[\"Gpp\"] / (f(2) * pi)"
  tests: [tests/model/test_mass_properties_by_hand.py::test_elastomer_disk_ring_and_layer]
  why: the viscosity mu = G''/omega without the test frequency
- id: elastomer-ring-length
  file: model/absorbers/elastomer.py
  find: "ring_length = p[\"DL\"] if listing_geometry else p[\"LIR\"]"
  replace: "ring_length = p[\"DL\"]"
  tests: [tests/model/test_mass_properties_by_hand.py::test_elastomer_disk_ring_and_layer]
  why: the corrected ring with the disk's thickness instead of its own length LIR
- id: elastomer-ring-not-carried
  file: model/absorbers/elastomer.py
  find: "chain = replace_rear_point(model, disk_mass + ring_mass, disk_ii)"
  replace: "chain = replace_rear_point(model, disk_mass, disk_ii)"
  tests: [tests/model/test_mass_properties_by_hand.py::test_elastomer_disk_ring_and_layer]
  why: the ring's mass missing from point 19's translation
- id: elastomer-ring-damping-sign
  file: model/absorbers/elastomer.py
  find: "kind = COUPLING_VOIGT_LISTING if switches[\"elastomer_ring_damping_sign\"] == \"listing\" else COUPLING_VOIGT"
  replace: "kind = COUPLING_VOIGT_LISTING"
  tests: ["tests/solver/test_small_systems_by_hand.py::test_kernel_runs_each_absorber_as_the_hand_built_equations[elastomer_2]"]
  why: the corrected elastomer keeping the listing's anti-dissipative ring damping
- id: damper-velocity-term-dropped
  file: model/absorbers/theoretical_damper.py
  find: "damping[last] = damping[last] + bdamp"
  replace: "damping[last] = damping[last]"
  tests: [tests/frequency/test_damper_energy.py::test_rigid_translation_stretches_the_bearings_and_bdamp]
  why: the corrected velocity damper of the theoretical damper removed

# ----------------------------------------------------------------------------------- excitation
- id: firing-phase-units
  file: model/excitation.py
  find: "phases = np.array([f(e[\"phase\"]) * pi for e in entries], dtype=type(pi))"
  replace: "phases = np.array([f(e[\"phase\"]) * pi / 2 for e in entries], dtype=type(pi))"
  tests: [tests/model/test_firing_phases.py]
  why: every phase halved (the text's 180 degree steps run as 90)
- id: firing-text-order
  file: defaults/model.yaml
  find: "- {point: 4, phase: 3.0}"
  replace: "- {point: 4, phase: 1.0}"
  tests: [tests/model/test_firing_phases.py]
  why: the text's 4-1-3-2 order broken (cylinder 1 firing third instead of second)
- id: force-region4-sign
  file: model/excitation.py
  find: "return p.max_torque * math.sin(angle + p.pi)"
  replace: "return p.max_torque * math.sin(angle)"
  tests: [tests/solver/test_small_systems_by_hand.py::test_kernel_reproduces_the_forced_damped_oscillator]
  why: the 350-370 degree force with the wrong sign
- id: force-cycle-two-pi
  file: model/excitation.py
  find: "four_pi = p.pi * (p.two * p.two)"
  replace: "four_pi = p.pi * p.two"
  tests: [tests/model/test_firing_phases.py::test_each_piston_point_sees_its_phase]
  why: the four-stroke cycle wrapped by 2 pi instead of 4 pi

# ---------------------------------------------------------------------------- spectral statistics
- id: spectral-band-top-floor
  file: spectral.py
  find: "k_hi = math.ceil(hi_pos) if convention == \"psplot\" else math.floor(hi_pos)"
  replace: "k_hi = math.floor(hi_pos) if convention == \"psplot\" else math.floor(hi_pos)"
  tests: [tests/spectral/test_spectral.py]
  why: the PSPlot band without its last bin (550.54 Hz)
- id: spectral-normalised
  file: spectral.py
  find: "amplitudes = np.abs(np.fft.rfft(signal))"
  replace: "amplitudes = np.abs(np.fft.rfft(signal)) / n"
  tests: [tests/spectral/test_spectral.py]
  why: the amplitude divided by N, unlike PSPlot
- id: spectral-band-slice
  file: spectral.py
  find: "in_band = amplitudes[k_lo : k_hi + 1]"
  replace: "in_band = amplitudes[k_lo : k_hi]"
  tests: [tests/spectral/test_spectral.py]
  why: the band's last bin left out of sum and max
- id: spectral-sum-is-mean
  file: spectral.py
  find: "sum=float(np.sum(in_band))"
  replace: "sum=float(np.mean(in_band))"
  tests: [tests/spectral/test_spectral.py]
  why: the band mean instead of the band sum

# ----------------------------------------------------------------------- frequency-domain solver
- id: steady-state-harmonic-frequency
  file: frequency/steady_state.py
  find: '    omega = np.arange(count + 1) * (np.pi * rpm / 60.0)'
  replace: '    omega = np.arange(count + 1) * (2 * np.pi * rpm / 60.0)'
  tests: [tests/solver/test_small_systems_by_hand.py::test_steady_state_reproduces_the_two_point_beam]
  why: harmonic k at k Omega instead of k Omega / 2 (the 4 pi cycle)
- id: linear-no-ground-damping
  file: frequency/linear.py
  find: "    damping[points, points] += chain[kernel.GROUND_DAMPING]"
  replace: "    damping[points, points] += 0.0"
  tests: [tests/frequency/test_damper_energy.py::test_rigid_translation_stretches_the_bearings_and_bdamp]
  why: the linear model without the bearings' dampers and the corrected velocity damper

# ------------------------------------------------------------------------------------------ diff
- id: diff-half-digit-slack-ten-times
  file: reproduction/diff/cells.py
  find: "good = good or abs_error <= 0.5 * printed_unit(cell, None)"
  replace: "good = good or abs_error <= 5 * printed_unit(cell, None)"
  tests: [tests/reproduction/test_diff.py, -k, half_a_printed_digit]
  why: the printed-digit slack ten times looser
- id: diff-half-digit-slack-removed
  file: reproduction/diff/cells.py
  find: "good = good or abs_error <= 0.5 * printed_unit(cell, None)"
  replace: "good = good"
  tests: [tests/reproduction/test_diff.py, -k, half_a_printed_digit]
  why: no printed-digit slack
- id: diff-tolerance-ten-times
  file: reproduction/diff/cells.py
  find: "good = abs_error <= tolerance * (abs(cell.value) if scale is None else scale)"
  replace: "good = abs_error <= 10 * tolerance * (abs(cell.value) if scale is None else scale)"
  tests: [tests/reproduction/test_diff.py, -k, relative_tolerance_from_both_sides]
  why: the relative tolerance ten times looser
- id: diff-increase-scale-of-difference
  file: reproduction/diff/cells.py
  find: "scale = abs(found.value) + abs(base.value)"
  replace: "scale = abs(found.value - base.value)"
  tests: [tests/reproduction/test_diff.py, -k, relative_to_the_peaks]
  why: a peak increase judged relative to itself instead of to the two peaks
- id: diff-reduced-precision-unit
  file: reproduction/diff/cells.py
  find: "good = abs_error < printed_unit(cell, flag) or"
  replace: "good = abs_error < printed_unit(cell, None) or"
  tests: [tests/reproduction/test_diff.py, -k, reduced_precision_cell_from_both_sides]
  why: a reduced-precision cell held to digits the thesis did not print
- id: diff-published-zero-rule
  file: reproduction/diff/cells.py
  find: "if flag == \"reduced_precision\" or cell.value == 0:"
  replace: "if flag == \"reduced_precision\":"
  tests: [tests/reproduction/test_diff.py, -k, published_zero_from_both_sides]
  why: a published 0 no longer compared to its last printed digit
- id: diff-typo-not-exempt
  file: reproduction/diff/cells.py
  find: "EXEMPT_FLAGS = (\"typo\", \"inconsistent\")"
  replace: "EXEMPT_FLAGS = (\"inconsistent\",)"
  tests: [tests/reproduction/test_diff.py, -k, typo_is_judged]
  why: a suspected typo failing the run

# ------------------------------------------------------------------------- NetCDF file, provenance
- id: netcdf-displacement-units
  file: storage/netcdf.py
  find: "\"units\": \"in\", \"long_name\": \"vertical displacement of the mass point\""
  replace: "\"units\": \"m\", \"long_name\": \"vertical displacement of the mass point\""
  tests: [tests/storage/test_netcdf_metadata.py]
  why: the displacement labelled in metres
- id: netcdf-time-is-listing-time
  file: storage/netcdf.py
  find: '"time": ("sample", result.true_time,'
  replace: '"time": ("sample", result.listing_time.astype(np.float64),'
  tests: [tests/storage/test_netcdf_metadata.py]
  why: the time coordinate taken from the (drifting) listing clock
- id: netcdf-no-code-version
  file: storage/netcdf.py
  find: "attrs.update(_prefixed(\"code\", code_version()))"
  replace: "attrs.update({})"
  tests: [tests/storage/test_netcdf_metadata.py]
  why: the code version missing from the provenance
- id: provenance-unknown-fallback
  file: storage/provenance.py
  find: "\"git_commit\": commit or NOT_A_CHECKOUT"
  replace: "\"git_commit\": commit or \"unknown\""
  tests: [tests/storage/test_netcdf_metadata.py]
  why: an uninformative fallback instead of the explicit 'not a git checkout' (the copy is no checkout)

# ---------------------------------------------------------------- scheduling, tracking, studies
- id: scheduling-split-by-file
  file: solver/batch.py
  find: "key = (item.case.trajectory_key, None if start is None else tuple(start.tolist()))"
  replace: "key = (index, None if start is None else tuple(start.tolist()))"
  tests: [tests/scheduling/test_batches.py::test_a_job_runs_full_lane_batches_of_one_family_across_speeds_and_designs]
  why: every case its own lane cuts a trajectory's windows apart, so it is integrated once per window
- id: integrations-ignore-the-job
  file: execution.py
  find: "jobs_of.setdefault(key, set()).add((run[\"invocation_id\"], run[\"hostname\"], run[\"pid\"], run[\"slurm_job_id\"]))"
  replace: "jobs_of.setdefault(key, set()).add(run[\"invocation_id\"])"
  tests: [tests/scheduling/test_integration_count.py]
  why: a trajectory integrated by two jobs would be counted once, hiding the repeated work
- id: study-best-is-the-worst
  file: studies/design_map.py
  find: "return min(candidates, key=lambda c: c.relative) if candidates else None"
  replace: "return max(candidates, key=lambda c: c.relative) if candidates else None"
  tests: [tests/workflow/test_roller_map.py::test_a_diverged_grid_design_cannot_win_a_range]
  why: the study page would name the worst design of a range as its best
- id: study-incomplete-design-may-win
  file: studies/design_map.py
  find: "candidates = [c for c in self.cells if c.complete and c.relative is not None]"
  replace: "candidates = [c for c in self.cells if c.relative is not None]"
  tests: [tests/workflow/test_roller_map.py::test_a_diverged_grid_design_cannot_win_a_range]
  why: a design that diverged at some speeds of a range could win it on the speeds it survived
- id: speed-update-dropped
  file: frequency/steady_state.py
  find: '        if not np.any(shift):'
  replace: '        if True:'
  tests: [tests/frequency/test_steady_state.py, -k, speed_update]
  why: a speed-dependent machine answered with the reference speed's response (no Woodbury update)
- id: speed-family-omega-not-squared
  file: frequency/linear.py
  find: '    return omega * omega'
  replace: '    return omega'
  tests: [tests/frequency/test_linear.py, -k, speed_family_is_the_linear_model]
  why: the centrifugal stiffness of the speed family at Ω instead of Ω²
