# ILLUSTRATIVE: a tube held by a guide ring and tested against a wear specimen further out,
# on the beam reading of studies/rig_beam.yaml. Units: SI except f_hz (Hz) and beta_deg (°).
# Every number below says why it is what it is; none is a measured rig.
name: two_supports
description: |
  ILLUSTRATIVE. A wear rig with two supports along the tube: a loose guide ring nearer
  the clamp and the wear specimen (a ring) at the beam's contact point. Does the test
  give one stable regime at the specimen, and does the guide take part? The verdict and
  the pdf are the specimen's W̄.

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

supports:
  # ILLUSTRATIVE: a guide 200 mm from the clamp, half-way to the specimen. The tube moves
  # about a third as far there as at the specimen, so a guide as loose as the specimen
  # would never be touched (wearwork check --set supports.guide.gap=0.6e-3: contact 0 %);
  # a gap of 0.28 mm (0.25-0.32 mm drawn) makes it touched at the larger motions only
  # (check: contact about 2-5 % of the time), limiting them without carrying the test
  - name: guide
    at: 0.200
    kc: 2.4e6      # as the specimen
    cc: 0.0
    gap: 0.28e-3
  # the wear specimen at the beam's contact_at (404 mm), the ring of studies/rig_beam.yaml
  - name: specimen
    wear_specimen: true
    at: 0.404
    kc: 2.4e6
    cc: 0.0
    gap: 0.925e-3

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
  dt: 3.0e-5       # the explicit scheme's step of studies/rig_beam.yaml
  # ILLUSTRATIVE: 6 s simulated, the mean over the last 3 s, so that a check-size run of
  # a few samples takes seconds; a study for a real test would simulate as long as
  # studies/rig_beam.yaml (16 s) or show its W̄ converged.
  t_end: 6.0
  t_avg: 3.0

sampling:
  samples: 64
  seed: 31

assumptions:
  - what: the rig
    value: the beam reading of studies/rig_beam.yaml (tube 551 mm, 13.8/9.5 mm, generator on the link spring at its tip, contact at 404 mm)
    why: ILLUSTRATIVE - a known, checked beam model stands in for a laboratory's own rig; replace it with yours.
  - what: friction, drive and time step
    value: as studies/rig_beam.yaml (stick/slip, mu 0.225 nominal, 30 mm gyration radius, f = 11.29 Hz nominal)
    why: ILLUSTRATIVE - the settings of a study whose tube reaches its support, so that the support's shape matters.
  - what: simulated time
    value: 6 s, the mean over the last 3 s
    why: ILLUSTRATIVE - short enough that a check-size run takes seconds; a real study simulates longer or shows W̄ converged.
  - what: the guide
    value: a ring 200 mm from the clamp, gap 0.28 mm (0.25-0.32 mm drawn), K_c 2.4e6 N/m, the study's friction
    why: ILLUSTRATIVE - half-way between the clamp and the specimen; the tube moves about a third as far there, so the gap is about a third of the specimen's, touched at the larger motions only; a real rig gives its guide's position and clearance.
  - what: the wear specimen
    value: a ring at the beam's contact_at (404 mm), gap 0.925 mm (0.85-1.0 mm drawn), K_c 2.4e6 N/m
    why: ILLUSTRATIVE - the ring of studies/rig_beam.yaml, so that the two studies differ only by the guide.

cases:
  - name: guided
    description: The test at the nominal excitation, its uncertain settings and the guide's gap drawn.
    names:
      gg: supports.guide.gap      # the guide's gap (g is the specimen's)
    random:
      f:    {uniform: {min: 11.11, max: 11.47}}
      beta: {uniform: {min: 35.0, max: 55.0}}
      mu:   {uniform: {min: 0.15, max: 0.30}}
      g:    {uniform: {min: 0.85e-3, max: 1.0e-3}}
      gg:   {uniform: {min: 0.25e-3, max: 0.32e-3}}
