# Beam-model reading of the rig of Delaune, de Langre & Phalippou (2000), "A Probabilistic Approach to the Dynamics of Wear
# Tests", ASME J. Tribology 122 — the room-temperature AECL wear test rig, cases 1 and 2.
#
# Units: SI (m, kg, s, N) except f_hz (Hz) and beta_deg (degrees); damping ratios xi are
# fractions (0.0037 = 0.37 %). Values marked ASSUMPTION are not in the paper; each says why.
name: rig_beam
description: |
  The paper's rig with its modal basis from beam finite elements (one reading of the
  geometry), used to derive the drive-point shapes of studies/delaune2000.yaml.
  Before a several-hundred-hour impact-sliding wear test, does the chosen excitation
  (eccentric masses m1, m2, frequency f, generator angle beta) give one stable vibratory
  regime, or several? The paper's two settings (Table 2) are checked on this reading of the
  rig, with the drive frequencies moved to the same ratio to the first mode: this beam's
  first mode is at 7.9 Hz, not Table 1's 11.1 Hz, and at Table 2's 15-16 Hz (twice its
  first mode) the tube never reached the support (every sample no-contact).

rig:
  # One reading of the paper's rig (docs/MODEL.md §6; Figure 4 is missing from the text):
  # segment 1 is the cantilever excitation tube (l1 = 551 mm, d1o/d1i = 13.8/9.5 mm,
  # E1 = 2.14e11 Pa, rho1 = 8440 kg/m3) on the root spring K1 = 1e4 N·m/rad; the
  # generator (segment 5: aluminium, d5o = 110 mm, h5 = 59 mm, so 1.51 kg and
  # 1.58e-3 kg·m² about a diameter through its centre) is a rigid body on the link
  # spring K2 = 1e3 N·m/rad at the tube's tip, its centre h5/2 beyond the link.
  # ASSUMPTION: the support (contact) at l2 = 404 mm from the clamped end; the drive
  # acts at the generator's centre. In air: no added mass.
  normalisation: contact
  basis:
    beam:
      n_modes: 6
      xi: [0.0037, 0.0142, 0.015]   # Table 1 (modes 4-6 take the third mode's value)
      model:
        root_k_rot: 1.0e4
        segments:
          - {length: 0.551, d_outer: 13.8e-3, d_inner: 9.5e-3, e: 2.14e11, rho: 8440.0, elements: 24}
        bodies:
          - {at: 0.551, mass: 1.51, inertia: 1.58e-3, offset: 0.0295, k_rot: 1.0e3}
        contact_at: 0.404
        drive_at: {body: 0}
      # Table 1 (in water), for comparison
      measured:
        - {f_hz: 11.1, m_kg: 0.83, xi: 0.0037}
        - {f_hz: 96.0, m_kg: 0.45, xi: 0.0142}
        - {f_hz: 239.0, m_kg: 0.25, xi: 0.015}
        - {f_hz: 500.0, m_kg: 0.22, xi: 0.015}
        - {f_hz: 1010.0, m_kg: 0.17, xi: 0.015}
        - {f_hz: 1780.0, m_kg: 0.16, xi: 0.015}

support:
  kc: 2.4e6        # impact stiffness K_c (N/m), "including ovalisation" (paper §3.2)
  # ASSUMPTION (contact damping): none. The paper speaks of "an elastic impact force".
  cc: 0.0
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
  # ASSUMPTION (gyration radius r): 30 mm, the value studies/delaune2000.yaml calibrated
  # for the same generator. Not in the paper; the generator body is 110 mm in diameter
  # (d5o), so the eccentric masses turn on a radius of a few centimetres at most.
  r: 0.030
  alpha: 0.7       # correction factor on eqs. (5)-(6) (paper §3.2)
  beta_deg: 45.0   # nominal; cases draw it
  # ASSUMPTION (drive frequency): Table 2's frequencies times f1(beam) / f1(Table 1) =
  # 7.88 / 11.1 = 0.710, so that f / f1 is the paper's (1.43 for case 1, 1.34 for case 2).
  f_hz: 11.29      # nominal (15.9 Hz × 0.710); cases draw it

