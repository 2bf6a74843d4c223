# A suitability map around the paper's settings (issue: test-planning tools). The rig, the
# friction and the cases are those of studies/delaune2000.yaml (copied: a study is one
# file); see that file for the source and the reason of every value.
name: sweep_beta_f
description: |
  Where is the paper's rig suitable? Case 2's Monte-Carlo study (masses 5 g and 10 g,
  the paper's uncertain ranges) run over a grid of excitation settings: the centre of the
  generator angle β from 0° to 45° (each point's range ±10°, so β from −10° to 55°) against
  the centre of the frequency f from 14.9 to 15.9 Hz (each ±0.25 Hz). The paper's two
  cases are ringed on the maps (case 1 with its own masses, 8 g and 16 g).
  Cost: 4 × 3 = 12 grid points × 100 samples = 1200 simulations of 16 s, plus 100 samples
  of each paper case.

rig:
  # Paper Table 1, modal characteristics in water: the frequencies, modal masses and damping
  # below are the table's (k_n = m_n (2π f_n)², within 1 % of the table's k_n; a test checks
  # it). The mode SHAPES are not in the paper: they come from a beam model of the rig with
  # the paper's K1, K2 and segment 1's geometry (the "hybrid" basis), which is what places
  # the generator relative to the support.
  # ASSUMPTION (normalisation): the table's modal masses are taken as max-|phi|
  # normalised: every shape is scaled so that its largest displacement along the tube is 1.
  # The paper does not say; `wearwork modes --fit` shows the beam reproduces Table 1 within
  # 7.4 % RMS (frequencies and masses) under this reading and no better than 69 % under
  # phi_contact = 1, whatever its generator, K1, K2, support position and added mass.
  # ASSUMPTION (rig layout, Figure 4 missing from the paper's text): segment 1 (551 mm,
  # 13.8/9.5 mm, E1, rho1) is the cantilever excitation tube on the root spring K1; the
  # generator body (centre 29.5 mm above the tip) sits at its free end on the link spring
  # K2; the support ring is at `contact_at` from the clamped end (calibrated: see
  # `calibration:` below and `wearwork calibrate`). FITTED (`modes --fit`, max_abs, support
  # held at 404 mm, which the table does not determine under max_abs): generator mass and
  # inertia, K1, K2 and a water added mass per length.
  # `wearwork modes` prints the resulting basis.
  normalisation: max_abs
  basis:
    hybrid:
      model:
        root_k_rot: 3.93e3         # K1 (N·m/rad), FITTED (paper §3.2: 1e4, set in air)
        segments:
          # added_mass_per_length FITTED: water added mass (kg/m); the potential-flow value of a
          # fully immersed 13.8 mm tube is 0.15 kg/m, so the tube is partly immersed or the
          # fit trades it against the generator
          - {length: 0.551, d_outer: 13.8e-3, d_inner: 9.5e-3, e: 2.14e11, rho: 8440.0, elements: 24, added_mass_per_length: 0.0119}
        bodies:
          # the generator: mass 0.612 kg and inertia 2.20e-3 kg·m² FITTED (a solid 110 × 59 mm
          # aluminium cylinder would be 1.51 kg, 1.58e-3 kg·m²: the body is hollow), on the
          # link spring K2 = 2.71e3 N·m/rad FITTED (paper §3.2: 1e3, set in air)
          - {at: 0.551, mass: 0.612, inertia: 2.20e-3, offset: 0.0295, k_rot: 2.71e3}
        contact_at: 0.3196         # ASSUMPTION: support position (m from the clamped end), CALIBRATED (joint design)
        drive_at: {body: 0}
      measured:
        - {f_hz: 11.1, m_kg: 0.83, xi: 0.0037}
        - {f_hz: 96.0, m_kg: 0.45, xi: 0.0142}
        - {f_hz: 239.0, m_kg: 0.25, xi: 0.015}
        - {f_hz: 500.0, m_kg: 0.22, xi: 0.015}
        - {f_hz: 1010.0, m_kg: 0.17, xi: 0.015}
        - {f_hz: 1780.0, m_kg: 0.16, xi: 0.015}

support:
  kc: 2.423e6       # impact stiffness K_c (N/m), "including ovalisation" (paper §3.2)
  # ASSUMPTION (contact damping): 300 N·s/m, CALIBRATED (the joint design of `calibration:`
  # below chose it). The paper speaks of "an elastic impact force" (C_c = 0): a departure,
  # stated in `assumptions:`. K_c: the chosen point's 2.423e6 N/m, within the design's
  # tolerance (1e5 N/m) of the paper's 2.4e6.
  cc: 300.0
  gap: 0.925e-3    # nominal diametral gap (m): mid-range of Table 2; cases draw it
  x: 0.0           # nominal support offset (m); cases draw it
  y: 0.0

friction:
  # Coulomb stick/slip (paper ref. [11]); mu_s = mu_d = mu (paper §3.3).
  model: stick_slip
  mu: 0.225        # nominal (mid-range of Table 2); cases draw it
  # ASSUMPTION (stick parameters): K_t = 5e5 N/m, C_t = critical damping of the contact
  # point's effective mass on K_t (defaults), v_stick = 1e-4 m/s. Not in the paper; chosen
  # stable at dt = 3e-5 s (Code_Aster's SDND104 reports 9e5 N/m stable at that step) and
  # small against the tube's sliding speeds (1e-2 to 1e-1 m/s).
  k_t: 5.0e5
  v_stick: 1.0e-4

drive:
  m1: 8.0e-3       # overridden per case (Table 2)
  m2: 16.0e-3
  # ASSUMPTION (gyration radius r): 34 mm, CALIBRATED (`wearwork calibrate`, joint design; see
  # `calibration:` below). Not in the paper; the generator body is 110 mm in diameter (d5o),
  # so the eccentric masses turn on a radius of a few centimetres at most.
  r: 0.03398
  alpha: 0.7       # correction factor on eqs. (5)-(6) (paper §3.2)
  beta_deg: 45.0   # nominal; cases draw it
  f_hz: 15.9       # nominal; cases draw it

time:
  dt: 3.0e-5       # paper §3.4
  t_end: 16.0      # simulated time (s)
  t_avg: 7.0       # the mean is taken over the last 9 s

sampling:
  design: mc
  samples: 100     # per case and per grid point (the paper used 400 per case)
  seed: 1

regimes:
  no_contact_below: 1.0e-3
  sticking_above: 0.5
  rubbing_above: 0.9
  impacting_below: 0.1
  # ASSUMPTION (what "rubbing" is): the paper's rubbing is the tube whirling on the
  # support. In this model the whirl keeps losing contact briefly (in contact 40-75 % of
  # the time, never 90 %, at any setting tried), so contact time alone cannot tell it from
  # impact-sliding; what does is the orbit: a whirling tube goes round the support once per
  # drive cycle, locked to the drive (|turns per cycle| = 1.00), an impact-sliding one
  # goes to and fro and falls behind (0.8-0.95). Rubbing: at least 0.98 turns per cycle
  # with at least 25 % contact. Added after the first calibration runs showed it; the
  # expectation bands were not changed.
  whirl_above: 0.98
  whirl_contact_above: 0.25

assumptions:
  - what: modal mass normalisation and the beam's unknowns
    value: "max |phi| = 1 along the tube (Table 1's masses); generator 0.612 kg, 2.20e-3 kg m2, K2 = 2.71e3 N m/rad, K1 = 3.93e3 N m/rad, water added mass 0.0119 kg/m (fitted)"
    why: "the paper gives Table 1's masses without a normalisation and adjusted its model on modal tests (3.2). `wearwork modes --fit` fits the beam's generator mass and inertia, K1, K2 and added mass to Table 1's frequencies and masses: under max |phi| = 1 it reproduces all six modes within 15 % (RMS 7.4 %), under phi_contact = 1 the best is 69 % RMS (modes 3, 4 and 6 off by 90-160 % in mass, modes 2-3 by 27 % in frequency), and the earlier values (1.51 kg generator) give 7.9 Hz for mode 1. The simulation takes Table 1's frequencies, masses and damping exactly; the fitted beam gives the shapes."
  - what: support position
    value: 320 mm from the clamped end (calibrated)
    why: "Figure 4 (the rig layout) is not in the paper's text, and under the max |phi| reading Table 1 does not determine the support position (`modes --fit` flags it). The joint calibration (32 points over r 20-45 mm, support 300-540 mm, K_c 1e6-3e6 N/m, C_c 0/300/1000 N s/m, stick/slip or regularised friction; seeds 1 and 2, 200 samples per case) chose r = 34 mm, support 320 mm, K_c 2.42e6 N/m, C_c 300 N s/m, stick/slip: 13 of 24 rows reproduced with confidence at both seeds (the two 400-sample rows cannot be evaluated at 200 samples), one more than the next point."
  - what: gyration radius r of the eccentric masses
    value: 34 mm (calibrated, joint design)
    why: not given in the paper; plausible from 20 to 45 mm inside the 110 mm generator body. Chosen jointly with the support position, K_c and C_c (see the support position).
  - what: stick parameters
    value: K_t = 5e5 N/m, C_t = critical on the contact effective mass, v_stick = 1e-4 m/s
    why: not given in the paper; stable and resolved at dt = 3e-5 s.
  - what: rubbing (whirling) criterion
    value: "|orbit turns per drive cycle| ≥ 0.98 with ≥ 25 % contact, or ≥ 90 % contact"
    why: the model's whirl keeps losing contact briefly (40-75 % contact), so a contact-time threshold alone never finds the paper's rubbing; the orbit locked to the drive does. Added after the first calibration runs; the expectation bands were not changed.
  - what: contact damping
    value: C_c = 300 N s/m (calibrated; a departure from the paper)
    why: "the paper uses an elastic impact force (C_c = 0). The joint calibration's rule puts the results reproduced first and the departures from the paper second: the best point with C_c = 0 reproduces 11 of 24 rows with confidence (r 31.5 mm, support 381 mm, K_c 1.29e6 N/m), the chosen one with 300 N s/m 13. 300 N s/m gives a coefficient of restitution of about 0.85 on the first mode's contact mass (0.83 kg / 0.455² = 4.0 kg with the support at 320 mm)."

# What the paper publishes that the report shows beside this study's values: Table 1 next
# to the modal basis (as printed: f, m, k, xi), the layout of Table 2 for the random
# variables, and the figures each of the report's figures corresponds to.
reference:
  source: Delaune, de Langre & Phalippou (2000)
  modal_table:
    name: Table 1
    caption: modal characteristics in water
    modes:
      - {f_hz: 11.1,   m_kg: 0.83, k_n_per_m: 4.04e3, xi: 0.0037}
      - {f_hz: 96.0,   m_kg: 0.45, k_n_per_m: 1.64e5, xi: 0.0142}
      - {f_hz: 239.0,  m_kg: 0.25, k_n_per_m: 5.64e5, xi: 0.015}
      - {f_hz: 500.0,  m_kg: 0.22, k_n_per_m: 2.16e6, xi: 0.015}
      - {f_hz: 1010.0, m_kg: 0.17, k_n_per_m: 6.85e6, xi: 0.015}
      - {f_hz: 1780.0, m_kg: 0.16, k_n_per_m: 2.00e7, xi: 0.015}
  variables_table: Table 2

cases:
  - name: case1
    description: Paper case 1 (Table 2), published as suitable.
    set:
      drive.m1: 8.0e-3
      drive.m2: 16.0e-3
    random:
      f:    {uniform: {min: 15.65, max: 16.15}}
      beta: {uniform: {min: 35.0, max: 55.0}}
      mu:   {uniform: {min: 0.15, max: 0.30}}
      x:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      y:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      g:    {uniform: {min: 0.85e-3, max: 1.0e-3}}
  - name: case2
    description: Paper case 2 (Table 2), published as unsuitable.
    set:
      drive.m1: 5.0e-3
      drive.m2: 10.0e-3
    random:
      f:    {uniform: {min: 14.65, max: 15.15}}
      beta: {uniform: {min: -10.0, max: 10.0}}
      mu:   {uniform: {min: 0.15, max: 0.30}}
      x:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      y:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      g:    {uniform: {min: 0.85e-3, max: 1.0e-3}}

# The sweep: case 2 at every grid point, its uncertain ranges kept around the point.
sweeps:
  - name: beta_f
    case: case2
    samples: 100
    grid:
      beta: [0.0, 15.0, 30.0, 45.0]
      f: [14.9, 15.4, 15.9]

# Wear forecast of a 300-hour test. ASSUMPTION (illustrative, not from the paper): the wear
# coefficient k is taken uniform over a decade, 1e-15 to 1e-14 Pa⁻¹; replace it with the
# laboratory's measured value for its materials.
wear:
  k: {uniform: {min: 1.0e-15, max: 1.0e-14}}
  duration_h: 300
