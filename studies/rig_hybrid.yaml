# Hybrid modal basis (beam shapes + Table 1) of the rig of Delaune, de Langre & Phalippou (2000), "A Probabilistic Approach to the Dynamics of Wear
# Tests", ASME J. Tribology 122 — the room-temperature AECL wear test rig, cases 1 and 2.
#
# Units: SI (m, kg, s, N) except f_hz (Hz) and beta_deg (degrees); damping ratios xi are
# fractions (0.0037 = 0.37 %). Values marked ASSUMPTION are not in the paper; each says why.
name: rig_hybrid
description: |
  The paper's rig with the hybrid modal basis: beam shapes, measured frequencies, masses
  and damping (Table 1).
  Before a several-hundred-hour impact-sliding wear test, does the chosen excitation
  (eccentric masses m1, m2, frequency f, generator angle beta) give one stable vibratory
  regime, or several? Two settings of the paper's room-temperature rig are checked: case 1
  (published as suitable) and case 2 (published as unsuitable).

rig:
  # The paper's way (§3.2): mode shapes from the beam model, frequencies, modal masses and
  # damping from measurement (Table 1, in water). The beam is the reading of
  # studies/rig_beam.yaml: tube 551 mm on K1, generator body on K2 at the tip, support
  # at 404 mm (ASSUMPTION), drive at the generator's centre. With the contact
  # normalisation phi_contact = 1 and phi_drive is the beam's generator/support ratio —
  # the values written out in studies/delaune2000.yaml.
  normalisation: contact
  basis:
    hybrid:
      model:
        root_k_rot: 1.0e4
        segments:
          - {length: 0.551, d_outer: 13.8e-3, d_inner: 9.5e-3, e: 2.14e11, rho: 8440.0, elements: 24}
        bodies:
          - {at: 0.551, mass: 1.51, inertia: 1.58e-3, offset: 0.0295, k_rot: 1.0e3}
        contact_at: 0.404
        drive_at: {body: 0}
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
  # ASSUMPTION (gyration radius r): 20 mm. Not in the paper; the generator body is 110 mm
  # in diameter (d5o), so the eccentric masses turn on a radius of a few centimetres at most.
  r: 0.020
  alpha: 0.7       # correction factor on eqs. (5)-(6) (paper §3.2)
  beta_deg: 45.0   # nominal; cases draw it
  f_hz: 15.9       # nominal; cases draw it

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
    value: 20 mm
    why: not given in the paper; of the order of the generator's size (110 mm body).
  - what: stick parameters
    value: K_t = 5e5 N/m, C_t = critical on the contact effective mass, v_stick = 1e-4 m/s
    why: not given in the paper; stable and resolved at dt = 3e-5 s.
  - what: contact damping
    value: C_c = 0
    why: the paper uses an elastic impact force.

# What this study's report cites: the source of the rig and its Table 1 (beside the basis).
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