time:
  dt: 3.0e-5       # paper §3.4
  t_end: 16.0      # simulated time (s)
  t_avg: 7.0       # the mean is taken over the last 9 s

regimes:
  no_contact_below: 1.0e-3
  sticking_above: 0.5
  rubbing_above: 0.9
  impacting_below: 0.1

assumptions:
  - what: modal mass normalisation
    value: phi_contact = 1 (masses referred to the contact point)
    why: the paper's Table 1 gives modal masses without a normalisation; referring them to the contact point is the usual choice for a single-support vibro-impact model.
  - what: shape at the drive point (phi_drive)
    value: from the beam reading studies/rig_beam.yaml
    why: Figure 4 (the rig layout) is not in the paper's text; the beam model with the paper's K1, K2 and geometry gives the ratio of generator to support displacement per mode.
  - what: gyration radius r of the eccentric masses
    value: 30 mm
    why: not given in the paper; studies/delaune2000.yaml calibrated 30 mm for the same generator (plausible from 10 to 40 mm inside its 110 mm body). The 20 mm this study had before is a guess made before that calibration.
  - what: drive frequencies
    value: Table 2's ranges times 0.710 (case 1 11.11-11.47 Hz, case 2 10.40-10.76 Hz)
    why: this beam reading's first mode is at 7.88 Hz (in air, no added mass) against Table 1's 11.1 Hz, so Table 2's 15.65-16.15 Hz drive it at twice its first mode, far above resonance, where the heavy contact-referred modal mass (4.8 kg against Table 1's 0.83 kg) keeps the tube 0.2 mm from a 0.46 mm radial clearance - every sample was no-contact (32 samples per case, r = 20 mm). A wear test is set relative to its rig's own first mode; scaling the frequencies by f1(beam) / f1(Table 1) keeps the paper's f / f1 (1.43 and 1.34) and with it the dynamic amplification of mode 1. With r = 30 mm the tube then reaches the support (32 samples per case - case 1 66 % impact-sliding, 34 % impacting; case 2 28 % impact-sliding, 28 % impacting, 44 % no contact; the impacting samples' short contacts mostly stick, which the regime rule called sticking before it asked sticking of lasting contact only). The support position stays at 404 mm, as the drive-point shapes this study gives studies/delaune2000.yaml need it.
  - what: stick parameters
    value: K_t = 5e5 N/m, C_t = critical on the contact effective mass, v_stick = 1e-4 m/s
    why: not given in the paper; stable and resolved at dt = 3e-5 s.
  - what: contact damping
    value: C_c = 0
    why: the paper uses an elastic impact force.

# The paper's Table 1 (in water) beside this beam reading's modes (in air) in the report.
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

cases:
  - name: case1
    description: Paper case 1 (Table 2, published as suitable), its frequencies × 0.710 (same f / f1).
    set:
      drive.m1: 8.0e-3
      drive.m2: 16.0e-3
    random:
      f:    {uniform: {min: 11.11, max: 11.47}}
      beta: {uniform: {min: 35.0, max: 55.0}}
      mu:   {uniform: {min: 0.15, max: 0.30}}
      x:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      y:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      g:    {uniform: {min: 0.85e-3, max: 1.0e-3}}
  - name: case2
    description: Paper case 2 (Table 2, published as unsuitable), its frequencies × 0.710 (same f / f1).
    set:
      drive.m1: 5.0e-3
      drive.m2: 10.0e-3
    random:
      f:    {uniform: {min: 10.40, max: 10.76}}
      beta: {uniform: {min: -10.0, max: 10.0}}
      mu:   {uniform: {min: 0.15, max: 0.30}}
      x:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      y:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      g:    {uniform: {min: 0.85e-3, max: 1.0e-3}}
