support:
  # Impact stiffness K_c of the tube on its support (N/m), ovalisation included: from a
  # static load test of the tube in its support, or from a contact model.
  kc: 2.4e6
  # ASSUMPTION: contact damping C_c (N·s/m); 0 = elastic impacts.
  cc: 0.0
  # Diametral gap g (m): support bore minus tube diameter (the radial clearance is g/2).
  # The case below draws it from its tolerance; this is the nominal value.
  gap: 0.925e-3
  # Offset of the support's centre from the tube's rest position (m); drawn below.
  x: 0.0
  y: 0.0

friction:
  # stick_slip (Coulomb with sticking) or regularized (Coulomb smoothed below v_reg).
  model: stick_slip
  # Friction coefficient of the material pair (sliding); drawn below.
  mu: 0.225
  # ASSUMPTION: the stick tangential stiffness K_t (N/m) (default 5e5). Optional keys:
  # mu_static (default mu), c_t (N·s/m, default critical), v_stick (m/s, default 1e-4),
  # v_reg (m/s, default 1e-3).
  k_t: 5.0e5

drive:
  # The exciter: two eccentric masses (kg) turning on a gyration radius r (m).
  m1: 8.0e-3
  m2: 16.0e-3
  # ASSUMPTION: the gyration radius r of the eccentric masses (m), from the exciter's
  # drawing.
  r: 0.030
  # Correction factor alpha on the exciter's forces (1 = the ideal forces).
  alpha: 0.7
  # Angle beta (degrees) of the exciter's frame to the support's (x, y); drawn below.
  beta_deg: 45.0
  # Excitation frequency f (Hz); drawn below.
  f_hz: {{F_HZ}}

time:
  # Time step dt (s): `wearwork check` prints its stability limit; stay well below it.
  dt: 3.0e-5
  # Simulated time per sample (s) and the start of the averaging window (s): W̄ is the
  # mean over [t_avg, t_end]. Keep at least 20 periods in all and 10 in the window.
  t_end: 16.0
  t_avg: 7.0

sampling:
  # mc (Monte Carlo), sobol, lhs or saltelli (Sobol indices); samples per case (400 is
  # usually enough: the report's convergence figure tells); seed of the design.
  design: mc
  samples: 400
  seed: 0

# How each sample's motion is named (its "type of motion", docs/MODEL.md §4.5), from its
# features in samples.csv: contact_fraction, stick_fraction, orbit_turns_per_cycle and the
# sliding / impact speed ratio. The values below are the defaults; the report lists the
# rules in force and draws them on each case's motion-feature figure.
regimes:
  # Contact fraction below which a sample is "no contact".
  no_contact_below: 0.001
  # Contact fraction at or above which the contact is lasting: "rubbing" (continuous
  # sliding contact), or "sticking" when the stick share is at least sticking_above.
  rubbing_above: 0.9
  # Stick share of the contact time at or above which a lasting contact is "sticking"
  # and intermittent contact "impacting" (impacts that do not slide).
  sticking_above: 0.5
  # ASSUMPTION: the whirl rule. null (off): a tube orbiting the support with intermittent
  # contact (|orbit turns per cycle| near 1, contact broken every cycle) stays
  # "impact-sliding", its wear mechanism. A number w (e.g. 0.98): a tube going round the
  # support at least w turns per drive cycle while in contact at least
  # whirl_contact_above of the time is "rubbing" (whirling); state why in assumptions:.
  whirl_above: null
  # Contact fraction the whirl rule needs (read only when whirl_above is set).
  whirl_contact_above: 0.25
  # Sliding / impact speed below which intermittent contact is "impacting" rather than
  # "impact-sliding".
  impacting_below: 0.1

# The choices that are not measurements: the report lists them.
assumptions:
  - what: shapes and masses of the modal basis
    value: the example rig's ({{BASIS}} basis)
    why: replace with the measured modes of your rig and say where they come from.
  - what: gyration radius r of the eccentric masses
    value: 30 mm
    why: replace with the value from the exciter's drawing.
  - what: stick stiffness K_t
    value: 5e5 N/m
    why: stable and resolved at dt = 3e-5 s; not measured.

cases:
  # One case per setting of the test you consider. `set:` changes any value above for
  # this case (by its dotted key path); `random:` draws the uncertain ones, each by its
  # short name (f Hz, beta °, mu, x m, y m, g m, m1 kg, m2 kg) or dotted key path, from a
  # distribution: uniform {min, max}, normal {mean, sd}, truncated_normal {mean, sd, min,
  # max}, lognormal {mu, sigma}, triangular {min, mode, max}, discrete {values}, fixed.
  - name: setting1
    description: The planned setting, with the tolerances of its parameters.
    random:
      # ASSUMPTION: each range is the uncertainty of the value on the rig (the
      # exciter's frequency control, the angle as mounted, the material pair's friction,
      # the support's position and its bore tolerance).
      f:    {uniform: {min: {{F_MIN}}, max: {{F_MAX}}}}
      beta: {uniform: {min: 35.0, max: 55.0}}
      mu:   {uniform: {min: 0.15, max: 0.30}}
      x:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      y:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      g:    {uniform: {min: 0.85e-3, max: 1.0e-3}}
