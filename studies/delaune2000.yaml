# Delaune, de Langre & Phalippou (2000), "A Probabilistic Approach to the Dynamics of Wear
# Tests", ASME J. Tribology 122 — the room-temperature AECL wear test rig, cases 1 and 2.
#
# Units: SI (m, kg, s, N) except f_hz (Hz) and beta_deg (degrees); damping ratios xi are
# fractions (0.0037 = 0.37 %). Values marked ASSUMPTION are not in the paper; each says why.
name: delaune2000
description: |
  Before a several-hundred-hour impact-sliding wear test, does the chosen excitation
  (eccentric masses m1, m2, frequency f, generator angle beta) give one stable vibratory
  regime, or several? Two settings of the paper's room-temperature rig are checked: case 1
  (published as suitable) and case 2 (published as unsuitable).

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
  samples: 400     # "400 samples were sufficient" (§3.4)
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
    why: "Figure 4 (the rig layout) is not in the paper's text, and under the max |phi| reading Table 1 does not determine the support position (`modes --fit` flags it). The joint calibration (32 points over r 20-45 mm, support 300-540 mm, K_c 1e6-3e6 N/m, C_c 0/300/1000 N s/m, stick/slip or regularised friction; seeds 1 and 2, 200 samples per case) chose r = 34 mm, support 320 mm, K_c 2.42e6 N/m, C_c 300 N s/m, stick/slip: 13 of 24 rows reproduced with confidence at both seeds (the two 400-sample rows cannot be evaluated at 200 samples), one more than the next point, with the velocity-Verlet kernel; rerun with the exact-flow kernel of issue 17 it chose the same point again, 12 rows, tied with a point of two departures from the paper and chosen over it by the rule's second criterion."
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
  figures:
    pdf: Figs. 6–7
    measured: Fig. 8
    orbits: Fig. 9
    scatter: Fig. 10
  sample_count: 400 samples were sufficient (§3.4)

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
calibration:
  samples: 200
  unknowns:
    - path: drive.r
      what: gyration radius r of the eccentric masses
      unit: mm
      scale: 1000
      values: [0.010, 0.015, 0.020, 0.025, 0.035, 0.040]
      bounds: 10 to 40 mm
      why: the masses turn inside the generator body, 110 mm across (d5o), so their radius is at most about 45 mm; below 10 mm the masses would sit on the motor shafts.
      choice: "34 mm, chosen by the joint design (see `joint:` below and the assumptions); the one-at-a-time values show how each result moves with r around that point."

    - path: rig.basis.hybrid.model.contact_at
      what: support position along the tube (from the clamped end)
      unit: mm
      scale: 1000
      values: [0.25, 0.30, 0.35, 0.45, 0.50]
      bounds: 200 to 500 mm
      why: the support ring holds the tube wear specimen somewhere on the 551 mm excitation tube, clear of the clamp and of the generator at the tip; Figure 4 (the layout) is missing.
      choice: "320 mm, chosen by the joint design; under the max-|phi| reading Table 1 does not determine it, so the position only acts through the mode shapes at the support (φ_contact of mode 1: 0.46 at 320 mm, 0.64 at 404 mm)."

    - path: support.cc
      what: contact damping C_c
      unit: N·s/m
      values: [0.0, 100.0, 1000.0]
      bounds: 0 to 1000 N·s/m
      why: 0 is the paper's elastic impact; 1000 N·s/m gives a coefficient of restitution of about 0.5-0.6 on the first mode's contact mass (2.0-4.0 kg under the max-|phi| reading, with the support at 404-320 mm), the low end of what metal-on-metal impacts in water show.
      choice: "300 N·s/m, chosen by the joint design (two rows more than the best elastic point); a departure from the paper's elastic impact, stated in the assumptions."

    - path: friction.k_t
      what: stick stiffness K_t
      unit: N/m
      values: [1.0e5, 2.0e5, 9.0e5]
      bounds: 1e5 to 9e5 N/m
      why: stiff against the contact forces (a few N over less than 0.1 mm of elastic slip) and stable at dt = 3e-5 s; Code_Aster's SDND104 reports 9e5 N/m stable at that step.
      choice: "5e5 N/m, kept from the earlier calibration, where every value from 1e5 to 9e5 reproduced the same results."

    - path: friction.model
      what: friction law
      values: [regularized]
      bounds: stick/slip (the paper's ref. [11]) or regularised Coulomb
      why: the paper uses Coulomb friction with sticking; the regularised law is the usual alternative and shows how much the sticking phases matter.
      choice: "stick/slip, the paper's law; the joint design draws the law too, and its chosen point keeps stick/slip."

  # The same unknowns drawn together (`wearwork calibrate`: the joint design, shown first on
  # the calibration page): 32 Sobol points, each at sampling seeds 1 and 2. Chosen: the most
  # results reproduced at both seeds, then the fewest departures from what the paper states
  # (K_c = 2.4e6 N/m, an elastic impact, stick/slip), then the closest to the study as written.
  joint:
    points: 32
    seed: 7
    seeds: [1, 2]
    unknowns:
      - path: drive.r
        what: gyration radius r of the eccentric masses
        unit: mm
        scale: 1000
        min: 0.020
        max: 0.045
        why: the masses turn inside the generator body, 110 mm across (d5o), so their radius is at most about 45 mm; the max-|phi| reading of Table 1 halves the drive the support sees (phi_contact phi_drive of mode 1 from 1.74 to 0.69), so the upper end matters.
      - path: rig.basis.hybrid.model.contact_at
        what: support position along the tube (from the clamped end)
        unit: mm
        scale: 1000
        min: 0.30
        max: 0.54
        why: clear of the clamp and short of the generator at the tip (0.551 m); Figure 4 (the layout) is missing, and under the max-|phi| reading Table 1 does not determine it (`wearwork modes --fit`).
      - path: support.kc
        what: impact stiffness K_c
        unit: N/m
        min: 1.0e6
        max: 3.0e6
        paper: 2.4e6
        tolerance: 1.0e5
        why: the paper's 2.4e6 N/m "including ovalisation" is an estimate; ±50 % covers the ovalisation's uncertainty.
      - path: support.cc
        what: contact damping C_c
        unit: N·s/m
        values: [0.0, 300.0, 1000.0]
        paper: 0.0
        why: 0 is the paper's elastic impact (a discrete choice, so that a third of the points keep it); 1000 N·s/m gives a restitution of about 0.5-0.6 on the first mode's contact mass.
      - path: friction.model
        what: friction law
        values: [stick_slip, regularized]
        paper: stick_slip
        why: the paper's Coulomb law with sticking (ref. [11]), or the usual regularised alternative.


expect:
  # 1. Case 1: "this distribution is centred, and the ratio between the extreme values is
  #    about 3.5" (Fig. 6).
  - id: case1_one_peak
    case: case1
    published: "the pdf of W̄ is centred: one peak"
    source: "§3.5, Fig. 6"
    measure: modes
    band: {min: 1, max: 1}
  - id: case1_extremes_ratio
    case: case1
    published: "ratio between the extreme values about 3.5"
    source: "§3.5, Fig. 6"
    measure: extremes_ratio
    band: {min: 2.5, max: 5.0}
  # 2. Case 1: "the vibratory motions relating to the points A, B and C are similar".
  - id: case1_one_regime
    case: case1
    published: "the type of motion remains the same for each random configuration"
    source: "§3.5"
    measure: dominant_regime
    band: {min: 0.95}
  - id: case1_abc_same_motion
    case: case1
    published: "motions at A, B and C are similar"
    source: "§3.5, Fig. 6"
    measure: representative_regimes
    band: {max: 1}
  # 3. Case 1 is suitable.
  - id: case1_suitable
    case: case1
    published: "this set of parameters may be considered as suitable"
    source: "§3.5"
    measure: verdict
    band: {equals: suitable}
  # 4. Case 2: "two peaks separated by a region where the probability density is roughly
  #    zero" (Fig. 7). Near-empty: the valley at most a tenth of the lower peak.
  - id: case2_two_peaks
    case: case2
    published: "the pdf is much more scattered and consists of two peaks"
    source: "§3.5, Fig. 7"
    measure: modes
    band: {min: 2}
  - id: case2_empty_valley
    case: case2
    published: "peaks separated by a region where the probability density is roughly zero"
    source: "§3.5, Fig. 7"
    measure: valley_ratio
    band: {max: 0.1}
    known_failure: "0.25 at 1000 samples (inside the band in 7.5 % of resamples; 0.34 with the velocity-Verlet kernel before issue 17). Closest in the joint calibration (velocity-Verlet kernel): 0.115 (r 25.7 mm, support 372 mm, C_c 300 N·s/m, 200 samples), a point that loses three other rows. Likely reason: the two regimes' W̄ overlap (median rubbing 1.9 times impact-sliding) because μ and g spread each regime as much as the jump between them."
  # 5. Case 2: "the motion changes from impact-sliding for the random sample of point A to
  #    rubbing at point C, and the ratio of mean wear work rate between these two points is
  #    about 11". Both regimes present (each at least 5 % of the samples), and W̄ of the
  #    rubbing samples 7 to 16 times that of the impact-sliding ones.
  - id: case2_two_regimes
    case: case2
    published: "several types of motion: impact-sliding (A) and rubbing (C)"
    source: "§3.5, Fig. 7"
    measure: {regimes_present: [impact_sliding, rubbing]}
    band: {min: 0.05}
  - id: case2_rubbing_to_impact_ratio
    case: case2
    published: "ratio of W̄ between rubbing (C) and impact-sliding (A) about 11"
    source: "§3.5"
    measure: {regime_wbar_ratio: {high: rubbing, low: impact_sliding}}
    band: {min: 7.0, max: 16.0}
    known_failure: "1.81 at 1000 samples (1.90 with the velocity-Verlet kernel before issue 17); at most 2.88 over the 32 points of the joint calibration (200 samples). Quantitative reason (docs/MODEL.md §9.13): a whirl's mean normal force follows a radial force balance on the modal receptances, and impact-sliding samples carry the same mean normal force within 5 %, so the W̄ ratio is the ratio of the force-weighted sliding speeds — in this study's case 2, 35.8 mm/s for the whirl against 24.6 mm/s for impact-sliding (200 samples; 27-31 against 16-19 mm/s on the earlier phi_contact reading at r = 20-40 mm), and no whirl slides faster than ω c (43 mm/s at g/2 = 0.46 mm). A ratio of 11 would need impact-sliding at about 3 mm/s at the same mean normal force, eight times slower than the simulated samples."
  # The other reading of "ratio about 11": between the samples A and C themselves, the
  # lowest and highest representative as the report picks them.
  - id: case2_ac_ratio
    case: case2
    published: "ratio of mean wear work rate between these two points (A and C) is about 11"
    source: "§3.5"
    measure: representative_ratio
    band: {min: 7.0, max: 16.0}
    known_failure: "3.12 at 1000 samples (C over A; 3.25 with the velocity-Verlet kernel before issue 17); at most 5.7 over the 32 points of the joint calibration (200 samples). Same reason as case2_rubbing_to_impact_ratio: at equal mean normal force the ratio is that of the sliding speeds, and no whirl slides faster than ω c."
  - id: case2_abc_several_motions
    case: case2
    published: "the motions at A, B and C show that several types of motion may exist"
    source: "§3.5"
    measure: representative_regimes
    band: {min: 2}
  # 6. Case 2 is unsuitable.
  - id: case2_unsuitable
    case: case2
    published: "this set of parameters may be considered as unsuitable"
    source: "§3.5"
    measure: verdict
    band: {equals: unsuitable}
  # 7. "the wear work rate decreases when μ increases" in both cases (Fig. 10).
  - id: case1_mu_decreasing
    case: case1
    published: "W̄ decreases when μ increases, almost linearly"
    source: "§3.7, Fig. 10"
    measure: {spearman: mu}
    band: {max: -0.5}
  - id: case2_mu_decreasing
    case: case2
    published: "W̄ decreases when μ increases, erratic for μ in 0.18–0.2"
    source: "§3.7, Fig. 10"
    measure: {spearman: mu}
    band: {max: -0.5}
  # 8. "The frequency of the driving force has here a negligible influence".
  - id: case1_f_negligible
    case: case1
    published: "f has a negligible influence"
    source: "§3.7, Fig. 10"
    measure: {abs_spearman: f}
    band: {max: 0.2}
    known_failure: "0.30 at 1000 samples (both kernels). Closest in the joint calibration (velocity-Verlet kernel): 0.003 (r 29.4 mm, support 455 mm, regularised friction, 200 samples), a point that reproduces only 6 rows with confidence. Likely reason: W̄ of the dominant regime grows steeply with the drive frequency above the first mode (11.1 Hz), so f's ±1.6 % range moves W̄ by several per cent, as much as the gap does."
  - id: case2_f_negligible
    case: case2
    published: "f has a negligible influence"
    source: "§3.7, Fig. 10"
    measure: {abs_spearman: f}
    band: {max: 0.2}
  # 9. "the tube to support position has no significant influence".
  - id: case1_e_negligible
    case: case1
    published: "the eccentricity e has no significant influence"
    source: "§3.7, Fig. 10"
    measure: {abs_spearman: e}
    band: {max: 0.2}
  - id: case2_e_negligible
    case: case2
    published: "the eccentricity e has no significant influence"
    source: "§3.7, Fig. 10"
    measure: {abs_spearman: e}
    band: {max: 0.2}
  # 10. "In both cases, the clearance g greatly affects the mean wear work rate."
  - id: case1_g_strong
    case: case1
    published: "the gap g greatly affects W̄"
    source: "§3.7, Fig. 10"
    measure: {influence: g}
    band: {min: 0.3}
  - id: case2_g_strong
    case: case2
    published: "the gap g greatly affects W̄"
    source: "§3.7, Fig. 10"
    measure: {influence: g}
    band: {min: 0.3}
    known_failure: "0.178 at 1000 samples (0.175 with the velocity-Verlet kernel before issue 17). Closest in the joint calibration (velocity-Verlet kernel): 0.82 (r 24.7 mm, support 511 mm, regularised friction, 200 samples), a point that reproduces only 7 rows with confidence. Likely reason: in case 2 the regime switch driven by μ dominates W̄'s variance, so the gap's smooth effect ranks second."
  # 11. "β has here no effect on the mean wear work rate in the range of variability".
  - id: case1_beta_none
    case: case1
    published: "β has no effect in its range"
    source: "§3.7, Fig. 10"
    measure: {abs_spearman: beta}
    band: {max: 0.2}
  - id: case2_beta_none
    case: case2
    published: "β has no effect in its range"
    source: "§3.7, Fig. 10"
    measure: {abs_spearman: beta}
    band: {max: 0.2}
  # 12. "some preliminary computations have shown that 400 samples were sufficient": the
  #     5/50/95 % quantiles of the first 400 samples inside the 95 % bootstrap band of a
  #     1000-sample run (1000: the count of refs. [8] and [17]).
  - id: case1_400_enough
    case: case1
    published: "400 samples were sufficient"
    source: "§3.4"
    measure: {converged: {at: 400, reference: 1000}}
    band: {max: 1.0}
  - id: case2_400_enough
    case: case2
    published: "400 samples were sufficient"
    source: "§3.4"
    measure: {converged: {at: 400, reference: 1000}}
    band: {max: 1.0}
  # 13. (the single measured test of each case inside the pdf range, Fig. 8) is not here:
  #     the measured values are in Fig. 8, which is not in the paper's text.
