# Robustness and sensitivity study: do the thesis's conclusions (report/corrected: "Do Chapter
# Five's conclusions still hold?") survive an uncertain model? docs/robustness.md. Units: in, lbf, s.
#
#   snakemake -j2 --configfile config/studies/robustness.yaml
#
# runs only the study (not the thesis reproduction): N (D + 2) samples of the D factors below
# (Saltelli's scheme, Sobol' sequence, SALib), every design at every speed of the workflow by the
# exact periodic steady state (thesis_repro.frequency.steady_state.sweep), a share of the samples
# also by RK4; results/study/robustness.csv|.json and the page reports/robustness.html.
# Every factor multiplies the nominal value (config/model.yaml, config/designs.yaml) of its paths,
# applied as the case overrides `--set PATH=VALUE` are.
robustness:
  fidelity: corrected          # the steady state is the corrected machine's
  sampler:
    method: sobol
    seed: 1997
    base_samples: 32           # N: 32 x (9 + 2) = 352 samples
  parameters:
    bearing_stiffness:
      paths: [model.bearings.stiffness]        # 1.0e6 lbf/in
      distribution: loguniform
      factor: [0.5, 2.0]
      reason: >-
        The thesis assumes one main-bearing stiffness, 1e6 lbf/in (Chapter Two), for all five
        bearings; an oil film's stiffness changes several-fold with clearance, load and speed,
        so a factor of two either way.
    bearing_damping:
      paths: [model.bearings.damping]          # 0.05 lbf*s/in
      distribution: loguniform
      factor: [0.5, 2.0]
      reason: >-
        The bearing damping, 0.05 lbf*s/in, is an assumed value like the stiffness; the same
        factor of two either way.
    beam_stiffness:
      paths: [model.shaft.youngs_modulus]      # E of EI, 3.0e7 lbf/in^2
      factor: [0.9, 1.1]
      reason: >-
        The crankshaft is a uniform 2.25 in beam (Chapter Two); the real shaft's journals, webs
        and fillets make its effective bending stiffness EI uncertain by about 10 %.
    crank_web_masses:
      paths: [model.crank_web_masses.code.0.mass, model.crank_web_masses.code.1.mass,
              model.crank_web_masses.code.2.mass]
      factor: [0.9, 1.1]
      reason: >-
        The crank-web and counterweight masses are estimates from the geometry (the listing's
        and Table 2's values differ); 10 % either way, all webs together.
    peak_gas_pressure:
      paths: [model.excitation.max_torque]     # Tmax 2000 lbf*in, the peak of the gas-pressure torque
      factor: [0.8, 1.2]
      reason: >-
        The peak cylinder pressure changes with load, spark timing and from cycle to cycle;
        20 % either way about the thesis's single curve.
    ideal_damping:
      paths: [absorber.bdamp]
      types: [theoretical_damper]
      distribution: loguniform
      factor: [0.5, 2.0]
      reason: >-
        A built damper meets its nominal damping coefficient within a factor of two at best
        (the free end's bdamp = 0 stays 0).
    roller_viscosity:
      paths: [absorber.viscous]
      types: [roller]
      distribution: loguniform
      factor: [0.5, 2.0]
      reason: >-
        An oil's viscosity halves for roughly 15-20 degC of warming; the roller dampers run
        between a cold start and operating temperature.
    elastomer_storage_modulus:
      paths: [absorber.Gp]
      types: [elastomer]
      factor: [0.7, 1.3]
      reason: >-
        An elastomer's storage modulus changes with temperature, frequency and batch; 30 %
        either way.
    elastomer_loss_modulus:
      paths: [absorber.Gpp]
      types: [elastomer]
      factor: [0.7, 1.3]
      reason: >-
        The loss modulus varies like the storage modulus; 30 % either way, independently.
  rk4_check:
    fraction: 0.02             # 8 of the 352 samples also by RK4
    cases_per_sample: 1        # one design x speed of each checked sample, drawn with the seed
    revolutions: 300           # from rest: the transient decays below the tolerance (docs/robustness.md)
  confidence: 0.95
  jobs: 4                      # evaluation jobs (Snakemake); the Slurm profile spreads more
