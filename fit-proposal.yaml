# PROPOSAL (issue 16 point 1), not adopted: the `rig:` section of studies/delaune2000.yaml
# after fitting the beam to Table 1 (`wearwork modes --fit`), and the assumptions entry that
# replaces "modal mass normalisation". Adopting it changes the modal basis (phi_contact,
# phi_drive of every mode, and so the contact effective mass and the default C_t): r,
# contact_at and the other calibrated values must be recalibrated after it.
#
# Fit (max_abs, support held at 0.404 m): RMS 7.4 % over f and m (f 6.1 %, m 8.6 %);
# under phi_contact = 1 the best fit over the same unknowns (support free) is 68.8 %.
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
        contact_at: 0.404          # ASSUMPTION: support position (m from the clamped end)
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

assumptions:
  - what: modal mass normalisation and the beam's unknowns
    value: "max |phi| = 1 along the tube (Table 1's masses); generator 0.612 kg, 2.20e-3 kg m2, K2 = 2.71e3 N m/rad, K1 = 3.93e3 N m/rad, water added mass 0.0119 kg/m (fitted); support 0.404 m (not determined by the table)"
    why: "the paper gives Table 1's masses without a normalisation and adjusted its model on modal tests (3.2). `wearwork modes --fit` fits the beam's generator mass and inertia, K1, K2, support position and added mass to Table 1's frequencies and masses: under max |phi| = 1 it reproduces all six modes within 15 % (RMS 7.4 %), under phi_contact = 1 the best is 69 % RMS (modes 3, 4 and 6 off by 90-160 % in mass, modes 2-3 by 27 % in frequency), and the shipped values (1.51 kg generator) give 7.9 Hz for mode 1. Holding K1 and K2 at the paper's in-air values gives 9.4 % RMS (mode 2 at +10 %)."
