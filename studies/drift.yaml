# Wear drift over a planned 300 h test of the paper's room-temperature rig, cases 1 and 2
# (Delaune, de Langre & Phalippou 2000): the rig sections below are copied from
# studies/delaune2000.yaml (keep them consistent with it); what is added is `wear:`,
# `drift:` and their assumptions. Units: SI except f_hz (Hz) and beta_deg (°).
#
# Cost (measured 2026-12-15 with the issue-17 kernel on the 2-vCPU Intel Xeon Sapphire Rapids,
# AVX-512, load average 1.4, nothing else running): a stage costs an ordinary run of its case,
# 200 samples in 0.6-0.9 s wall on 2 threads; the whole study (2 cases x 4 stages x 200
# samples = 1600 simulations of 16 s) in 5.9 s wall, peak RSS 15.5 MB.
name: drift
description: |
  The paper ends its sensitivity analysis with: "the increase of gap due to wear may in
  some cases alter both the mean wear work rate and the vibratory regime". This study
  predicts it for a planned 300 h test: the test is split into 4 stages of 75 h; each
  sample's wear volume V = k W̄ Δt becomes a ring-shaped scar on the tube and in the
  support, which widens that sample's gap for the next stage. The wear coefficient is
  illustrative (see the assumptions). Cost: each stage is an ordinary run of its case,
  measured at 0.6-0.9 s for 200 samples on 2 threads of an Intel Xeon Sapphire Rapids (2
  vCPUs, AVX-512, otherwise idle); the whole study took 5.9 s.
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
      # Model updating (`wearwork modes --fit`), as the paper's §3.2 adjusted its model on
      # modal tests: which reading of Table 1's masses (phi_contact = 1 or max |phi| = 1)
      # the beam supports, and with which values. A diagnostic: the simulation uses the
      # values written in `model:` above.
      fit:
        normalisations: [contact, max_abs]
        weights: {f: 1.0, m: 1.0}
        starts: 24
        unknowns:
          - path: bodies.0.mass
            min: 0.3
            max: 3.0
            why: the generator (110 x 59 mm aluminium body, eccentric masses, fixings) is not weighed in the paper; 1.51 kg is the solid body, a hollow one is lighter, a motor heavier
          - path: bodies.0.inertia
            min: 1.0e-4
            max: 1.0e-2
            why: rotary inertia of the generator about its centre; 1.58e-3 kg m2 is the solid body's, a decade either side covers a hollow body or added parts
          - path: bodies.0.k_rot
            min: 1.0e2
            max: 1.0e4
            why: K2 = 1e3 N m/rad was set in air on the third mode shape (paper 3.2); a decade either side
          - path: root_k_rot
            min: 2.0e3
            max: 1.0e5
            why: K1 = 1e4 N m/rad was set in air on the first two modes (paper 3.2); from a soft clamp to nearly rigid
          - path: contact_at
            min: 0.25
            max: 0.54
            why: the support position is not given (Figure 4 is missing); it is on the tube, short of the generator at 0.551 m
          - path: segments.0.added_mass_per_length
            min: 0.0
            max: 0.3
            why: Table 1 is in water; the potential-flow added mass of a 13.8 mm tube is about 0.15 kg/m, with water inside up to 0.22 kg/m, if the whole tube is immersed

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
  design: mc       # Monte Carlo, as the paper (§2.2); also: sobol, lhs
  samples: 200     # per case and stage (the paper: 400); about 8 s per stage here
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
  - what: wear coefficient k (ILLUSTRATIVE)
    value: 5.0e-14 Pa⁻¹ (fixed)
    why: not measured for this rig; inside the 1e-14 … 1e-13 Pa⁻¹ range typical of tube/support pairs (Inconel, stainless steel) in impact-sliding, chosen so that the gap widens visibly (about 0.05 mm per 75 h stage at 0.4 W, 0.2 mm over 300 h, more than the 0.15 mm spread of the drawn gap) at the W̄ of these cases; an illustration of the method, not a prediction for a particular alloy pair
  - what: scar geometry
    value: ring, tube outer radius 6.9 mm, support contact width 5 mm, volume split 50/50
    why: the tube radius is the rig's segment 1 (13.8 mm outer diameter); the support's contact width is not in the paper (5 mm assumed, a narrow ring support); the ring is the default (the model has one axisymmetric gap; the orbits go round the support); the split between tube and support is not known, equal wear assumed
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

# The paper's published results (§3.5–3.7, Figs. 6, 7, 10), each as a measure of a case and
# an acceptance band written from the paper's words BEFORE the rig's unknowns were
# calibrated (git history: this block landed before any calibration commit). Bands are not
# moved to make a row pass; a result not reached with plausible parameters says so in
# `known_failure`. `wearwork regress` prints the scorecard and gates CI.

# the wear forecast and the drift share k (stream `wear-k` of the seed per sample)
wear:
  k: {fixed: 5.0e-14}   # ILLUSTRATIVE (see assumptions)
  duration_h: 300

drift:
  duration_h: 300
  stages: 4             # 0, 75, 150, 225 h; the end gap at 300 h
  scar:
    shape: ring
    tube_radius: 6.9e-3     # ASSUMPTION: segment 1's outer radius (13.8 mm / 2)
    contact_width: 5.0e-3   # ASSUMPTION: support contact width (not in the paper)
    tube_share: 0.5         # ASSUMPTION: equal wear of tube and support
